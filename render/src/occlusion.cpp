#include "render/occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>

#include "base/atomic_file.h"
#include "base/parallel.h"
#include "base/sha256.h"

namespace render {

namespace {

using Vec3 = std::array<float, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
float dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The triangles as index triples, and whether each one occludes (a visible, opaque part).
struct Triangles {
  std::vector<std::array<uint32_t, 3>> corners;
  std::vector<uint8_t> occludes;
};

Triangles triangles_of(const rig::Mesh& mesh) {
  const auto& tm = mesh.trimesh;
  Triangles out;
  out.corners.resize(tm.n_faces());
  out.occludes.resize(tm.n_faces());
  for (const auto fh : tm.faces()) {
    const size_t f = static_cast<size_t>(fh.idx());
    int k = 0;
    for (const auto vh : tm.fv_range(fh)) {
      if (k < 3) out.corners[f][static_cast<size_t>(k)] = static_cast<uint32_t>(vh.idx());
      ++k;
    }
    const size_t m = f < mesh.face_material.size() ? mesh.face_material[f] : 0;
    bool shown = m >= mesh.materials.size() ||
                 (mesh.materials[m].visible && mesh.materials[m].opacity >= 0.5f);
    // A part painted clear (an eyeball's cornea over its iris) lets the sky through.
    for (int c = 0; c < 3 && shown && k == 3 && mesh.vertex_tint.size() == tm.n_vertices(); ++c)
      shown = mesh.vertex_tint[out.corners[f][static_cast<size_t>(c)]][3] >= 0.5f;
    out.occludes[f] = (k == 3 && shown) ? 1 : 0;
  }
  return out;
}

// A bounding-volume hierarchy over the occluding triangles (binned surface-area-heuristic splits
// of the centroids), answering "does this segment hit anything".
class Bvh {
 public:
  Bvh(const std::vector<Vec3>& points, const Triangles& tris) {
    for (size_t f = 0; f < tris.corners.size(); ++f) {
      if (!tris.occludes[f]) continue;
      const Vec3& a = points[tris.corners[f][0]];
      tri_.push_back({a, sub(points[tris.corners[f][1]], a), sub(points[tris.corners[f][2]], a)});
    }
    std::vector<uint32_t> order(tri_.size());
    std::iota(order.begin(), order.end(), 0u);
    centroid_.resize(tri_.size());
    for (size_t t = 0; t < tri_.size(); ++t) {
      for (int k = 0; k < 3; ++k)
        centroid_[t][k] = tri_[t].a[k] + (tri_[t].e1[k] + tri_[t].e2[k]) / 3.0f;
    }
    if (!tri_.empty()) {
      nodes_.emplace_back();
      build(order, 0, static_cast<uint32_t>(order.size()), 0, 0);
    }
    std::vector<Tri> sorted;
    sorted.reserve(tri_.size());
    for (const uint32_t t : order) sorted.push_back(tri_[t]);
    tri_ = std::move(sorted);
    centroid_.clear();
  }

  bool hits(const Vec3& origin, const Vec3& dir, float t_max) const {
    if (nodes_.empty()) return false;
    Vec3 inv;
    for (int k = 0; k < 3; ++k) inv[k] = 1.0f / (dir[k] != 0.0f ? dir[k] : 1e-30f);
    // Whether the ray enters a node's box before t_max, and where.
    const auto enters = [&](const Node& node, float& t_enter) {
      float t0 = 0.0f, t1 = t_max;
      for (int k = 0; k < 3; ++k) {
        float a = (node.lo[k] - origin[k]) * inv[k];
        float b = (node.hi[k] - origin[k]) * inv[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
      }
      t_enter = t0;
      return true;
    };
    float t_root = 0.0f;
    if (!enters(nodes_[0], t_root)) return false;
    // Nearer child first: an occluder near the surface ends the search early. Which triangles
    // are tested first does not change the answer (any hit), so the bits do not depend on it.
    uint32_t stack[kMaxDepth + 2];  // a walk holds at most one node per level, plus one
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) {
          if (hit(tri_[i], origin, dir, t_max)) return true;
        }
        continue;
      }
      float ta = 0.0f, tb = 0.0f;
      const bool a = enters(nodes_[node.first], ta), b = enters(nodes_[node.first + 1], tb);
      if (a && b) {
        const bool a_first = ta <= tb;
        stack[top++] = a_first ? node.first + 1 : node.first;
        stack[top++] = a_first ? node.first : node.first + 1;
      } else if (a) {
        stack[top++] = node.first;
      } else if (b) {
        stack[top++] = node.first + 1;
      }
    }
    return false;
  }

