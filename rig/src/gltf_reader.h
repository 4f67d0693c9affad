#pragma once
// Private to the rig library: reading glTF 2.0 / GLB through Debian's libtinygltf (linked, not
// compiled in), shared by the importer (import_gltf, gltf_import.cpp) and the clip reader
// (read_gltf_clip, gltf_clip_read.cpp).

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "rig/error.h"
#include "rig/rig_io.h"

namespace rig::gltf {

// The most vertices a mesh may have: an accessor declaring more is refused before anything is
// sized by it.
constexpr size_t kMaxVertices = 50000000;

// Compression extensions rigmap cannot decode.
inline const char* const kUndecodable[] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression",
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

// A node's local transform: its matrix, else translation x rotation x scale.
Eigen::Matrix4d node_matrix(const tinygltf::Node& n);

// Reads the file into `model` (external files through options.check_read); InputError for
// what tinygltf refuses and for compressed data.
void load_model(const std::string& path, const LoadOptions& options, tinygltf::Model& model);

}  // namespace rig::gltf
