// A glTF clip read back as a viewer plays it (read_gltf_clip, rig/gltf_clip.h), through
// gltf_reader.h.
#include <Eigen/Geometry>
#include <map>

#include "gltf_reader.h"
#include "rig/error.h"
#include "rig/gltf_clip.h"

namespace rig {

using gltf::GltfReader;
using gltf::kMaxVertices;
using gltf::load_model;
using gltf::node_matrix;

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
