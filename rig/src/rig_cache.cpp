#include "rig_cache.h"

#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "base/atomic_file.h"

namespace fs = std::filesystem;

namespace rig::detail {

namespace {

// Changes whenever the layout below or what the importer computes changes.
constexpr char kMagic[8] = {'R', 'I', 'G', 'C', 'A', 'C', 'H', '2'};
constexpr uint32_t kEndianCheck = 0x01020304;

// Little binary writer / checked reader of plain values and arrays.
struct Out {
  std::ostream& os;
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    os.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <typename T>
  void array(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    os.write(reinterpret_cast<const char*>(v.data()),
             static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void string(const std::string& s) {
    put<uint64_t>(s.size());
    os.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct In {
  const char* p;
  const char* end;
  bool ok = true;
  template <typename T>
  T get() {
    T v{};
    if (ok && static_cast<size_t>(end - p) >= sizeof v) {
      std::memcpy(&v, p, sizeof v);
      p += sizeof v;
    } else {
      ok = false;
    }
    return v;
  }
  template <typename T>
  std::vector<T> array() {
    const uint64_t n = get<uint64_t>();
    std::vector<T> v;
    if (!ok || n > static_cast<uint64_t>(end - p) / sizeof(T)) {
      ok = false;
      return v;
    }
    v.resize(n);
    std::memcpy(v.data(), p, n * sizeof(T));
    p += n * sizeof(T);
    return v;
  }
  std::string string() {
    const std::vector<char> c = array<char>();
    return std::string(c.begin(), c.end());
  }
};

bool read_file(const std::string& path, std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  text.clear();
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool ok = !std::ferror(f);
  std::fclose(f);
  return ok;
}

}  // namespace

std::string rig_cache_dir(const std::string& configured) {
  if (!configured.empty()) return configured;
  const char* env = std::getenv("RIGMAP_CACHE_DIR");
  return env ? std::string(env) : std::string();
}

std::string rig_cache_file(const std::string& cache_dir, const std::string& obj_dir,
                           double tolerance) {
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(obj_dir)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj" || ext == ".mtl") inputs.push_back(e.path());
  }
  std::sort(inputs.begin(), inputs.end());
  XXH3_state_t* state = XXH3_createState();
  XXH3_128bits_reset(state);
  XXH3_128bits_update(state, kMagic, sizeof kMagic);
  XXH3_128bits_update(state, &tolerance, sizeof tolerance);
  std::vector<char> buf(1 << 20);
  for (const fs::path& p : inputs) {
    const std::string name = p.filename().string();
    const uint64_t len = name.size();
    XXH3_128bits_update(state, &len, sizeof len);
    XXH3_128bits_update(state, name.data(), name.size());
    std::FILE* f = std::fopen(p.string().c_str(), "rb");
    uint64_t size = 0;
    if (f) {
      size_t n;
      while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
        XXH3_128bits_update(state, buf.data(), n);
        size += n;
      }
      std::fclose(f);
    }
    XXH3_128bits_update(state, &size, sizeof size);  // separates one file from the next
  }
  const XXH128_hash_t h = XXH3_128bits_digest(state);
  XXH3_freeState(state);
  char hex[40];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return (fs::path(cache_dir) / ("objfolder-" + std::string(hex) + ".rigcache")).string();
}

bool read_rig_cache(const std::string& file, Rig& out) {
  std::string bytes;
  if (!read_file(file, bytes)) return false;
  In in{bytes.data(), bytes.data() + bytes.size()};
  char magic[8];
  for (char& c : magic) c = in.get<char>();
  if (!in.ok || std::memcmp(magic, kMagic, sizeof kMagic) != 0 ||
      in.get<uint32_t>() != kEndianCheck)
    return false;
  ObjText t;
  t.positions = in.array<OpenMesh::Vec3f>();
  t.polygon_sizes = in.array<uint32_t>();
  t.corners = in.array<uint32_t>();
  t.triangle_material = in.array<uint16_t>();
  const uint64_t nm = in.get<uint64_t>();
  if (!in.ok || nm == 0 || nm > 65535) return false;
  std::vector<Material> materials(nm);
  for (Material& m : materials) {
    m.name = in.string();
    for (float& c : m.color) c = in.get<float>();
    m.specular = in.get<float>();
    m.shininess = in.get<float>();
    m.opacity = in.get<float>();
    m.visible = in.get<uint8_t>() != 0;
    t.material_names.push_back(m.name);
  }
  const uint64_t ns = in.get<uint64_t>();
  if (!in.ok || ns > bytes.size()) return false;
  std::vector<Blendshape> shapes(ns);
  for (Blendshape& s : shapes) {
    s.name = in.string();
    s.vertices = in.array<uint32_t>();
    const std::vector<float> d = in.array<float>();
    if (!in.ok || d.size() != 3 * s.vertices.size()) return false;
    for (const uint32_t v : s.vertices)
      if (v >= t.positions.size()) return false;
    s.deltas.resize(s.vertices.size());
    for (size_t k = 0; k < s.vertices.size(); ++k)
      s.deltas[k] = {d[3 * k], d[3 * k + 1], d[3 * k + 2]};
  }
  for (char c : kMagic) in.ok = in.ok && in.get<char>() == c;  // the trailer: the file is whole
  if (!in.ok || in.p != in.end) return false;
  // The polygons must be consistent before TriMesh sees them.
  size_t corners = 0, triangles = 0;
  for (const uint32_t n : t.polygon_sizes) {
    if (n < 3) return false;
    corners += n;
    triangles += n - 2;
  }
  if (corners != t.corners.size() || triangles != t.triangle_material.size() || triangles == 0)
    return false;
  for (const uint32_t c : t.corners)
    if (c >= t.positions.size()) return false;
  for (const uint16_t m : t.triangle_material)
    if (m >= materials.size()) return false;
  Mesh mesh;
  if (!mesh_from_obj(t, file, mesh)) return false;
  mesh.materials = std::move(materials);
  out.neutral_mesh = std::move(mesh);
  out.shapes = std::move(shapes);
  return true;
}

void write_rig_cache(const std::string& file, const ObjText& neutral, const Rig& rig) {
  try {
    fs::create_directories(fs::path(file).parent_path());
    rigmap::write_file_atomically(file, [&](std::ostream& os) {
      Out out{os};
      for (char c : kMagic) out.put(c);
      out.put(kEndianCheck);
      out.array(neutral.positions);
      out.array(neutral.polygon_sizes);
      out.array(neutral.corners);
      out.array(rig.neutral_mesh.face_material);
      out.put<uint64_t>(rig.neutral_mesh.materials.size());
      for (const Material& m : rig.neutral_mesh.materials) {
        out.string(m.name);
        for (const float c : m.color) out.put(c);
        out.put(m.specular);
        out.put(m.shininess);
        out.put(m.opacity);
        out.put<uint8_t>(m.visible ? 1 : 0);
      }
      out.put<uint64_t>(rig.shapes.size());
      for (const Blendshape& s : rig.shapes) {
        out.string(s.name);
        out.array(s.vertices);
        std::vector<float> d;
        d.reserve(3 * s.deltas.size());
        for (const Eigen::Vector3f& v : s.deltas) d.insert(d.end(), {v.x(), v.y(), v.z()});
        out.array(d);
      }
      for (char c : kMagic) out.put(c);
    });
  } catch (const std::exception&) {
    // An unwritable cache folder costs the next load its time, nothing else.
  }
}

}  // namespace rig::detail
