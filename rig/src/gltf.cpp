// glTF 2.0 / GLB morph targets, through Debian's libtinygltf (linked, not compiled in).
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "rig/error.h"
#include "rig/gltf_export.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace rig {

namespace {

// Images are not needed for a rig: skip decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// The most vertices a mesh may have: an accessor declaring more is refused before anything is
// sized by it.
constexpr size_t kMaxVertices = 50000000;

const char* const kUndecodable[] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                    "KHR_meshopt_compression"};

class GltfReader {
 public:
  GltfReader(const std::string& file, const tinygltf::Model& m) : file_(file), m_(m) {}

  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw InputError(file_, where, msg);
  }

  // Bytes of element i of an accessor through its buffer view, bounds-checked.
  const unsigned char* view_bytes(int view_index, size_t byte_offset, size_t stride,
                                  size_t elem_size, size_t count, const std::string& where) const {
    if (view_index < 0 || static_cast<size_t>(view_index) >= m_.bufferViews.size())
      fail(where, "bufferView " + std::to_string(view_index) + " does not exist");
    const tinygltf::BufferView& bv = m_.bufferViews[static_cast<size_t>(view_index)];
    for (const char* ext : kUndecodable)
      if (bv.extensions.count(ext))
        fail(where, std::string("bufferView uses ") + ext + ", which rigmap cannot decode");
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= m_.buffers.size())
      fail(where, "bufferView " + std::to_string(view_index) + " names buffer " +
                      std::to_string(bv.buffer) + " which does not exist");
    const tinygltf::Buffer& buf = m_.buffers[static_cast<size_t>(bv.buffer)];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
      fail(where, "bufferView " + std::to_string(view_index) + " runs past its buffer (" +
                      std::to_string(bv.byteOffset + bv.byteLength) + " > " +
                      std::to_string(buf.data.size()) + " bytes)");
    // In this order so that nothing overflows: offset, then the last element's end.
    if (count > 0 &&
        (byte_offset > bv.byteLength || elem_size > bv.byteLength - byte_offset ||
         (stride > 0 && count - 1 > (bv.byteLength - byte_offset - elem_size) / stride)))
      fail(where, "accessor runs past its bufferView (" + std::to_string(count) + " elements of " +
                      std::to_string(elem_size) + " bytes, stride " + std::to_string(stride) +
                      ", from byte " + std::to_string(byte_offset) + " of " +
                      std::to_string(bv.byteLength) + ")");
    return buf.data.data() + bv.byteOffset + byte_offset;
  }

  const tinygltf::Accessor& accessor(int index, const std::string& where) const {
    if (index < 0 || static_cast<size_t>(index) >= m_.accessors.size())
      fail(where, "accessor " + std::to_string(index) + " does not exist");
    return m_.accessors[static_cast<size_t>(index)];
  }

  std::vector<Eigen::Vector3f> vec3(int index, const std::string& where) const {
    const tinygltf::Accessor& a = accessor(index, where);
    const std::string w = where + " (accessor " + std::to_string(index) + ")";
    if (a.type != TINYGLTF_TYPE_VEC3) fail(w, "expected a VEC3 accessor");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      fail(w, "componentType " + std::to_string(a.componentType) +
                  " is not FLOAT (quantized positions, KHR_mesh_quantization, are not read)");
    if (a.count > kMaxVertices)
      fail(w, "count " + std::to_string(a.count) +
                  " is more than the 50,000,000 vertices rigmap reads");
    std::vector<Eigen::Vector3f> out(a.count, Eigen::Vector3f::Zero());
    if (a.bufferView >= 0) {
      const size_t stride = a.bufferView >= 0 &&
                                    static_cast<size_t>(a.bufferView) < m_.bufferViews.size() &&
                                    m_.bufferViews[static_cast<size_t>(a.bufferView)].byteStride
                                ? m_.bufferViews[static_cast<size_t>(a.bufferView)].byteStride
                                : 12;
      if (stride < 12) fail(w, "byteStride " + std::to_string(stride) + " is less than 12");
      const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, stride, 12, a.count, w);
      for (size_t i = 0; i < a.count; ++i) std::memcpy(out[i].data(), p + i * stride, 12);
    }
    if (a.sparse.isSparse) {
      const size_t n = static_cast<size_t>(std::max(a.sparse.count, 0));
      const int ct = a.sparse.indices.componentType;
      const size_t isz = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                         : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                         : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                        : 0;
      if (isz == 0) fail(w + ".sparse.indices", "bad componentType");
      const unsigned char* ip =
          view_bytes(a.sparse.indices.bufferView, static_cast<size_t>(a.sparse.indices.byteOffset),
                     isz, isz, n, w + ".sparse.indices");
      const unsigned char* vp =
          view_bytes(a.sparse.values.bufferView, static_cast<size_t>(a.sparse.values.byteOffset),
                     12, 12, n, w + ".sparse.values");
      for (size_t k = 0; k < n; ++k) {
        uint32_t idx = 0;
        if (isz == 1) idx = ip[k];
        if (isz == 2) {
          uint16_t s;
          std::memcpy(&s, ip + 2 * k, 2);
          idx = s;
        }
        if (isz == 4) std::memcpy(&idx, ip + 4 * k, 4);
        if (idx >= a.count)
          fail(w + ".sparse.indices", "index " + std::to_string(idx) + " out of range");
        std::memcpy(out[idx].data(), vp + 12 * k, 12);
      }
    }
    for (size_t i = 0; i < out.size(); ++i)
      if (!out[i].allFinite()) fail(w, "element " + std::to_string(i) + " is not finite");
    return out;
  }

  // A non-sparse accessor of `components` numbers an element (FLOAT, or unsigned integers read
  // as they are), as doubles; count elements at most `max_count`.
  std::vector<double> numbers(int index, int type, size_t components, size_t max_count,
                              const std::string& where) const {
    const tinygltf::Accessor& a = accessor(index, where);
    const std::string w = where + " (accessor " + std::to_string(index) + ")";
    if (a.type != type) fail(w, "expected " + std::to_string(components) + " components");
    if (a.sparse.isSparse || a.bufferView < 0) fail(w, "expected a plain buffer view");
    if (a.count > max_count) fail(w, "count " + std::to_string(a.count) + " is too many");
    const int ct = a.componentType;
    const size_t csz = ct == TINYGLTF_COMPONENT_TYPE_FLOAT            ? 4
                       : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                       : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                       : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                      : 0;
    if (csz == 0) fail(w, "componentType " + std::to_string(ct) + " is not read");
    if (static_cast<size_t>(a.bufferView) >= m_.bufferViews.size())
      fail(w, "bufferView " + std::to_string(a.bufferView) + " does not exist");
    const size_t elem = csz * components;
    const size_t given = m_.bufferViews[static_cast<size_t>(a.bufferView)].byteStride;
    const size_t stride = given ? given : elem;
    const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, stride, elem, a.count, w);
    std::vector<double> out(a.count * components);
    for (size_t i = 0; i < a.count; ++i)
      for (size_t c = 0; c < components; ++c) {
        const unsigned char* q = p + i * stride + c * csz;
        double v = 0.0;
        if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
          float f;
          std::memcpy(&f, q, 4);
          v = f;
        } else if (csz == 4) {
          uint32_t u;
          std::memcpy(&u, q, 4);
          v = u;
        } else if (csz == 2) {
          uint16_t u;
          std::memcpy(&u, q, 2);
          v = u;
        } else {
          v = *q;
        }
        if (!std::isfinite(v)) fail(w, "element " + std::to_string(i) + " is not finite");
        out[i * components + c] = v;
      }
    return out;
  }

  std::vector<uint32_t> indices(int index, size_t vertex_count, const std::string& where) const {
    const tinygltf::Accessor& a = accessor(index, where);
    const std::string w = where + " (accessor " + std::to_string(index) + ")";
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(w, "indices must be SCALAR");
    const int ct = a.componentType;
    const size_t isz = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                       : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                       : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                      : 0;
    if (isz == 0) fail(w, "indices must be unsigned byte, short or int");
    if (a.bufferView < 0 || a.sparse.isSparse) fail(w, "indices must be a plain buffer view");
    if (static_cast<size_t>(a.bufferView) >= m_.bufferViews.size())
      fail(w, "bufferView " + std::to_string(a.bufferView) + " does not exist");
    const tinygltf::BufferView& bv = m_.bufferViews[static_cast<size_t>(a.bufferView)];
    const size_t stride = bv.byteStride ? bv.byteStride : isz;
    const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, stride, isz, a.count, w);
    std::vector<uint32_t> out(a.count);
    for (size_t k = 0; k < a.count; ++k) {
      uint32_t idx = 0;
      if (isz == 1) idx = p[k * stride];
      if (isz == 2) {
        uint16_t s;
        std::memcpy(&s, p + k * stride, 2);
        idx = s;
      }
      if (isz == 4) std::memcpy(&idx, p + k * stride, 4);
      if (idx >= vertex_count)
        fail(w,
             "index " + std::to_string(idx) + " >= vertex count " + std::to_string(vertex_count));
      out[k] = idx;
    }
    return out;
  }

 private:
  std::string file_;
  const tinygltf::Model& m_;
};

