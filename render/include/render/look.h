#pragma once
// How a frame looks: lights, background, wireframe overlay. Material colours come with the mesh
// (rig::Material); the look holds what is the same for every character in a clip.

#include <Eigen/Core>

#include "render/image.h"

namespace render {

// A directional light. `direction` points from the surface towards the light, in eye space
// (+X right, +Y up, +Z towards the viewer); it need not be normalised.
struct Light {
  Eigen::Vector3f direction = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
  Eigen::Vector3f color = Eigen::Vector3f(1.0f, 1.0f, 1.0f);  // linear RGB intensity
};

struct Look {
  // A three-light portrait set that reads well on faces: a warm key from the upper left, a cool
  // soft fill from the right, a rim from behind above that separates the silhouette.
  Light key{Eigen::Vector3f(-0.55f, 0.55f, 0.65f), Eigen::Vector3f(0.95f, 0.90f, 0.84f)};
  Light fill{Eigen::Vector3f(0.70f, 0.05f, 0.55f), Eigen::Vector3f(0.30f, 0.33f, 0.38f)};
  Light rim{Eigen::Vector3f(0.20f, 0.60f, -0.80f), Eigen::Vector3f(0.45f, 0.45f, 0.50f)};
  float ambient = 0.10f;   // times the material colour
  float rim_power = 2.5f;  // sharpness of the rim band at grazing angles
  Color background{0.16f, 0.17f, 0.19f};
  bool wireframe = false;  // draw the triangle edges over the shaded surface
  Color wire_color{0.05f, 0.05f, 0.05f};
  float wire_opacity = 0.25f;
};

}  // namespace render
