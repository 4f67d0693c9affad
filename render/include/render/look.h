#pragma once
// How a frame looks: lights, background, wireframe overlay. Material colours come with the mesh
// (rig::Material); the look holds what is the same for every character in a clip.

#include <Eigen/Core>
#include <string>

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
  // The studio look (studio_look()): the same lights over a sky-and-ground ambient, the ambient,
  // the diffuse, the specular and the rim each darkened by the mesh's baked ambient occlusion
  // (render/occlusion.h, Renderer::set_occlusion) where the light cannot reach: eye sockets,
  // nostrils, lips, the mouth's inside. false: the flat look (the three lights alone).
  bool studio = false;
  float occlusion = 1.0f;             // how much of the occlusion darkens the light (0..1)
  Color sky{0.24f, 0.25f, 0.27f};     // the studio ambient from above, times the material colour
  Color ground{0.10f, 0.09f, 0.09f};  // and from below
};

// --look: flat (the three lights alone, rigmap's look before the studio one) or studio.
enum class LookStyle { flat, studio };
// The look of a command, a job or a Python call that names none. (Look{} itself stays flat: a
// studio Look needs the mesh's occlusion, which the clip renderer bakes or reads from the cache.)
inline constexpr LookStyle kDefaultLookStyle = LookStyle::studio;
// "flat" or "studio"; throws rigmap::InputError naming the value otherwise.
LookStyle parse_look_style(const std::string& name);
constexpr const char* look_style_name(LookStyle style) {
  return style == LookStyle::studio ? "studio" : "flat";
}
// The look of `style`: Look{} for flat; studio_look() for studio.
Look look_of(LookStyle style);
Look studio_look();

}  // namespace render
