#include "rig/evaluator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/error.h"
#include "rig_rules.h"

namespace rig {

Evaluator::Evaluator(const Rig& rig)
    : rig_(rig), mesh_(rig.neutral_mesh), rules_(std::make_shared<const RuleSet>(rig)) {
  const TriMesh& tm = rig.neutral_mesh.trimesh;
  triangles_.reserve(tm.n_faces());
  for (auto f : tm.faces()) {
    std::array<uint32_t, 3> t{};
    int k = 0;
    for (auto v : tm.fv_range(f)) {
      if (k < 3) t[k] = static_cast<uint32_t>(v.idx());
      ++k;
    }
    triangles_.push_back(t);
  }
  const size_t nv = tm.n_vertices();
  neutral_xyz_.resize(nv * 3);
  if (nv)
    std::memcpy(neutral_xyz_.data(), tm.point(OpenMesh::VertexHandle(0)).data(),
                nv * 3 * sizeof(float));
  delta_xyz_.assign(nv * 3, 0.0);
  const Eigen::Index np = static_cast<Eigen::Index>(rig.parameter_names().size());
  clamped_ = rig.default_parameters();
  weights_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rig.shapes.size()));
  report_index_.assign(static_cast<size_t>(np), -1);
  reports_.reserve(static_cast<size_t>(np));
  if (!mesh_.trimesh.has_vertex_normals()) mesh_.trimesh.request_vertex_normals();
  if (!mesh_.trimesh.has_face_normals()) mesh_.trimesh.request_face_normals();
}

void Evaluator::compute_weights(const Eigen::VectorXd& params) {
  const auto& names = rig_.parameter_names();
  const Eigen::Index np = static_cast<Eigen::Index>(names.size());
  if (params.size() != np)
    throw rigmap::InputError(
        rig_.source, "parameters",
        std::to_string(params.size()) + " values given, the rig has " + std::to_string(np));
  const auto& lo = rig_.parameter_min();
  const auto& hi = rig_.parameter_max();
  for (Eigen::Index i = 0; i < np; ++i) {
    double v = params[i];
    const size_t k = static_cast<size_t>(i);
    const double c = rules_->clamp(static_cast<int>(i), v);
    if (c != v) {
      int& r = report_index_[k];
      if (r < 0) {
        r = static_cast<int>(reports_.size());
        reports_.push_back(ClampReport{names[k], v, lo[k], hi[k], evaluations_, 0});
      }
      ++reports_[static_cast<size_t>(r)].count;
    }
    clamped_[i] = c;
  }
  rules_->shape_weights(clamped_, weights_);
  ++evaluations_;
}

void Evaluator::apply_joints() {
  if (rig_.joints.empty()) return;
  float* P = mesh_.trimesh.point(OpenMesh::VertexHandle(0)).data();
  for (size_t ji = 0; ji < rig_.joints.size(); ++ji) {
    const Joint& j = rig_.joints[ji];
    bool moved = false;
    const Eigen::Matrix3d R = rules_->joint_rotation(ji, clamped_, moved);
    if (!moved) continue;
    const Eigen::Matrix3f Rf = R.cast<float>();
    const Eigen::Vector3f c = j.pivot.cast<float>();
    for (size_t k = 0; k < j.vertices.size(); ++k) {
      Eigen::Map<Eigen::Vector3f> p(P + 3 * static_cast<size_t>(j.vertices[k]));
      const Eigen::Vector3f q = Rf * (p - c) + c;
      p += j.weights[k] * (q - p);
    }
  }
}

