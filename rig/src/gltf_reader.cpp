// Reading glTF through tinygltf (gltf_reader.h): loading a file and a node's transform.
#include "gltf_reader.h"

#include <Eigen/Geometry>
#include <cctype>
#include <filesystem>
#include <functional>

namespace fs = std::filesystem;

namespace rig::gltf {

namespace {

// Images are not needed for a rig: skip decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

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

}  // namespace rig::gltf