 private:
  static constexpr int kMaxDepth = 64;
  struct Tri {
    Vec3 a, e1, e2;
  };
  struct Node {
    Vec3 lo, hi;
    uint32_t first = 0;  // leaf: first triangle; inner: the left child (the right one follows)
    uint32_t count = 0;  // triangles of a leaf; 0 for an inner node
  };

  static bool hit(const Tri& t, const Vec3& o, const Vec3& d, float t_max) {
    const Vec3 p = cross(d, t.e2);
    const float det = dot(t.e1, p);
    if (std::fabs(det) < 1e-12f) return false;
    const float inv = 1.0f / det;
    const Vec3 s = sub(o, t.a);
    const float u = dot(s, p) * inv;
    if (u < 0.0f || u > 1.0f) return false;
    const Vec3 q = cross(s, t.e1);
    const float v = dot(d, q) * inv;
    if (v < 0.0f || u + v > 1.0f) return false;
    const float dist = dot(t.e2, q) * inv;
    return dist > 0.0f && dist < t_max;
  }

  void bounds(const std::vector<uint32_t>& order, uint32_t begin, uint32_t end, Node& node) const {
    node.lo = {INFINITY, INFINITY, INFINITY};
    node.hi = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = begin; i < end; ++i) {
      const Tri& t = tri_[order[i]];
      for (int k = 0; k < 3; ++k) {
        const float c[3] = {t.a[k], t.a[k] + t.e1[k], t.a[k] + t.e2[k]};
        for (const float x : c) {
          node.lo[k] = std::min(node.lo[k], x);
          node.hi[k] = std::max(node.hi[k], x);
        }
      }
    }
  }

  // The surface area heuristic over 16 bins of the centroids on each axis: partitions
  // order[begin, end) at the cheapest plane and returns where the right side starts (begin or end
  // when no plane separates them).
  uint32_t sah_split(std::vector<uint32_t>& order, uint32_t begin, uint32_t end, const Vec3& lo,
                     const Vec3& hi) const {
    constexpr int kBins = 16;
    struct Bin {
      Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
      uint32_t count = 0;
    };
    const auto grow = [](Vec3& a_lo, Vec3& a_hi, const Vec3& b_lo, const Vec3& b_hi) {
      for (int k = 0; k < 3; ++k) {
        a_lo[k] = std::min(a_lo[k], b_lo[k]);
        a_hi[k] = std::max(a_hi[k], b_hi[k]);
      }
    };
    const auto area = [](const Vec3& a_lo, const Vec3& a_hi) {
      const float x = a_hi[0] - a_lo[0], y = a_hi[1] - a_lo[1], z = a_hi[2] - a_lo[2];
      return x * y + y * z + z * x;
    };
    float best_cost = INFINITY;
    int best_axis = -1, best_plane = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = hi[axis] - lo[axis];
      if (!(extent > 0.0f)) continue;
      Bin bins[kBins];
      for (uint32_t i = begin; i < end; ++i) {
        const Tri& t = tri_[order[i]];
        int b = static_cast<int>(kBins * (centroid_[order[i]][axis] - lo[axis]) / extent);
        b = std::min(kBins - 1, std::max(0, b));
        Vec3 t_lo, t_hi;
        for (int k = 0; k < 3; ++k) {
          t_lo[k] = std::min({t.a[k], t.a[k] + t.e1[k], t.a[k] + t.e2[k]});
          t_hi[k] = std::max({t.a[k], t.a[k] + t.e1[k], t.a[k] + t.e2[k]});
        }
        grow(bins[b].lo, bins[b].hi, t_lo, t_hi);
        bins[b].count += 1;
      }
      // Right sides' areas and counts from the top, then each plane's cost from the bottom.
      float right_area[kBins];
      uint32_t right_count[kBins];
      Bin right;
      for (int b = kBins - 1; b > 0; --b) {
        grow(right.lo, right.hi, bins[b].lo, bins[b].hi);
        right.count += bins[b].count;
        right_area[b] = right.count > 0 ? area(right.lo, right.hi) : 0.0f;
        right_count[b] = right.count;
      }
      Bin left;
      for (int plane = 1; plane < kBins; ++plane) {
        grow(left.lo, left.hi, bins[plane - 1].lo, bins[plane - 1].hi);
        left.count += bins[plane - 1].count;
        if (left.count == 0 || right_count[plane] == 0) continue;
        const float cost = area(left.lo, left.hi) * static_cast<float>(left.count) +
                           right_area[plane] * static_cast<float>(right_count[plane]);
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_plane = plane;
        }
      }
    }
    if (best_axis < 0) return begin;
    const float extent = hi[best_axis] - lo[best_axis];
    const auto it = std::partition(order.begin() + begin, order.begin() + end, [&](uint32_t t) {
      int b = static_cast<int>(kBins * (centroid_[t][best_axis] - lo[best_axis]) / extent);
      b = std::min(kBins - 1, std::max(0, b));
      return b < best_plane;
    });
    return static_cast<uint32_t>(it - order.begin());
  }

  // Builds order[begin, end) into the node at `slot`; an inner node's two children sit side by
  // side at the end of nodes_.
  void build(std::vector<uint32_t>& order, uint32_t begin, uint32_t end, uint32_t slot, int depth) {
    Node node;
    bounds(order, begin, end, node);
    // Past kMaxDepth a node stays a leaf of all its triangles: slower, never a missed one.
    if (end - begin <= 4 || depth >= kMaxDepth) {
      node.first = begin;
      node.count = end - begin;
      nodes_[slot] = node;
      return;
    }
    Vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = begin; i < end; ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], centroid_[order[i]][k]);
        hi[k] = std::max(hi[k], centroid_[order[i]][k]);
      }
    }
    uint32_t mid = sah_split(order, begin, end, lo, hi);
    if (mid == begin || mid == end) {
      // No useful plane (centroids piled up): the median on the longest axis.
      int axis = 0;
      for (int k = 1; k < 3; ++k) {
        if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
      }
      mid = begin + (end - begin) / 2;
      std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                       [&](uint32_t x, uint32_t y) {
                         const float cx = centroid_[x][axis], cy = centroid_[y][axis];
                         return cx < cy || (cx == cy && x < y);
                       });
    }
    const uint32_t left = static_cast<uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    build(order, begin, mid, left, depth + 1);
    build(order, mid, end, left + 1, depth + 1);
    node.first = left;
    node.count = 0;
    nodes_[slot] = node;
  }

  std::vector<Tri> tri_;
  std::vector<Vec3> centroid_;
  std::vector<Node> nodes_;
};