Eigen::Matrix4d node_matrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[static_cast<size_t>(4 * c + r)];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                 .normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

}  // namespace

namespace {

bool checked_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* check) {
  try {
    (*static_cast<const std::function<void(const std::string&)>*>(check))(path);
  } catch (const std::exception& e) {
    if (err) *err += e.what();
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, path, nullptr);
}

}  // namespace

namespace {

// Reads the file into `model` (external files through options.check_read); InputError for
// what tinygltf refuses and for compressed data.
void load_model(const std::string& path, const LoadOptions& options, tinygltf::Model& model) {
  if (!fs::is_regular_file(path)) throw InputError(path, "", "no such glTF file");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  if (options.check_read) {
    options.check_read(path);
    // Every file tinygltf opens besides this one (external buffers and images) passes the check
    // first; a refusal becomes tinygltf's error.
    tinygltf::FsCallbacks fs_callbacks{
        &tinygltf::FileExists, &tinygltf::ExpandFilePath, &checked_read, &tinygltf::WriteWholeFile,
        const_cast<std::function<void(const std::string&)>*>(&options.check_read)};
    loader.SetFsCallbacks(fs_callbacks);
  }
  std::string err, warn;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  for (const std::string& e : model.extensionsRequired)
    for (const char* u : kUndecodable)
      if (e == u)
        throw InputError(
            path, "extensionsRequired",
            "uses " + e + ", which rigmap cannot decode (re-export without compression)");
  if (!ok)
    throw InputError(path, "",
                     "tinygltf: " + (err.empty() ? std::string("cannot read the file") : err));
}

}  // namespace

