#pragma once
// Internal: the procedural head both built-in faces are made of.
//
// The head is a warped ellipsoid grid (columns around, rows from crown to neck; denser on the
// face) with features added as smooth displacements (nose, brow ridge, cheeks, lips, chin,
// ears), eye sockets shaped so that a separate eyeball shows through an almond opening, and a
// collapsed band of rows at the mouth line whose faces use the dark "mouth" material: when the
// lower lip moves away the band stretches into an open mouth. Teeth are two curved strips behind
// the lips.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "rig/rig.h"

namespace rig::builtin_detail {

struct FaceParams {
  std::string name;
  int columns = 160;                     // around the head
  int rows_top = 80;                     // crown to mouth line
  int rows_bottom = 28;                  // mouth line to neck
  int band_rows = 6;                     // collapsed rows at the mouth line
  double rx = 7.6, ry = 11.5, rz = 9.8;  // ellipsoid radii (cm)
  double jaw_narrow = 0.18;              // lower face narrowing
  double eye_x = 3.1, eye_y = 1.6, eye_radius = 1.25;
  double eye_open_w = 0.95, eye_open_h = 0.48;  // almond opening half axes
  double brow_y = 3.1;
  double nose_y = -1.6, nose_len = 2.1, nose_w = 0.75;
  double mouth_y = -4.6, mouth_w = 2.3;  // mouth line height, half width
  double lip_full = 0.45;
  double chin_y = -7.6, chin = 0.55;
  double cheek = 0.6, brow_ridge = 0.45, ears = 1.2;
  double face_density = 2.2;  // extra grid density on the face
  std::array<float, 3> skin{0.80f, 0.60f, 0.50f};
  std::array<float, 3> lips{0.70f, 0.38f, 0.38f};
  std::array<float, 3> brow{0.22f, 0.15f, 0.10f};
  std::array<float, 3> iris{0.25f, 0.42f, 0.62f};
  double jaw_degrees = 14.0;  // rotation of a full jaw open
};

enum class Part { kHead, kEyeLeft, kEyeRight, kTeethUpper, kTeethLower };

// What the shape functions know about each vertex.
struct VertexInfo {
  Part part = Part::kHead;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // head: ellipsoid point before features
  double azimuth = 0.0;                            // head: 0 = front
  double upper = 1.0;   // head: 1 at and above the upper lip row, 0 at and below the lower lip
  bool band = false;    // head: a row of the mouth band, strictly between the lips
  double band_t = 0.0;  // head band rows: 0 at the upper lip .. 1 at the lower lip
};

struct Face {
  FaceParams params;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<uint16_t> face_material;
  std::vector<Material> materials;
  std::vector<VertexInfo> info;
  Eigen::Vector3d eye_center[2];  // [0] left (+x), [1] right
  Eigen::Vector3d jaw_pivot = Eigen::Vector3d::Zero();
  std::vector<double> jaw_weight;  // per vertex, 0..1 (lower face, lower teeth)

  // Helpers for shapes.
  double mouth_profile(double x) const;  // 1 at the mouth centre .. 0 at the corners and beyond
  Eigen::Vector3d eye_rotation_delta(int v, int eye, const Eigen::Vector3d& axis,
                                     double degrees) const;
  Eigen::Vector3d jaw_rotation_delta(int v, double degrees) const;
  // Delta that closes the lids of one eye over the eyeball (head vertices; 0 elsewhere).
  Eigen::Vector3d blink_delta(int v, int eye) const;
};

Face build_face(const FaceParams& p);

// Adds a sparse shape to rig from a per-vertex delta function (cm); drops |d| <= 1e-7.
void add_shape(Rig& rig, const Face& face, const std::string& name,
               const std::function<Eigen::Vector3d(int)>& delta);
// The face as the rig's neutral mesh (float, normals computed).
Mesh face_mesh(const Face& face);

double smoothstep(double e0, double e1, double x);
double gauss(double d2, double sigma);

}  // namespace rig::builtin_detail