// An orthonormal frame about a unit normal (Duff et al., "Building an Orthonormal Basis,
// Revisited").
void frame_of(const Vec3& n, Vec3& t, Vec3& b) {
  const float sign = std::copysign(1.0f, n[2]);
  const float a = -1.0f / (sign + n[2]);
  const float c = n[0] * n[1] * a;
  t = {1.0f + sign * n[0] * n[0] * a, sign * c, -sign * n[0]};
  b = {c, sign + n[1] * n[1] * a, -n[1]};
}

constexpr double kPi = 3.14159265358979323846;
constexpr char kMagic[8] = {'R', 'M', 'A', 'O', '0', '0', '0', '1'};

std::vector<Vec3> points_of(const rig::Mesh& mesh) {
  const auto& tm = mesh.trimesh;
  std::vector<Vec3> points(tm.n_vertices());
  for (size_t v = 0; v < points.size(); ++v) {
    const auto& p = tm.points()[v];
    points[v] = {p[0], p[1], p[2]};
  }
  return points;
}

std::string cache_key(const rig::Mesh& mesh, const OcclusionOptions& options) {
  const Triangles tris = triangles_of(mesh);
  const std::vector<Vec3> points = points_of(mesh);
  rigmap::Sha256 hash;
  hash.update(kMagic, sizeof kMagic);
  hash.update(&options.rays, sizeof options.rays);
  hash.update(&options.radius, sizeof options.radius);
  const uint64_t counts[2] = {points.size(), tris.corners.size()};
  hash.update(counts, sizeof counts);
  if (!points.empty()) hash.update(points.data(), points.size() * sizeof(Vec3));
  if (!tris.corners.empty()) {
    hash.update(tris.corners.data(), tris.corners.size() * sizeof(tris.corners[0]));
    hash.update(tris.occludes.data(), tris.occludes.size());
  }
  return hash.hex_digest();
}