void Evaluator::compute_normals() {
  TriMesh& tm = mesh_.trimesh;
  const size_t nv = tm.n_vertices();
  if (nv == 0) return;
  const float* P = tm.point(OpenMesh::VertexHandle(0)).data();
  float* N = tm.property(tm.vertex_normals_pph(), OpenMesh::VertexHandle(0)).data();
  float* FN = triangles_.empty()
                  ? nullptr
                  : tm.property(tm.face_normals_pph(), OpenMesh::FaceHandle(0)).data();
  std::memset(N, 0, nv * 3 * sizeof(float));
  for (size_t f = 0; f < triangles_.size(); ++f) {
    const auto& t = triangles_[f];
    const float* a = P + 3 * t[0];
    const float* b = P + 3 * t[1];
    const float* c = P + 3 * t[2];
    const float e1x = b[0] - a[0], e1y = b[1] - a[1], e1z = b[2] - a[2];
    const float e2x = c[0] - a[0], e2y = c[1] - a[1], e2z = c[2] - a[2];
    const float nx = e1y * e2z - e1z * e2y;
    const float ny = e1z * e2x - e1x * e2z;
    const float nz = e1x * e2y - e1y * e2x;
    for (int k = 0; k < 3; ++k) {
      float* n = N + 3 * t[k];
      n[0] += nx;
      n[1] += ny;
      n[2] += nz;
    }
    const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
    const float inv = len > 0.0f ? 1.0f / len : 0.0f;
    FN[3 * f] = nx * inv;
    FN[3 * f + 1] = ny * inv;
    FN[3 * f + 2] = nz * inv;
  }
  for (size_t v = 0; v < nv; ++v) {
    float* n = N + 3 * v;
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0.0f) {
      const float inv = 1.0f / len;
      n[0] *= inv;
      n[1] *= inv;
      n[2] *= inv;
    } else {
      n[0] = 0.0f;
      n[1] = 0.0f;
      n[2] = 1.0f;  // an isolated or degenerate vertex: any unit normal, never NaN
    }
  }
}

// The deltas are summed in double apart from the neutral and added once: summing 57 ICT shapes
// onto float coordinates of ~10 cm loses up to ~3e-5 cm; this keeps the result within the final
// float rounding of neutral + sum of deltas.
void Evaluator::add_neutral() {
  float* P = mesh_.trimesh.point(OpenMesh::VertexHandle(0)).data();
  const float* N = neutral_xyz_.data();
  const double* D = delta_xyz_.data();
  const size_t n = neutral_xyz_.size();
  for (size_t i = 0; i < n; ++i) P[i] = static_cast<float>(N[i] + D[i]);
}

const Mesh& Evaluator::evaluate(const Eigen::VectorXd& params) {
  compute_weights(params);
  double* P = delta_xyz_.data();
  std::memset(P, 0, delta_xyz_.size() * sizeof(double));
  for (size_t s = 0; s < rig_.shapes.size(); ++s) {
    const double w = weights_[static_cast<Eigen::Index>(s)];
    if (w == 0.0) continue;
    const Blendshape& b = rig_.shapes[s];
    const uint32_t* idx = b.vertices.data();
    const Eigen::Vector3f* d = b.deltas.data();
    const size_t n = b.vertices.size();
    for (size_t k = 0; k < n; ++k) {
      double* p = P + 3 * static_cast<size_t>(idx[k]);
      p[0] += w * d[k][0];
      p[1] += w * d[k][1];
      p[2] += w * d[k][2];
    }
  }
  add_neutral();
  apply_joints();
  compute_normals();
  return mesh_;
}

const Mesh& Evaluator::evaluate_dense(const Eigen::VectorXd& params) {
  const size_t nv = mesh_.trimesh.n_vertices();
  const size_t ns = rig_.shapes.size();
  if (dense_.size() != ns * nv * 3) {
    dense_.assign(ns * nv * 3, 0.0f);
    for (size_t s = 0; s < ns; ++s) {
      const Blendshape& b = rig_.shapes[s];
      for (size_t k = 0; k < b.vertices.size(); ++k)
        for (int c = 0; c < 3; ++c) dense_[(s * nv + b.vertices[k]) * 3 + c] = b.deltas[k][c];
    }
  }
  compute_weights(params);
  double* P = delta_xyz_.data();
  std::memset(P, 0, delta_xyz_.size() * sizeof(double));
  for (size_t s = 0; s < ns; ++s) {
    const double w = weights_[static_cast<Eigen::Index>(s)];
    const float* d = dense_.data() + s * nv * 3;
    for (size_t i = 0; i < nv * 3; ++i) P[i] += w * d[i];
  }
  add_neutral();
  apply_joints();
  compute_normals();
  return mesh_;
}

}  // namespace rig
