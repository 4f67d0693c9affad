#include "obj_subset.h"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <map>

namespace rig::detail {

namespace {

// As read_mesh refuses more (mesh_io.cpp): beyond it the OpenMesh path reports the error.
constexpr size_t kMaxVertices = 50000000;

bool read_whole_file(const std::string& path, std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long size = ok ? std::ftell(f) : -1;
  ok = ok && size >= 0 && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    text.resize(static_cast<size_t>(size));
    ok = std::fread(text.data(), 1, text.size(), f) == text.size();
  }
  std::fclose(f);
  return ok;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

// One line, [p, end), without its trailing blanks and '\r'.
struct Cursor {
  const char* p;
  const char* end;
  void skip_blanks() {
    while (p < end && is_blank(*p)) ++p;
  }
  bool at_end() const { return p == end; }
  // The next blank-delimited word (empty at the end of the line).
  std::pair<const char*, const char*> word() {
    skip_blanks();
    const char* b = p;
    while (p < end && !is_blank(*p)) ++p;
    return {b, p};
  }
};

// A decimal number as `stream >> float` reads it: optional '-', digits with at most one '.',
// optional exponent. Other spellings (a '+' sign, inf, nan, hex) are left to OpenMesh.
bool parse_float(Cursor& c, float& out) {
  auto [b, e] = c.word();
  if (b == e) return false;
  for (const char* q = b; q < e; ++q) {
    const char ch = *q;
    if (!((ch >= '0' && ch <= '9') || ch == '.' || ch == 'e' || ch == 'E' || ch == '-' ||
          ch == '+'))
      return false;
  }
  if (*b == '+') return false;
  const auto r = std::from_chars(b, e, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e;
}

// A face index `[-]digits`, resolved against the `defined` elements so far (1-based, or negative
// counting back) into a 0-based index. False when malformed or out of range.
bool parse_index(const char*& p, const char* e, size_t defined, uint32_t& out) {
  bool negative = false;
  if (p < e && *p == '-') {
    negative = true;
    ++p;
  }
  const char* digits = p;
  long long v = 0;
  while (p < e && *p >= '0' && *p <= '9') {
    v = v * 10 + (*p - '0');
    ++p;
    if (p - digits > 10) return false;
  }
  if (p == digits) return false;
  const long long n = static_cast<long long>(defined);
  if (v == 0 || v > n) return false;
  out = static_cast<uint32_t>(negative ? n - v : v - 1);
  return true;
}

}  // namespace

bool parse_obj_subset(const std::string& path, ObjText& out) {
  out = ObjText{};
  std::string text;
  if (!read_whole_file(path, text)) return false;
  // read_mesh takes `g` names as materials only in a file without any line starting "usemtl".
  const bool any_usemtl =
      text.rfind("usemtl", 0) == 0 || text.find("\nusemtl") != std::string::npos;
  std::map<std::string, uint16_t> index;
  int current = -1;
  auto use = [&](const char* b, const char* e) {
    std::string name = b == e ? std::string("default") : std::string(b, e);
    auto it = index.find(name);
    if (it == index.end()) {
      if (out.material_names.size() >= 65535) return false;
      it = index.emplace(name, static_cast<uint16_t>(out.material_names.size())).first;
      out.material_names.push_back(std::move(name));
    }
    current = it->second;
    return true;
  };
  out.positions.reserve(text.size() / 64);
  out.corners.reserve(text.size() / 32);
  size_t texcoords = 0, normals = 0;
  const char* p = text.data();
  const char* const file_end = p + text.size();
  while (p < file_end) {
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(file_end - p)));
    const char* line_end = nl ? nl : file_end;
    const char* next = nl ? nl + 1 : file_end;
    const char* e = line_end;
    while (e > p && (is_blank(e[-1]) || e[-1] == '\r')) --e;
    if (p == e || *p == '#') {
      p = next;
      continue;
    }
    if (is_blank(*p)) return false;
    for (const char* q = p; q < e; ++q) {
      const unsigned char ch = static_cast<unsigned char>(*q);
      if ((ch < 0x20 && ch != '\t') || ch == 0x7f) return false;
    }
    Cursor c{p, e};
    const auto [kb, ke] = c.word();
    const size_t klen = static_cast<size_t>(ke - kb);
    if (klen == 1 && *kb == 'v') {
      OpenMesh::Vec3f v;
      if (!parse_float(c, v[0]) || !parse_float(c, v[1]) || !parse_float(c, v[2])) return false;
      c.skip_blanks();
      if (!c.at_end() || out.positions.size() >= kMaxVertices) return false;
      out.positions.push_back(v);
    } else if (klen == 2 && kb[0] == 'v' && kb[1] == 't') {
      float u, w;
      if (!parse_float(c, u) || !parse_float(c, w)) return false;
      c.skip_blanks();
      if (!c.at_end() && (!parse_float(c, w) || (c.skip_blanks(), !c.at_end()))) return false;
      ++texcoords;
    } else if (klen == 2 && kb[0] == 'v' && kb[1] == 'n') {
      float x, y, z;
      if (!parse_float(c, x) || !parse_float(c, y) || !parse_float(c, z)) return false;
      c.skip_blanks();
      if (!c.at_end()) return false;
      ++normals;
    } else if (klen == 1 && *kb == 'f') {
      const size_t first = out.corners.size();
      for (;;) {
        const auto [b, we] = c.word();
        if (b == we) break;
        const char* q = b;
        uint32_t vi = 0, unused = 0;
        if (!parse_index(q, we, out.positions.size(), vi)) return false;
        if (q < we) {  // `/vt`, `//vn` or `/vt/vn`
          ++q;
          if (q < we && *q != '/' && !parse_index(q, we, texcoords, unused)) return false;
          if (q < we) {
            if (*q != '/') return false;
            ++q;
            if (!parse_index(q, we, normals, unused) || q != we) return false;
          }
        }
        out.corners.push_back(vi);
      }
      const size_t n = out.corners.size() - first;
      if (n < 3) return false;
      // OpenMesh drops repeated corners before add_face; such a face is left to it.
      for (size_t i = first; i < out.corners.size(); ++i)
        for (size_t j = i + 1; j < out.corners.size(); ++j)
          if (out.corners[i] == out.corners[j]) return false;
      out.polygon_sizes.push_back(static_cast<uint32_t>(n));
      if (current < 0 && !use(nullptr, nullptr)) return false;
      out.triangle_material.insert(out.triangle_material.end(), n - 2,
                                   static_cast<uint16_t>(current));
    } else if (klen == 6 && std::memcmp(kb, "usemtl", 6) == 0) {
      const auto [b, we] = c.word();
      if (!use(b, we)) return false;
    } else if (klen == 1 && *kb == 'g') {
      const auto [b, we] = c.word();
      if (!any_usemtl && !use(b, we)) return false;
    } else if (klen == 6 && std::memcmp(kb, "mtllib", 6) == 0) {
      const auto [b, we] = c.word();
      if (b == we) return false;  // read_mesh would keep an earlier name
      out.mtllib.assign(b, we);
    } else if (!(klen == 1 && (*kb == 'o' || *kb == 's'))) {
      return false;
    }
    p = next;
  }
  return !out.polygon_sizes.empty();
}

}  // namespace rig::detail