bool read_entry(const std::string& path, size_t count, std::vector<float>& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[8];
  uint64_t n = 0;
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) return false;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n != count) return false;
  std::vector<float> values(count);
  if (count > 0 && !in.read(reinterpret_cast<char*>(values.data()),
                            static_cast<std::streamsize>(count * sizeof(float))))
    return false;
  if (in.peek() != std::char_traits<char>::eof()) return false;
  for (const float x : values) {
    if (!(x >= 0.0f && x <= 1.0f)) return false;
  }
  out = std::move(values);
  return true;
}

void write_entry(const std::string& path, const std::vector<float>& values) {
  try {
    rigmap::AtomicFile file(path);
    const uint64_t n = values.size();
    file.stream().write(kMagic, sizeof kMagic);
    file.stream().write(reinterpret_cast<const char*>(&n), sizeof n);
    file.stream().write(reinterpret_cast<const char*>(values.data()),
                        static_cast<std::streamsize>(values.size() * sizeof(float)));
    file.commit();
  } catch (const std::exception&) {
    // A folder that refuses the entry only costs the next run a bake.
  }
}

}  // namespace

std::vector<float> bake_occlusion(const rig::Mesh& mesh, const OcclusionOptions& options) {
  const std::vector<Vec3> points = points_of(mesh);
  const Triangles tris = triangles_of(mesh);
  const size_t nv = points.size();
  std::vector<float> open(nv, 1.0f);
  if (nv == 0 || options.rays < 1) return open;

  // Area-weighted normals of the occluding triangles; the vertices they touch are baked.
  std::vector<Vec3> normal(nv, Vec3{0.0f, 0.0f, 0.0f});
  std::vector<uint8_t> baked(nv, 0);
  Vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t f = 0; f < tris.corners.size(); ++f) {
    if (!tris.occludes[f]) continue;
    const auto& c = tris.corners[f];
    const Vec3 n = cross(sub(points[c[1]], points[c[0]]), sub(points[c[2]], points[c[0]]));
    for (const uint32_t v : c) {
      for (int k = 0; k < 3; ++k) {
        normal[v][k] += n[k];
        lo[k] = std::min(lo[k], points[v][k]);
        hi[k] = std::max(hi[k], points[v][k]);
      }
      baked[v] = 1;
    }
  }
  const Vec3 extent = sub(hi, lo);
  const float diagonal = std::sqrt(dot(extent, extent));
  if (!(diagonal > 0.0f)) return open;
  const float reach = options.radius * diagonal;
  const float lift = 1e-4f * diagonal;

  // The directions in a normal's frame: a Fibonacci spiral, cosine weighted (z = cos theta).
  const int rays = options.rays;
  std::vector<std::array<float, 3>> local(static_cast<size_t>(rays));
  const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < rays; ++i) {
    const double u = (i + 0.5) / rays;
    const double r = std::sqrt(u), phi = golden_angle * i;
    local[static_cast<size_t>(i)] = {static_cast<float>(r * std::cos(phi)),
                                     static_cast<float>(r * std::sin(phi)),
                                     static_cast<float>(std::sqrt(1.0 - u))};
  }

  const Bvh bvh(points, tris);
  std::vector<float> raw(nv, 1.0f);
  rigmap::parallel_for_chunks(static_cast<long>(nv), 256, [&](long begin, long end) {
    for (long vi = begin; vi < end; ++vi) {
      const size_t v = static_cast<size_t>(vi);
      const float len = std::sqrt(dot(normal[v], normal[v]));
      if (!baked[v] || !(len > 0.0f)) continue;
      const Vec3 n = {normal[v][0] / len, normal[v][1] / len, normal[v][2] / len};
      Vec3 t, b;
      frame_of(n, t, b);
      // Turn the spiral about the normal by an angle fixed by the vertex's index, so that
      // neighbours do not share the same gaps.
      const uint32_t h = static_cast<uint32_t>(v) * 2654435761u;
      const float turn = static_cast<float>((h >> 8) * (2.0 * kPi / 16777216.0));
      const float ct = std::cos(turn), st = std::sin(turn);
      const Vec3 origin = {points[v][0] + lift * n[0], points[v][1] + lift * n[1],
                           points[v][2] + lift * n[2]};
      int blocked = 0;
      for (const auto& d : local) {
        const float x = ct * d[0] - st * d[1], y = st * d[0] + ct * d[1];
        const Vec3 dir = {x * t[0] + y * b[0] + d[2] * n[0], x * t[1] + y * b[1] + d[2] * n[1],
                          x * t[2] + y * b[2] + d[2] * n[2]};
        if (bvh.hits(origin, dir, reach)) ++blocked;
      }
      raw[v] = 1.0f - static_cast<float>(blocked) / static_cast<float>(rays);
    }
  });

  // One pass of averaging with the one-ring (the occluding triangles' edges) against the noise
  // of a few dozen rays: half the vertex, half its neighbours' mean.
  std::vector<float> sum(nv, 0.0f);
  std::vector<uint32_t> count(nv, 0);
  for (size_t f = 0; f < tris.corners.size(); ++f) {
    if (!tris.occludes[f]) continue;
    const auto& c = tris.corners[f];
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = c[static_cast<size_t>(k)], b = c[static_cast<size_t>((k + 1) % 3)];
      sum[a] += raw[b];
      sum[b] += raw[a];
      count[a] += 1;
      count[b] += 1;
    }
  }
  for (size_t v = 0; v < nv; ++v) {
    if (!baked[v]) continue;
    open[v] =
        count[v] > 0 ? 0.5f * raw[v] + 0.5f * (sum[v] / static_cast<float>(count[v])) : raw[v];
    open[v] = std::min(1.0f, std::max(0.0f, open[v]));
  }
  return open;
}