Rig import_gltf(const std::string& path, const LoadOptions& options) {
  tinygltf::Model model;
  load_model(path, options, model);
  GltfReader rd(path, model);

  // Which meshes: those with morph targets, else all.
  std::vector<char> has_targets(model.meshes.size(), 0);
  bool any = false;
  for (size_t i = 0; i < model.meshes.size(); ++i)
    for (const auto& prim : model.meshes[i].primitives)
      if (!prim.targets.empty()) has_targets[i] = 1, any = true;
  // Instances: nodes reaching a mesh, with world transforms (identity for skinned meshes).
  struct Instance {
    int mesh;
    Eigen::Matrix4d world;
  };
  std::vector<Instance> instances;
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && static_cast<size_t>(model.defaultScene) < model.scenes.size()
            ? model.defaultScene
            : 0;
    roots = model.scenes[static_cast<size_t>(s)].nodes;
  } else {
    std::vector<char> child(model.nodes.size(), 0);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<size_t>(c) < child.size()) child[static_cast<size_t>(c)] = 1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (int r : roots) stack.emplace_back(r, Eigen::Matrix4d::Identity());
  size_t guard = 0;
  while (!stack.empty()) {
    auto [ni, parent] = stack.back();
    stack.pop_back();
    if (ni < 0 || static_cast<size_t>(ni) >= model.nodes.size())
      throw InputError(path, "nodes", "node " + std::to_string(ni) + " does not exist");
    if (++guard > 100000) throw InputError(path, "nodes", "the node hierarchy has a cycle");
    const tinygltf::Node& n = model.nodes[static_cast<size_t>(ni)];
    const Eigen::Matrix4d world = parent * node_matrix(n);
    if (n.mesh >= 0) {
      if (static_cast<size_t>(n.mesh) >= model.meshes.size())
        throw InputError(path, "nodes[" + std::to_string(ni) + "].mesh", "mesh does not exist");
      if (!any || has_targets[static_cast<size_t>(n.mesh)])
        instances.push_back({n.mesh, n.skin >= 0 ? Eigen::Matrix4d::Identity() : world});
    }
    for (int c : n.children) stack.emplace_back(c, world);
  }
  if (instances.empty()) throw InputError(path, "", "no mesh in the scene");

  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<uint32_t, 3>> tris;
  std::vector<uint16_t> tri_mat;
  std::vector<Material> materials;
  std::map<int, uint16_t> material_of;
  std::map<std::string, size_t> shape_of;
  std::vector<std::string> shape_names;
  std::vector<double> shape_default;
  std::vector<std::vector<std::pair<uint32_t, Eigen::Vector3f>>> shape_deltas;
  auto material_index = [&](int material) -> uint16_t {
    auto mit = material_of.find(material);
    if (mit != material_of.end()) return mit->second;
    Material m;
    if (material >= 0 && static_cast<size_t>(material) < model.materials.size()) {
      const tinygltf::Material& gm = model.materials[static_cast<size_t>(material)];
      m.name = gm.name.empty() ? "material" + std::to_string(material) : gm.name;
      const auto& bc = gm.pbrMetallicRoughness.baseColorFactor;
      if (bc.size() >= 3) m.color = {float(bc[0]), float(bc[1]), float(bc[2])};
      if (gm.alphaMode == "BLEND" && bc.size() >= 4) m.opacity = float(bc[3]);
      m.specular = float(0.5 * (1.0 - gm.pbrMetallicRoughness.roughnessFactor) + 0.05);
    } else {
      m.name = "default";
    }
    const uint16_t index = static_cast<uint16_t>(materials.size());
    materials.push_back(m);
    material_of[material] = index;
    return index;
  };
  for (const Instance& inst : instances) {
    // (POSITION, target POSITIONs) -> (first vertex, count) among this instance's primitives.
    std::map<std::vector<int>, std::pair<uint32_t, size_t>> shared_vertices;
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(inst.mesh)];
    const std::string mkey = "meshes[" + std::to_string(inst.mesh) + "]";
    std::vector<std::string> names;
    if (mesh.extras.Has("targetNames")) {
      const tinygltf::Value& tn = mesh.extras.Get("targetNames");
      for (size_t k = 0; tn.IsArray() && k < tn.ArrayLen(); ++k)
        names.push_back(tn.Get(static_cast<int>(k)).IsString()
                            ? tn.Get(static_cast<int>(k)).Get<std::string>()
                            : "");
    }
    const Eigen::Matrix3d lin = inst.world.topLeftCorner<3, 3>();
    const Eigen::Vector3d off = inst.world.topRightCorner<3, 1>();
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const std::string pkey = mkey + ".primitives[" + std::to_string(pi) + "]";
      for (const char* u : kUndecodable)
        if (prim.extensions.count(u))
          throw InputError(path, pkey + ".extensions",
                           std::string("uses ") + u + ", which rigmap cannot decode");
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
        throw InputError(path, pkey + ".mode",
                         "only TRIANGLES (4) are read, found " + std::to_string(prim.mode));
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end())
        throw InputError(path, pkey + ".attributes", "no POSITION");
      // A primitive with the POSITION and targets of an earlier one of this instance shares its
      // vertices (one vertex set, a primitive per material, as rigmap export writes).
      std::vector<int> key{pos_it->second};
      for (const auto& target : prim.targets) {
        auto it = target.find("POSITION");
        key.push_back(it == target.end() ? -1 : it->second);
      }
      auto shared = shared_vertices.find(key);
      if (shared != shared_vertices.end()) {
        const size_t count = shared->second.second;
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
          idx = rd.indices(prim.indices, count, pkey + ".indices");
        } else {
          for (size_t k = 0; k < count; ++k) idx.push_back(static_cast<uint32_t>(k));
        }
        if (idx.size() % 3)
          throw InputError(path, pkey + ".indices", "count is not a multiple of 3");
        const uint16_t mat = material_index(prim.material);
        const uint32_t base = shared->second.first;
        for (size_t k = 0; k + 2 < idx.size(); k += 3) {
          tris.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
          tri_mat.push_back(mat);
        }
        continue;
      }
      const std::vector<Eigen::Vector3f> p = rd.vec3(pos_it->second, pkey + ".attributes.POSITION");
      shared_vertices[key] = {static_cast<uint32_t>(positions.size()), p.size()};
      if (p.size() > kMaxVertices - positions.size())
        throw InputError(
            path, pkey + ".attributes.POSITION",
            "the scene's meshes add up to more than the 50,000,000 vertices rigmap reads");
      const uint32_t base = static_cast<uint32_t>(positions.size());
      for (const auto& q : p) {
        positions.push_back((lin * q.cast<double>() + off).cast<float>());
        if (!positions.back().allFinite())
          throw InputError(path, pkey + ".attributes.POSITION",
                           "a vertex is not finite after its node's transform");
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        idx = rd.indices(prim.indices, p.size(), pkey + ".indices");
      } else {
        idx.resize(p.size());
        for (size_t k = 0; k < p.size(); ++k) idx[k] = static_cast<uint32_t>(k);
      }
      if (idx.size() % 3) throw InputError(path, pkey + ".indices", "count is not a multiple of 3");
      const uint16_t mat = material_index(prim.material);
      for (size_t k = 0; k + 2 < idx.size(); k += 3) {
        tris.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
        tri_mat.push_back(mat);
      }
      for (size_t t = 0; t < prim.targets.size(); ++t) {
        const std::string tkey = pkey + ".targets[" + std::to_string(t) + "]";
        std::string name =
            t < names.size() && !names[t].empty() ? names[t] : "target" + std::to_string(t);
        auto sit = shape_of.find(name);
        if (sit == shape_of.end()) {
          sit = shape_of.emplace(name, shape_names.size()).first;
          shape_names.push_back(name);
          shape_default.push_back(t < mesh.weights.size() ? mesh.weights[t] : 0.0);
          shape_deltas.emplace_back();
        }
        auto ait = prim.targets[t].find("POSITION");
        if (ait == prim.targets[t].end()) continue;
        const std::vector<Eigen::Vector3f> d = rd.vec3(ait->second, tkey + ".POSITION");
        if (d.size() != p.size())
          throw InputError(path, tkey + ".POSITION",
                           "has " + std::to_string(d.size()) + " elements, the primitive " +
                               std::to_string(p.size()));
        for (size_t k = 0; k < d.size(); ++k) {
          const Eigen::Vector3f w = (lin * d[k].cast<double>()).cast<float>();
          if (w.cwiseAbs().maxCoeff() > options.delta_tolerance)
            shape_deltas[sit->second].emplace_back(base + static_cast<uint32_t>(k), w);
        }
      }
    }
  }
  if (tris.empty()) throw InputError(path, "", "no triangles");

  // Build the TriMesh; a face OpenMesh refuses (non-manifold) gets its own copies of its vertices.
  Rig rig;
  rig.source = path;
  rig.name = fs::path(path).stem().string();
  TriMesh& tm = rig.neutral_mesh.trimesh;
  std::vector<uint32_t> source;  // trimesh vertex -> glTF vertex
  for (size_t v = 0; v < positions.size(); ++v) {
    tm.add_vertex(TriMesh::Point(positions[v].x(), positions[v].y(), positions[v].z()));
    source.push_back(static_cast<uint32_t>(v));
  }
  std::vector<std::vector<uint32_t>> copies(positions.size());
  for (size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate index triple
    std::array<OpenMesh::VertexHandle, 3> vh;
    for (int k = 0; k < 3; ++k)
      vh[static_cast<size_t>(k)] =
          OpenMesh::VertexHandle(static_cast<int>(t[static_cast<size_t>(k)]));
    OpenMesh::FaceHandle fh = tm.add_face(vh[0], vh[1], vh[2]);
    if (!fh.is_valid()) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t s = t[static_cast<size_t>(k)];
        vh[static_cast<size_t>(k)] =
            tm.add_vertex(tm.point(OpenMesh::VertexHandle(static_cast<int>(s))));
        copies[s].push_back(static_cast<uint32_t>(vh[static_cast<size_t>(k)].idx()));
        source.push_back(s);
      }
      fh = tm.add_face(vh[0], vh[1], vh[2]);
      if (!fh.is_valid())
        throw InputError(path, "triangle " + std::to_string(f), "cannot be added");
    }
    rig.neutral_mesh.face_material.push_back(tri_mat[f]);
  }
  rig.neutral_mesh.materials = materials;
  compute_normals(tm);
  for (size_t s = 0; s < shape_names.size(); ++s) {
    Blendshape b;
    b.name = shape_names[s];
    b.default_weight = shape_default[s];
    for (const auto& [v, d] : shape_deltas[s]) {
      b.vertices.push_back(v);
      b.deltas.push_back(d);
      for (uint32_t c : copies[v]) {
        b.vertices.push_back(c);
        b.deltas.push_back(d);
      }
    }
    rig.shapes.push_back(std::move(b));
  }
  rig.index();
  return rig;
}

