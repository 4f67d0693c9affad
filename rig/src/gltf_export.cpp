// glTF 2.0 out (rig/gltf_export.h): the JSON with nlohmann::json, the binary chunk by hand.
#include "rig/gltf_export.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "base/atomic_file.h"
#include "rig/bind.h"
#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig_rules.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace rig {

namespace {

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// The binary buffer and the JSON arrays that describe it.
class Builder {
 public:
  // Appends bytes as a new buffer view (4-byte aligned) and returns its index.
  int view(const void* data, size_t bytes, int target = 0) {
    while (bin_.size() % 4) bin_.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    const unsigned char* p = static_cast<const unsigned char*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    views_.push_back(v);
    return static_cast<int>(views_.size()) - 1;
  }
  int accessor(json a) {
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }
  // A float accessor of `count` elements of `n` components, with min and max when asked.
  int floats(const std::vector<float>& v, size_t n, const char* type, bool bounds, int target = 0) {
    json a = {{"bufferView", view(v.data(), v.size() * sizeof(float), target)},
              {"componentType", kFloat},
              {"count", v.size() / n},
              {"type", type}};
    if (bounds) add_bounds(a, v, n);
    return accessor(a);
  }
  static void add_bounds(json& a, const std::vector<float>& v, size_t n) {
    std::vector<float> lo(n, std::numeric_limits<float>::max()), hi(n, -lo[0]);
    for (size_t i = 0; i < v.size(); ++i) {
      lo[i % n] = std::min(lo[i % n], v[i]);
      hi[i % n] = std::max(hi[i % n], v[i]);
    }
    if (v.empty()) lo.assign(n, 0.0f), hi.assign(n, 0.0f);
    a["min"] = lo;
    a["max"] = hi;
  }
  std::vector<unsigned char>& bin() { return bin_; }
  json& views() { return views_; }
  json& accessors() { return accessors_; }

 private:
  std::vector<unsigned char> bin_;
  json views_ = json::array();
  json accessors_ = json::array();
};

std::string base64(const std::vector<unsigned char>& in) {
  static const char* const digits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t b0 = in[i], b1 = i + 1 < in.size() ? in[i + 1] : 0,
                   b2 = i + 2 < in.size() ? in[i + 2] : 0;
    const uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < in.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? digits[n & 63] : '=';
  }
  return out;
}

void put_u32(std::ostream& out, uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 24)};
  out.write(reinterpret_cast<const char*>(b), 4);
}

// One morph target's POSITION accessor: sparse when the moved vertices' indices and deltas take
// fewer bytes than a dense accessor.
int target_accessor(Builder& b, const Blendshape& shape, size_t nv, size_t& sparse_count) {
  std::vector<std::pair<uint32_t, Eigen::Vector3f>> moved;
  for (size_t k = 0; k < shape.vertices.size(); ++k)
    moved.emplace_back(shape.vertices[k], shape.deltas[k]);
  std::sort(moved.begin(), moved.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  // The rig's deltas add up per vertex (a vertex may be listed twice).
  std::vector<std::pair<uint32_t, Eigen::Vector3f>> merged;
  for (const auto& m : moved) {
    if (!merged.empty() && merged.back().first == m.first) {
      merged.back().second += m.second;
    } else {
      merged.push_back(m);
    }
  }
  std::vector<float> dense(nv * 3, 0.0f);
  for (const auto& [v, d] : merged)
    for (int c = 0; c < 3; ++c) dense[3 * v + c] = d[c];
  const size_t index_size = nv <= 0xFFFF ? 2 : 4;
  if (merged.empty()) {  // a shape that moves nothing: an accessor of zeros, no data
    json a = {{"componentType", kFloat}, {"count", nv}, {"type", "VEC3"}};
    Builder::add_bounds(a, {0.0f, 0.0f, 0.0f}, 3);
    return b.accessor(a);
  }
  if (merged.size() * (index_size + 12) >= nv * 12)
    return b.floats(dense, 3, "VEC3", true, kArrayBuffer);
  ++sparse_count;
  std::vector<unsigned char> indices(merged.size() * index_size);
  std::vector<float> values;
  for (size_t k = 0; k < merged.size(); ++k) {
    if (index_size == 2) {
      const uint16_t i = static_cast<uint16_t>(merged[k].first);
      std::memcpy(indices.data() + 2 * k, &i, 2);
    } else {
      std::memcpy(indices.data() + 4 * k, &merged[k].first, 4);
    }
    for (int c = 0; c < 3; ++c) values.push_back(merged[k].second[c]);
  }
  json a = {{"componentType", kFloat}, {"count", nv}, {"type", "VEC3"}};
  Builder::add_bounds(a, dense, 3);
  const int iv = b.view(indices.data(), indices.size());
  const int vv = b.view(values.data(), values.size() * sizeof(float));
  a["sparse"] = {
      {"count", merged.size()},
      {"indices",
       {{"bufferView", iv}, {"componentType", index_size == 2 ? kUnsignedShort : kUnsignedInt}}},
      {"values", {{"bufferView", vv}}}};
  return b.accessor(a);
}

}  // namespace