std::string occlusion_cache_file(const std::string& cache_dir, const rig::Mesh& mesh,
                                 const OcclusionOptions& options) {
  const std::string key = cache_key(mesh, options);
  return (std::filesystem::path(cache_dir) / ("occlusion-" + key.substr(0, 32) + ".ao")).string();
}

NeutralOcclusion neutral_occlusion(const rig::Rig& rig, const std::string& cache_dir,
                                   const OcclusionOptions& options) {
  const rig::Mesh& mesh = rig.neutral();
  const size_t nv = mesh.trimesh.n_vertices();
  std::string dir = cache_dir;
  if (dir.empty()) {
    const char* env = std::getenv("RIGMAP_CACHE_DIR");
    if (env) dir = env;
  }
  NeutralOcclusion out;
  if (!dir.empty()) {
    out.cache_file = occlusion_cache_file(dir, mesh, options);
    if (read_entry(out.cache_file, nv, out.values)) {
      out.from = NeutralOcclusion::From::cache_file;
      return out;
    }
    out.values = bake_occlusion(mesh, options);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    write_entry(out.cache_file, out.values);
    return out;
  }
  // No folder: the process keeps the last few bakes (a clip's panels, a Python session).
  static std::mutex mutex;
  static std::map<std::string, std::vector<float>> memory;
  const std::string key = cache_key(mesh, options);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = memory.find(key);
    if (it != memory.end()) {
      out.values = it->second;
      out.from = NeutralOcclusion::From::memory;
      return out;
    }
  }
  out.values = bake_occlusion(mesh, options);
  std::lock_guard<std::mutex> lock(mutex);
  if (memory.size() >= 8) memory.erase(memory.begin());
  memory.emplace(key, out.values);
  return out;
}

}  // namespace render
