#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/error.h"

namespace render {

ViewPreset parse_view_preset(const std::string& name) {
  if (name == "front") return ViewPreset::front;
  if (name == "three-quarter" || name == "three_quarter" || name == "3/4") {
    return ViewPreset::three_quarter;
  }
  if (name == "profile") return ViewPreset::profile;
  throw rigmap::InputError("unknown view '" + name + "': expected front, three-quarter or profile");
}

const char* view_preset_name(ViewPreset view) {
  switch (view) {
    case ViewPreset::front:
      return "front";
    case ViewPreset::three_quarter:
      return "three-quarter";
    case ViewPreset::profile:
      return "profile";
  }
  return "front";
}

Camera frame_camera(const rig::Mesh& mesh, float aspect, const CameraOptions& options) {
  const size_t n = mesh.trimesh.n_vertices();
  if (n == 0) throw std::invalid_argument("frame_camera: the mesh has no vertices");
  if (!(aspect > 0.0f)) throw std::invalid_argument("frame_camera: aspect must be > 0");
  const auto* points = mesh.trimesh.points();
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> p(
      points[0].data(), static_cast<Eigen::Index>(n), 3);
  const Eigen::Vector3f lo = p.colwise().minCoeff().transpose();
  const Eigen::Vector3f hi = p.colwise().maxCoeff().transpose();
  const Eigen::Vector3f center = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * (hi - lo).norm(), 1e-6f);

  const float yaw_degrees = options.view == ViewPreset::front           ? 0.0f
                            : options.view == ViewPreset::three_quarter ? 35.0f
                                                                        : 90.0f;
  const float yaw = yaw_degrees * static_cast<float>(M_PI) / 180.0f;
  // Rotation world -> eye: the eye looks from center + distance * (sin yaw, 0, cos yaw).
  const Eigen::Matrix3f rotation =
      Eigen::AngleAxisf(-yaw, Eigen::Vector3f::UnitY()).toRotationMatrix();

  // Extents of the bounds seen from the eye's orientation.
  Eigen::Vector3f extent = Eigen::Vector3f::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                            (corner & 4) ? hi.z() : lo.z());
    extent = extent.cwiseMax((rotation * (c - center)).cwiseAbs());
  }
  const float half_h = std::max(extent.y(), extent.x() / aspect) * options.margin;

  Camera camera;
  camera.perspective = options.perspective;
  float distance = 0.0f;
  if (options.perspective) {
    const float t = std::tan(0.5f * options.fov_y_degrees * static_cast<float>(M_PI) / 180.0f);
    distance = extent.z() + half_h / t;
  } else {
    distance = 3.0f * radius;
  }
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.topLeftCorner<3, 3>() = rotation;
  view.topRightCorner<3, 1>() = -rotation * center - Eigen::Vector3f(0.0f, 0.0f, distance);
  camera.view = view;

  const float near_plane = std::max(distance - 1.5f * radius, 0.01f * distance);
  const float far_plane = distance + 1.5f * radius;
  Eigen::Matrix4f proj = Eigen::Matrix4f::Zero();
  if (options.perspective) {
    const float t = std::tan(0.5f * options.fov_y_degrees * static_cast<float>(M_PI) / 180.0f);
    proj(0, 0) = 1.0f / (t * aspect);
    proj(1, 1) = 1.0f / t;
    proj(2, 2) = -(far_plane + near_plane) / (far_plane - near_plane);
    proj(2, 3) = -2.0f * far_plane * near_plane / (far_plane - near_plane);
    proj(3, 2) = -1.0f;
  } else {
    const float half_w = half_h * aspect;
    proj(0, 0) = 1.0f / half_w;
    proj(1, 1) = 1.0f / half_h;
    proj(2, 2) = -2.0f / (far_plane - near_plane);
    proj(2, 3) = -(far_plane + near_plane) / (far_plane - near_plane);
    proj(3, 3) = 1.0f;
  }
  camera.projection = proj;
  return camera;
}

}  // namespace render
