#pragma once
// The camera of a clip: framed once on the neutral's bounds, then used for every frame.

#include <Eigen/Core>
#include <string>

#include "rig/mesh.h"

namespace render {

// Where the camera stands around the face (the face looks along +Z, +Y up):
//   front          on the +Z axis
//   three_quarter  turned 35 degrees about +Y towards +X (the face's left)
//   profile        on the +X axis
enum class ViewPreset { front, three_quarter, profile };

// "front", "three-quarter" (or "three_quarter", "3/4"), "profile" -> ViewPreset; throws
// std::invalid_argument naming the accepted values.
ViewPreset parse_view_preset(const std::string& name);
const char* view_preset_name(ViewPreset view);

struct CameraOptions {
  ViewPreset view = ViewPreset::front;
  bool perspective = true;      // false: orthographic
  float fov_y_degrees = 25.0f;  // perspective only: vertical field of view
  float margin = 1.08f;         // > 1 leaves space around the bounds
};

struct Camera {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();  // world -> eye (right-handed, -Z ahead)
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();  // eye -> clip (OpenGL conventions)
  bool perspective = true;
};

// A camera that frames the axis-aligned bounds of `mesh` (#V x 3 points) for an image of
// `aspect` = width / height. Throws std::invalid_argument for an empty mesh or aspect <= 0.
Camera frame_camera(const rig::Mesh& mesh, float aspect, const CameraOptions& options = {});

}  // namespace render