GltfClip read_gltf_clip(const std::string& path) {
  tinygltf::Model model;
  load_model(path, LoadOptions{}, model);
  const GltfReader rd(path, model);
  GltfClip clip;
  // The first skinned mesh node, else the first mesh node.
  int mesh_node = -1;
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    if (model.nodes[i].mesh < 0) continue;
    if (mesh_node < 0) mesh_node = static_cast<int>(i);
    if (model.nodes[i].skin >= 0) {
      mesh_node = static_cast<int>(i);
      break;
    }
  }
  if (mesh_node < 0) throw InputError(path, "nodes", "no node has a mesh");
  const tinygltf::Node& node = model.nodes[static_cast<size_t>(mesh_node)];
  if (static_cast<size_t>(node.mesh) >= model.meshes.size() ||
      model.meshes[static_cast<size_t>(node.mesh)].primitives.empty())
    throw InputError(path, "nodes[" + std::to_string(mesh_node) + "].mesh", "no primitives");
  const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(node.mesh)];
  const size_t targets = mesh.primitives[0].targets.size();

  // The first animation's channels: this node's weights, and rotations of any node.
  std::map<int, std::vector<double>> rotation_of;  // node -> #keys x 4 (x, y, z, w)
  if (!model.animations.empty()) {
    const tinygltf::Animation& animation = model.animations[0];
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      const std::string where = "animations[0].channels[" + std::to_string(c) + "]";
      if (channel.sampler < 0 || static_cast<size_t>(channel.sampler) >= animation.samplers.size())
        throw InputError(path, where, "sampler does not exist");
      const tinygltf::AnimationSampler& sampler =
          animation.samplers[static_cast<size_t>(channel.sampler)];
      const std::vector<double> times =
          rd.numbers(sampler.input, TINYGLTF_TYPE_SCALAR, 1, kMaxVertices, where + ".input");
      if (clip.times.empty()) clip.times = times;
      if (times != clip.times) throw InputError(path, where, "key times differ between channels");
      if (channel.target_path == "weights" && channel.target_node == mesh_node) {
        const std::vector<double> w =
            rd.numbers(sampler.output, TINYGLTF_TYPE_SCALAR, 1, kMaxVertices, where + ".output");
        if (w.size() != times.size() * targets)
          throw InputError(path, where, "expected " + std::to_string(targets) + " weights a key");
        clip.weights = Eigen::Map<
            const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            w.data(), static_cast<Eigen::Index>(times.size()), static_cast<Eigen::Index>(targets));
      } else if (channel.target_path == "rotation") {
        std::vector<double> r =
            rd.numbers(sampler.output, TINYGLTF_TYPE_VEC4, 4, kMaxVertices, where + ".output");
        if (r.size() != times.size() * 4) throw InputError(path, where, "expected a key a time");
        rotation_of[channel.target_node] = std::move(r);
      } else {
        throw InputError(path, where, "only weights and rotations are read back");
      }
    }
  }
  const size_t keys = clip.times.size();
  if (clip.weights.size() == 0)
    clip.weights =
        Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(keys), static_cast<Eigen::Index>(targets));
  if (node.skin < 0) return clip;

  // The skin: JOINTS_0 / WEIGHTS_0 of the first primitive, joint matrices at every key.
  if (static_cast<size_t>(node.skin) >= model.skins.size())
    throw InputError(path, "nodes[" + std::to_string(mesh_node) + "].skin", "does not exist");
  const tinygltf::Skin& skin = model.skins[static_cast<size_t>(node.skin)];
  const tinygltf::Primitive& prim = mesh.primitives[0];
  auto joints_it = prim.attributes.find("JOINTS_0");
  auto weights_it = prim.attributes.find("WEIGHTS_0");
  if (joints_it == prim.attributes.end() || weights_it == prim.attributes.end())
    throw InputError(path, "meshes[" + std::to_string(node.mesh) + "]", "no JOINTS_0/WEIGHTS_0");
  const std::vector<double> j =
      rd.numbers(joints_it->second, TINYGLTF_TYPE_VEC4, 4, kMaxVertices, "JOINTS_0");
  const std::vector<double> w =
      rd.numbers(weights_it->second, TINYGLTF_TYPE_VEC4, 4, kMaxVertices, "WEIGHTS_0");
  if (j.size() != w.size()) throw InputError(path, "WEIGHTS_0", "count differs from JOINTS_0");
  for (size_t v = 0; v < j.size() / 4; ++v) {
    std::array<int, 4> joints{};
    std::array<float, 4> weights{};
    for (size_t k = 0; k < 4; ++k) {
      if (j[4 * v + k] >= static_cast<double>(skin.joints.size()))
        throw InputError(path, "JOINTS_0", "vertex " + std::to_string(v) + ": no such joint");
      joints[k] = static_cast<int>(j[4 * v + k]);
      weights[k] = static_cast<float>(w[4 * v + k]);
    }
    clip.skin_joints.push_back(joints);
    clip.skin_weights.push_back(weights);
  }
  std::vector<double> inverse_bind;
  if (skin.inverseBindMatrices >= 0)
    inverse_bind = rd.numbers(skin.inverseBindMatrices, TINYGLTF_TYPE_MAT4, 16, kMaxVertices,
                              "skins[" + std::to_string(node.skin) + "].inverseBindMatrices");
  if (!inverse_bind.empty() && inverse_bind.size() != 16 * skin.joints.size())
    throw InputError(path, "skins", "one inverse bind matrix a joint expected");
  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t i = 0; i < model.nodes.size(); ++i)
    for (int c : model.nodes[i].children)
      if (c >= 0 && static_cast<size_t>(c) < parent.size()) parent[static_cast<size_t>(c)] = int(i);
  for (size_t key = 0; key < std::max<size_t>(keys, 1); ++key) {
    auto local = [&](int n) {
      tinygltf::Node copy = model.nodes[static_cast<size_t>(n)];
      auto r = rotation_of.find(n);
      if (r != rotation_of.end())
        copy.rotation.assign(r->second.begin() + 4 * long(key),
                             r->second.begin() + 4 * long(key) + 4);
      return node_matrix(copy);
    };
    std::vector<Eigen::Matrix4d> matrices;
    for (size_t k = 0; k < skin.joints.size(); ++k) {
      int n = skin.joints[k];
      if (n < 0 || static_cast<size_t>(n) >= model.nodes.size())
        throw InputError(path, "skins", "joint node " + std::to_string(n) + " does not exist");
      Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
      for (size_t guard = 0; n >= 0; n = parent[static_cast<size_t>(n)]) {
        if (++guard > model.nodes.size()) throw InputError(path, "nodes", "a cycle");
        world = local(n) * world;
      }
      Eigen::Matrix4d ibm = Eigen::Matrix4d::Identity();
      if (!inverse_bind.empty())
        ibm = Eigen::Map<const Eigen::Matrix4d>(inverse_bind.data() + 16 * k);  // column major
      matrices.push_back(world * ibm);
    }
    clip.joint_matrices.push_back(std::move(matrices));
  }
  return clip;
}

void GltfClip::skin(size_t key, std::vector<Eigen::Vector3d>& positions) const {
  if (skin_joints.empty() || key >= joint_matrices.size()) return;
  const std::vector<Eigen::Matrix4d>& m = joint_matrices[key];
  for (size_t v = 0; v < positions.size() && v < skin_joints.size(); ++v) {
    Eigen::Vector4d p = Eigen::Vector4d::Zero();
    const Eigen::Vector4d h(positions[v].x(), positions[v].y(), positions[v].z(), 1.0);
    for (size_t k = 0; k < 4; ++k)
      if (skin_weights[v][k] != 0.0f)
        p += double(skin_weights[v][k]) * (m[static_cast<size_t>(skin_joints[v][k])] * h);
    positions[v] = p.head<3>();
  }
}

}  // namespace rig