GltfClipStats write_gltf_clip(const Rig& rig, const Eigen::MatrixXd& parameters,
                              const std::vector<double>& times, const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".glb" && ext != ".gltf")
    throw InputError(path, "", "a glTF clip is written as .glb or .gltf, not '" + ext + "'");
  const size_t frames = times.size();
  if (static_cast<size_t>(parameters.rows()) != frames)
    throw InputError(rig.source, "parameters",
                     std::to_string(parameters.rows()) + " frames of parameters, " +
                         std::to_string(frames) + " times");
  if (frames == 0) throw InputError(path, "", "the track has no frames to animate");
  for (size_t k = 0; k < frames; ++k)
    if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1])))
      throw InputError(path, "frame " + std::to_string(k),
                       "key times must increase (" + std::to_string(times[k]) + " s)");

  const TriMesh& tm = rig.neutral_mesh.trimesh;
  const size_t nv = tm.n_vertices();
  const size_t ns = rig.shapes.size();
  Builder b;
  GltfClipStats stats;
  stats.frames = frames;
  stats.targets = ns;
  stats.joints = rig.joints.size();

  // Skin: each vertex follows at most one joint (the rig applies joints in order, a skin blends).
  std::vector<int> joint_of(nv, -1);
  std::vector<float> joint_weight(nv, 0.0f);
  for (size_t j = 0; j < rig.joints.size(); ++j) {
    const Joint& joint = rig.joints[j];
    for (size_t k = 0; k < joint.vertices.size(); ++k) {
      const uint32_t v = joint.vertices[k];
      const float w = joint.weights[k];
      const std::string where = "joints[" + std::to_string(j) + "] (" + joint.name + ")";
      if (!(w >= 0.0f && w <= 1.0f))
        throw InputError(rig.source, where,
                         "vertex " + std::to_string(v) + " has weight " + std::to_string(w) +
                             "; glTF skin weights are in [0, 1]");
      if (w == 0.0f) continue;
      if (joint_of[v] >= 0)
        throw InputError(rig.source, where,
                         "vertex " + std::to_string(v) + " also follows joint '" +
                             rig.joints[static_cast<size_t>(joint_of[v])].name +
                             "'; a glTF skin blends joints where the rig applies them in order");
      joint_of[v] = static_cast<int>(j);
      joint_weight[v] = w;
    }
  }

  // Vertices: positions, the neutral's normals, the skin.
  TriMesh normals_mesh = tm;
  compute_normals(normals_mesh);
  std::vector<float> positions(nv * 3), normals(nv * 3);
  for (size_t v = 0; v < nv; ++v) {
    const OpenMesh::VertexHandle vh(static_cast<int>(v));
    for (int c = 0; c < 3; ++c) {
      positions[3 * v + c] = tm.point(vh)[c];
      normals[3 * v + c] = normals_mesh.normal(vh)[c];
    }
  }
  json attributes = {{"POSITION", b.floats(positions, 3, "VEC3", true, kArrayBuffer)},
                     {"NORMAL", b.floats(normals, 3, "VEC3", false, kArrayBuffer)}};
  const bool skinned = !rig.joints.empty();
  if (skinned) {
    const bool byte_joints = rig.joints.size() + 1 <= 255;
    std::vector<unsigned char> joints(nv * 4 * (byte_joints ? 1 : 2), 0);
    std::vector<float> weights(nv * 4, 0.0f);
    for (size_t v = 0; v < nv; ++v) {
      // Skin joint 0 is the root (identity); rig joint j is skin joint j + 1.
      weights[4 * v] = 1.0f - joint_weight[v];
      if (joint_of[v] < 0) continue;
      const uint16_t j = static_cast<uint16_t>(joint_of[v] + 1);
      weights[4 * v + 1] = joint_weight[v];
      if (byte_joints) {
        joints[4 * v + 1] = static_cast<unsigned char>(j);
      } else {
        std::memcpy(joints.data() + 2 * (4 * v + 1), &j, 2);
      }
    }
    attributes["JOINTS_0"] =
        b.accessor({{"bufferView", b.view(joints.data(), joints.size(), kArrayBuffer)},
                    {"componentType", byte_joints ? kUnsignedByte : kUnsignedShort},
                    {"count", nv},
                    {"type", "VEC4"}});
    attributes["WEIGHTS_0"] = b.floats(weights, 4, "VEC4", false, kArrayBuffer);
  }

  // Painted regions (Mesh::vertex_tint): glTF's COLOR_0 multiplies the base colour as the tint
  // multiplies the material's colour and opacity.
  const auto& tint = rig.neutral_mesh.vertex_tint;
  if (tint.size() == nv) {
    std::vector<unsigned char> colors(nv * 4);
    for (size_t v = 0; v < nv; ++v)
      for (int c = 0; c < 4; ++c)
        colors[4 * v + c] = static_cast<unsigned char>(
            std::lround(255.0f * std::clamp(tint[v][static_cast<size_t>(c)], 0.0f, 1.0f)));
    attributes["COLOR_0"] =
        b.accessor({{"bufferView", b.view(colors.data(), colors.size(), kArrayBuffer)},
                    {"componentType", kUnsignedByte},
                    {"normalized", true},
                    {"count", nv},
                    {"type", "VEC4"}});
  }

  // Morph targets, shared by every primitive.
  json targets = json::array();
  json names = json::array();
  const size_t before_targets = b.bin().size();
  for (const Blendshape& shape : rig.shapes) {
    targets.push_back({{"POSITION", target_accessor(b, shape, nv, stats.sparse_targets)}});
    names.push_back(shape.name);
  }
  stats.target_bytes = b.bin().size() - before_targets;
  stats.dense_target_bytes = ns * nv * 12;

  // One primitive per material (the same vertices), and the materials.
  const auto& face_material = rig.neutral_mesh.face_material;
  const size_t nm = std::max<size_t>(rig.neutral_mesh.materials.size(), 1);
  std::vector<std::vector<uint32_t>> indices(nm);
  for (auto f : tm.faces()) {
    const size_t fi = static_cast<size_t>(f.idx());
    const size_t m = fi < face_material.size() && face_material[fi] < nm ? face_material[fi] : 0;
    for (auto v : tm.fv_range(f)) indices[m].push_back(static_cast<uint32_t>(v.idx()));
  }
  json primitives = json::array();
  json materials = json::array();
  for (size_t m = 0; m < nm; ++m) {
    Material mat;
    if (m < rig.neutral_mesh.materials.size()) mat = rig.neutral_mesh.materials[m];
    // A part the renderer leaves out (a shading helper, rig/materials.h) is not exported either.
    if (indices[m].empty() || !mat.visible) continue;
    // rigmap's importer reads specular = 0.5 (1 - roughness) + 0.05.
    const double roughness = std::clamp(1.0 - 2.0 * (mat.specular - 0.05), 0.0, 1.0);
    // Blended as the renderer blends it: below full opacity, or painted partly clear.
    bool blend = mat.opacity < 1.0f;
    for (size_t k = 0; !blend && tint.size() == nv && k < indices[m].size(); ++k)
      blend = tint[indices[m][k]][3] < 1.0f;
    json material = {{"name", mat.name.empty() ? "material" + std::to_string(m) : mat.name},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {mat.color[0], mat.color[1], mat.color[2], mat.opacity}},
                       {"metallicFactor", 0.0},
                       {"roughnessFactor", roughness}}}};
    if (blend) material["alphaMode"] = "BLEND";
    materials.push_back(material);
    int index_accessor;
    if (nv <= 0xFFFF) {
      std::vector<uint16_t> small(indices[m].begin(), indices[m].end());
      index_accessor =
          b.accessor({{"bufferView", b.view(small.data(), small.size() * 2, kElementArrayBuffer)},
                      {"componentType", kUnsignedShort},
                      {"count", small.size()},
                      {"type", "SCALAR"}});
    } else {
      index_accessor = b.accessor(
          {{"bufferView", b.view(indices[m].data(), indices[m].size() * 4, kElementArrayBuffer)},
           {"componentType", kUnsignedInt},
           {"count", indices[m].size()},
           {"type", "SCALAR"}});
    }
    json prim = {{"attributes", attributes},
                 {"indices", index_accessor},
                 {"material", materials.size() - 1},
                 {"mode", 4}};
    if (ns) prim["targets"] = targets;
    primitives.push_back(prim);
  }
  if (primitives.empty()) throw InputError(rig.source, "", "the rig's mesh has no triangles");
  json mesh = {{"name", rig.name.empty() ? "character" : rig.name}, {"primitives", primitives}};
  if (ns) {
    mesh["weights"] = std::vector<double>(ns, 0.0);
    mesh["extras"] = {{"targetNames", names}};
  }

  // Nodes: the mesh (node 0), then the skeleton: a root at the origin and a child per joint.
  json nodes = json::array();
  nodes.push_back({{"name", mesh["name"]}, {"mesh", 0}});
  json scene_nodes = {0};
  json skins = json::array();
  if (skinned) {
    nodes[0]["skin"] = 0;
    json children = json::array();
    json skin_joints = {1};
    std::vector<float> inverse_bind(16 * (rig.joints.size() + 1), 0.0f);
    for (size_t k = 0; k <= rig.joints.size(); ++k) {
      float* m = inverse_bind.data() + 16 * k;
      m[0] = m[5] = m[10] = m[15] = 1.0f;
      if (k == 0) continue;
      const Eigen::Vector3d& pivot = rig.joints[k - 1].pivot;
      for (int c = 0; c < 3; ++c) m[12 + c] = static_cast<float>(-pivot[c]);  // column major
      children.push_back(1 + k);
      skin_joints.push_back(1 + k);
    }
    nodes.push_back({{"name", "root"}, {"children", children}});
    for (const Joint& joint : rig.joints)
      nodes.push_back({{"name", joint.name},
                       {"translation", {joint.pivot.x(), joint.pivot.y(), joint.pivot.z()}}});
    scene_nodes.push_back(1);
    skins.push_back({{"joints", skin_joints},
                     {"skeleton", 1},
                     {"inverseBindMatrices", b.floats(inverse_bind, 16, "MAT4", false)}});
  }

  // The animation: the evaluator's weights and the joints' rotations at every frame.
  const RuleSet rules(rig);
  std::vector<float> weights;
  weights.reserve(frames * ns);
  std::vector<std::vector<float>> rotations(rig.joints.size());
  std::vector<Eigen::Quaterniond> previous(rig.joints.size(), Eigen::Quaterniond::Identity());
  Eigen::VectorXd shape_weights(static_cast<Eigen::Index>(ns));
  for (size_t k = 0; k < frames; ++k) {
    const Eigen::VectorXd p = parameters.row(static_cast<Eigen::Index>(k)).transpose();
    if (p.size() != static_cast<Eigen::Index>(rig.parameter_names().size()))
      throw InputError(rig.source, "parameters",
                       std::to_string(p.size()) + " values a frame, the rig has " +
                           std::to_string(rig.parameter_names().size()));
    Eigen::VectorXd clamped(p.size());
    for (Eigen::Index q = 0; q < p.size(); ++q) clamped[q] = rules.clamp(static_cast<int>(q), p[q]);
    rules.shape_weights(clamped, shape_weights);
    for (size_t s = 0; s < ns; ++s)
      weights.push_back(static_cast<float>(shape_weights[static_cast<Eigen::Index>(s)]));
    for (size_t j = 0; j < rig.joints.size(); ++j) {
      bool moved = false;
      Eigen::Quaterniond q(rules.joint_rotation(j, clamped, moved));
      q.normalize();
      if (q.dot(previous[j]) < 0.0) q.coeffs() = -q.coeffs();  // the short way between keys
      previous[j] = q;
      for (double c : {q.x(), q.y(), q.z(), q.w()}) rotations[j].push_back(static_cast<float>(c));
    }
  }
  std::vector<float> key_times(times.begin(), times.end());
  const int input = b.floats(key_times, 1, "SCALAR", true);
  json samplers = json::array();
  json channels = json::array();
  if (ns) {
    samplers.push_back({{"input", input},
                        {"output", b.floats(weights, 1, "SCALAR", false)},
                        {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}});
  }
  for (size_t j = 0; j < rig.joints.size(); ++j) {
    samplers.push_back({{"input", input},
                        {"output", b.floats(rotations[j], 4, "VEC4", false)},
                        {"interpolation", "LINEAR"}});
    channels.push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", 2 + j}, {"path", "rotation"}}}});
  }

  std::vector<unsigned char>& bin = b.bin();
  while (bin.size() % 4) bin.push_back(0);
  json gltf = {{"asset", {{"version", "2.0"}, {"generator", "rigmap export"}}},
               {"scene", 0},
               {"scenes", {{{"nodes", scene_nodes}}}},
               {"nodes", nodes},
               {"meshes", {mesh}},
               {"materials", materials},
               {"accessors", b.accessors()},
               {"bufferViews", b.views()},
               {"buffers", {{{"byteLength", bin.size()}}}}};
  if (skinned) gltf["skins"] = skins;
  if (!channels.empty())
    gltf["animations"] = {{{"name", "clip"}, {"samplers", samplers}, {"channels", channels}}};
  rigmap::AtomicFile file(path);
  std::ostream& out = file.stream();
  if (ext == ".gltf") {
    gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
    out << gltf.dump(1) << '\n';
  } else {
    std::string text = gltf.dump();
    while (text.size() % 4) text += ' ';
    put_u32(out, 0x46546C67u);  // "glTF"
    put_u32(out, 2);
    put_u32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    put_u32(out, static_cast<uint32_t>(text.size()));
    put_u32(out, 0x4E4F534Au);  // "JSON"
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    put_u32(out, static_cast<uint32_t>(bin.size()));
    put_u32(out, 0x004E4942u);  // "BIN\0"
    out.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
  }
  stats.bytes = static_cast<size_t>(out.tellp());
  file.commit();
  return stats;
}

GltfClipStats write_gltf_clip(const Rig& rig, const retarget::Sequence& track,
                              const std::string& track_name, const std::string& path) {
  if (!(track.fps > 0.0))
    throw InputError(track_name, "fps", "a frame rate above 0 is needed for key times");
  const BoundTrack bound = bind_track(track, rig, track_name);
  std::vector<double> times;
  for (const int64_t frame : track.frames)
    times.push_back(static_cast<double>(frame - track.frames.front()) / track.fps);
  return write_gltf_clip(rig, bound.parameters, times, path);
}

}  // namespace rig
