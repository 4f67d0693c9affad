// The rig-space solve (see rig/solve.h): projected Gauss-Newton on the exact Jacobian of the
// double-precision rig evaluation, piece by piece of the driven-key curves.
#include "rig/solve.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "rig/error.h"
#include "rig_rules.h"

namespace rig {

namespace {

// Everything about the rig that the solve needs, resolved once.
struct Prepared {
  const Rig& rig;
  int P = 0;                // parameters
  int S = 0;                // shapes
  std::vector<int> active;  // vertex indices moved by something
  std::vector<int> slot;    // per vertex: index into active or -1
  Eigen::MatrixXd neutral;  // #V x 3
  RuleSet rules;            // weights, joint rotations and their derivatives
  // Per parameter: curve breakpoints strictly inside its range, ascending.
  std::vector<std::vector<double>> breaks;
  std::vector<double> lo, hi;

  explicit Prepared(const Rig& r) : rig(r), rules(r) {
    P = static_cast<int>(r.parameter_names().size());
    S = static_cast<int>(r.shapes.size());
    neutral = mesh_positions(r.neutral());
    active = active_vertices(r);
    slot.assign(static_cast<size_t>(neutral.rows()), -1);
    for (size_t k = 0; k < active.size(); ++k)
      slot[static_cast<size_t>(active[k])] = static_cast<int>(k);
    lo = r.parameter_min();
    hi = r.parameter_max();
    breaks.resize(static_cast<size_t>(P));
    for (int q = 0; q < P; ++q)
      for (double x : rules.curve_points()[static_cast<size_t>(q)])
        if (x > lo[static_cast<size_t>(q)] && x < hi[static_cast<size_t>(q)])
          breaks[static_cast<size_t>(q)].push_back(x);
    for (auto& b : breaks) {
      std::sort(b.begin(), b.end());
      b.erase(std::unique(b.begin(), b.end()), b.end());
    }
  }

  // The piece [a, b] of parameter p that contains v on the given side.
  void piece(int p, double v, int side, double& a, double& b) const {
    const auto& br = breaks[static_cast<size_t>(p)];
    a = lo[static_cast<size_t>(p)];
    b = hi[static_cast<size_t>(p)];
    for (double x : br) {
      if (x < v || (x == v && side > 0)) a = std::max(a, x);
      if (x > v || (x == v && side < 0)) b = std::min(b, x);
    }
  }

  // Positions of the active vertices (#A*3, x y z interleaved) and, when J is given, their
  // Jacobian (#A*3 x P) with each curve's slope taken on side[p] of p's value.
  void evaluate(const Eigen::VectorXd& p, const std::vector<int>& side, Eigen::VectorXd& x,
                Eigen::MatrixXd* J) const {
    const Eigen::Index A = static_cast<Eigen::Index>(active.size());
    Eigen::VectorXd w(S);
    Eigen::MatrixXd dw;
    rules.shape_weights(p, w, &side, J ? &dw : nullptr);
    x.resize(3 * A);
    for (Eigen::Index k = 0; k < A; ++k)
      x.segment<3>(3 * k) = neutral.row(active[static_cast<size_t>(k)]).transpose();
    if (J) J->setZero(3 * A, P);
    for (int s = 0; s < S; ++s) {
      const Blendshape& b = rig.shapes[static_cast<size_t>(s)];
      const bool moves = w[s] != 0.0;
      const bool derives = J && !dw.row(s).isZero(0.0);
      if (!moves && !derives) continue;
      for (size_t k = 0; k < b.vertices.size(); ++k) {
        const Eigen::Index a = slot[b.vertices[k]];
        const Eigen::Vector3d d = b.deltas[k].cast<double>();
        if (moves) x.segment<3>(3 * a) += w[s] * d;
        if (derives) J->middleRows<3>(3 * a) += d * dw.row(s);
      }
    }
    for (size_t ji = 0; ji < rig.joints.size(); ++ji) {
      const Joint& jt = rig.joints[ji];
      // dR/dp_q for each parameter that drives a rotation of this joint.
      std::vector<std::pair<int, Eigen::Matrix3d>> dR;
      bool moved = false;
      const Eigen::Matrix3d Rall = rules.joint_rotation(ji, p, moved, &side, J ? &dR : nullptr);
      for (size_t k = 0; k < jt.vertices.size(); ++k) {
        const Eigen::Index a = slot[jt.vertices[k]];
        const double om = jt.weights[k];
        const Eigen::Vector3d pos = x.segment<3>(3 * a);
        const Eigen::Vector3d rel = pos - jt.pivot;
        x.segment<3>(3 * a) = pos + om * (Rall * rel + jt.pivot - pos);
        if (J) {
          const Eigen::Matrix3d T = (1.0 - om) * Eigen::Matrix3d::Identity() + om * Rall;
          J->middleRows<3>(3 * a) = T * J->middleRows<3>(3 * a);
          for (const auto& [q, D] : dR) J->block<3, 1>(3 * a, q) += om * D * rel;
        }
      }
    }
  }
};

// min 0.5 d^T H d + g^T d subject to l <= d <= u (l <= 0 <= u), H symmetric positive
// semi-definite, by a primal active-set method (bounds only). Returns d.
Eigen::VectorXd box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& l,
                       const Eigen::VectorXd& u) {
  const Eigen::Index n = g.size();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  // 0: free, -1: at lower, +1: at upper.
  std::vector<int> state(static_cast<size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (l[i] == u[i]) state[static_cast<size_t>(i)] = -1;
  }
  const double scale = std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
  const double ridge = 1e-14 * scale;
  for (int iter = 0; iter < 10 * static_cast<int>(n) + 20; ++iter) {
    // Solve on the free set with the others fixed at their bounds.
    std::vector<Eigen::Index> F;
    for (Eigen::Index i = 0; i < n; ++i)
      if (state[static_cast<size_t>(i)] == 0) F.push_back(i);
    Eigen::VectorXd target = d;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (state[static_cast<size_t>(i)] < 0) target[i] = l[i];
      if (state[static_cast<size_t>(i)] > 0) target[i] = u[i];
    }
    if (!F.empty()) {
      const Eigen::Index m = static_cast<Eigen::Index>(F.size());
      Eigen::MatrixXd Hf(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs[a] = -g[F[a]];
        for (Eigen::Index j = 0; j < n; ++j)
          if (state[static_cast<size_t>(j)] != 0) rhs[a] -= H(F[a], j) * target[j];
        for (Eigen::Index b = 0; b < m; ++b) Hf(a, b) = H(F[a], F[b]);
        Hf(a, a) += ridge;
      }
      const Eigen::VectorXd z = Hf.ldlt().solve(rhs);
      for (Eigen::Index a = 0; a < m; ++a) target[F[a]] = z[a];
    }
    // Step from d towards target, stopping at the first bound a free variable hits.
    double t = 1.0;
    Eigen::Index hit = -1;
    for (Eigen::Index i : F) {
      const double step = target[i] - d[i];
      if (target[i] < l[i] && step < 0) {
        const double ti = (l[i] - d[i]) / step;
        if (ti < t) t = ti, hit = i;
      } else if (target[i] > u[i] && step > 0) {
        const double ti = (u[i] - d[i]) / step;
        if (ti < t) t = ti, hit = i;
      }
    }
    d += t * (target - d);
    if (hit >= 0) {
      state[static_cast<size_t>(hit)] = target[hit] < l[hit] ? -1 : 1;
      d[hit] = state[static_cast<size_t>(hit)] < 0 ? l[hit] : u[hit];
      continue;
    }
    // At the free-set optimum: release the bound whose multiplier has the wrong sign the most.
    const Eigen::VectorXd grad = H * d + g;
    Eigen::Index release = -1;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const int s = state[static_cast<size_t>(i)];
      if (s == 0 || l[i] == u[i]) continue;
      // At lower, the gradient must be >= 0; at upper, <= 0.
      const double wrong = s < 0 ? -grad[i] : grad[i];
      if (wrong > worst) worst = wrong, release = i;
    }
    if (release < 0 || worst <= 1e-15 * scale) break;
    state[static_cast<size_t>(release)] = 0;
  }
  return d.cwiseMax(l).cwiseMin(u);
}

void check_target(const Rig& rig, const Eigen::MatrixXd& target, const std::string& where) {
  const Eigen::Index nv = static_cast<Eigen::Index>(rig.neutral().trimesh.n_vertices());
  if (target.rows() != nv || target.cols() != 3)
    throw InputError(rig.source, where,
                     "the target mesh has " + std::to_string(target.rows()) +
                         " vertices, expected the rig's " + std::to_string(nv) +
                         " (same topology)");
  if (!target.allFinite())
    throw InputError(rig.source, where, "the target has a non-finite coordinate");
}

// One frame: E(p) = |x(p) - y|^2 + lambda sum_n |p - p_n|^2 over the neighbour frames given.
SolveResult solve_one(const Prepared& pr, const Eigen::VectorXd& y, const Eigen::VectorXd& start,
                      const std::vector<const Eigen::VectorXd*>& neighbours, double lambda,
                      const SolveOptions& o) {
  const int P = pr.P;
  Eigen::VectorXd p = start;
  for (int q = 0; q < P; ++q) p[q] = pr.rules.clamp(q, p[q]);
  auto energy = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& pp) {
    double e = (x - y).squaredNorm();
    for (const Eigen::VectorXd* n : neighbours) e += lambda * (pp - *n).squaredNorm();
    return e;
  };
  std::vector<int> side(static_cast<size_t>(P), 1);
  Eigen::VectorXd x, xt;
  Eigen::MatrixXd J;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    // Sides: at the top of its range a parameter can only go down (left slopes); at an interior
    // breakpoint take the side along which E decreases (the right one by default).
    for (int q = 0; q < P; ++q)
      side[static_cast<size_t>(q)] = p[q] >= pr.hi[static_cast<size_t>(q)] ? -1 : 1;
    pr.evaluate(p, side, x, &J);
    Eigen::VectorXd r = x - y;
    Eigen::VectorXd g = J.transpose() * r;
    for (const Eigen::VectorXd* n : neighbours) g += lambda * (p - *n);
    bool at_break = false;
    for (int q = 0; q < P; ++q) {
      const auto& br = pr.breaks[static_cast<size_t>(q)];
      if (std::find(br.begin(), br.end(), p[q]) != br.end()) at_break = true;
    }
    if (at_break) {
      std::vector<int> left(static_cast<size_t>(P), -1);
      Eigen::VectorXd xl;
      Eigen::MatrixXd Jl;
      pr.evaluate(p, left, xl, &Jl);
      Eigen::VectorXd gl = Jl.transpose() * r;
      for (const Eigen::VectorXd* n : neighbours) gl += lambda * (p - *n);
      bool changed = false;
      for (int q = 0; q < P; ++q) {
        const auto& br = pr.breaks[static_cast<size_t>(q)];
        if (std::find(br.begin(), br.end(), p[q]) == br.end()) continue;
        // Going right lowers E when g[q] < 0; going left when gl[q] > 0.
        if (!(g[q] < 0.0) && gl[q] > 0.0) {
          side[static_cast<size_t>(q)] = -1;
          J.col(q) = Jl.col(q);
          g[q] = gl[q];
          changed = true;
        }
      }
      (void)changed;
    }
    Eigen::VectorXd l(P), u(P), piece_lo(P), piece_hi(P);
    for (int q = 0; q < P; ++q) {
      double a, b;
      pr.piece(q, p[q], side[static_cast<size_t>(q)], a, b);
      piece_lo[q] = a;
      piece_hi[q] = b;
      l[q] = a - p[q];
      u[q] = b - p[q];
    }
    Eigen::MatrixXd H = J.transpose() * J;
    H.diagonal().array() += lambda * static_cast<double>(neighbours.size());
    const Eigen::VectorXd d = box_qp(H, g, l, u);
    if (d.cwiseAbs().maxCoeff() < o.step_tolerance) break;
    // Backtracking on the true energy (a full step is exact for a linear piece).
    const double e0 = energy(x, p);
    double t = 1.0;
    Eigen::VectorXd pt;
    bool accepted = false;
    for (int k = 0; k < 40; ++k, t *= 0.5) {
      pt = p + t * d;
      for (int q = 0; q < P; ++q) {
        // Land exactly on the piece ends so that breakpoints are recognised.
        if (t == 1.0 && d[q] != 0.0 && d[q] == u[q]) pt[q] = piece_hi[q];
        if (t == 1.0 && d[q] != 0.0 && d[q] == l[q]) pt[q] = piece_lo[q];
        pt[q] = pr.rules.clamp(q, pt[q]);
      }
      pr.evaluate(pt, side, xt, nullptr);
      if (energy(xt, pt) <= e0) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    const double moved = (pt - p).cwiseAbs().maxCoeff();
    p = pt;
    if (moved < o.step_tolerance) break;
  }
  SolveResult res;
  res.parameters = p;
  res.iterations = it;
  return res;
}

void finish_result(const Prepared& pr, const Eigen::MatrixXd& target, SolveResult& res) {
  Eigen::VectorXd x;
  pr.evaluate(res.parameters, std::vector<int>(static_cast<size_t>(pr.P), 1), x, nullptr);
  Eigen::MatrixXd X = pr.neutral;
  for (size_t k = 0; k < pr.active.size(); ++k)
    X.row(pr.active[k]) = x.segment<3>(3 * static_cast<Eigen::Index>(k)).transpose();
  const Eigen::VectorXd dist = (X - target).rowwise().norm();
  res.residual_max = dist.size() ? dist.maxCoeff() : 0.0;
  double s = 0.0;
  for (int v : pr.active) s += dist[v] * dist[v];
  res.residual_rms = pr.active.empty() ? 0.0 : std::sqrt(s / static_cast<double>(pr.active.size()));
}

Eigen::VectorXd flatten_active(const Prepared& pr, const Eigen::MatrixXd& target) {
  Eigen::VectorXd y(3 * static_cast<Eigen::Index>(pr.active.size()));
  for (size_t k = 0; k < pr.active.size(); ++k)
    y.segment<3>(3 * static_cast<Eigen::Index>(k)) = target.row(pr.active[k]).transpose();
  return y;
}

}  // namespace

Eigen::MatrixXd mesh_positions(const Mesh& mesh) {
  const TriMesh& tm = mesh.trimesh;
  Eigen::MatrixXd X(static_cast<Eigen::Index>(tm.n_vertices()), 3);
  for (auto v : tm.vertices()) {
    const auto& p = tm.point(v);
    X.row(v.idx()) << p[0], p[1], p[2];
  }
  return X;
}

std::vector<int> active_vertices(const Rig& rig) {
  std::vector<uint8_t> moved(rig.neutral().trimesh.n_vertices(), 0);
  for (const Blendshape& b : rig.shapes)
    for (uint32_t v : b.vertices) moved[v] = 1;
  for (const Joint& j : rig.joints)
    for (size_t k = 0; k < j.vertices.size(); ++k)
      if (j.weights[k] != 0.0f) moved[j.vertices[k]] = 1;
  std::vector<int> out;
  for (size_t v = 0; v < moved.size(); ++v)
    if (moved[v]) out.push_back(static_cast<int>(v));
  return out;
}

Eigen::MatrixXd pose_positions(const Rig& rig, const Eigen::VectorXd& params) {
  return RigSolver(rig).pose(params);
}

struct RigSolver::Impl {
  explicit Impl(const Rig& r) : pr(r) {}
  Prepared pr;
};

RigSolver::RigSolver(const Rig& rig) : impl_(std::make_unique<Impl>(rig)) {}
RigSolver::~RigSolver() = default;
const std::vector<int>& RigSolver::active() const { return impl_->pr.active; }

Eigen::MatrixXd RigSolver::pose_active(const Eigen::VectorXd& params) const {
  const Prepared& pr = impl_->pr;
  if (params.size() != pr.P)
    throw rigmap::InputError(
        "", "parameters",
        std::to_string(params.size()) + " values given, the rig has " + std::to_string(pr.P));
  Eigen::VectorXd p = params;
  for (int q = 0; q < pr.P; ++q) p[q] = pr.rules.clamp(q, p[q]);
  Eigen::VectorXd x;
  pr.evaluate(p, std::vector<int>(static_cast<size_t>(pr.P), 1), x, nullptr);
  const Eigen::Index A = static_cast<Eigen::Index>(pr.active.size());
  Eigen::MatrixXd X(A, 3);
  for (Eigen::Index k = 0; k < A; ++k) X.row(k) = x.segment<3>(3 * k).transpose();
  return X;
}

Eigen::MatrixXd RigSolver::pose(const Eigen::VectorXd& params) const {
  const Prepared& pr = impl_->pr;
  const Eigen::MatrixXd Xa = pose_active(params);
  Eigen::MatrixXd X = pr.neutral;
  for (size_t k = 0; k < pr.active.size(); ++k)
    X.row(pr.active[k]) = Xa.row(static_cast<Eigen::Index>(k));
  return X;
}

SolveResult RigSolver::solve(const Eigen::MatrixXd& target, const SolveOptions& options,
                             const Eigen::VectorXd& initial) const {
  const Prepared& pr = impl_->pr;
  const Rig& rig = pr.rig;
  check_target(rig, target, "solve target");
  Eigen::VectorXd start = initial.size() ? initial : rig.default_parameters();
  if (start.size() != pr.P || !start.allFinite())
    throw InputError(rig.source, "solve",
                     "the initial values are " + std::to_string(start.size()) +
                         " finite numbers? expected " + std::to_string(pr.P));
  SolveResult res = solve_one(pr, flatten_active(pr, target), start, {}, 0.0, options);
  finish_result(pr, target, res);
  return res;
}

SolveResult solve_rig(const Rig& rig, const Eigen::MatrixXd& target, const SolveOptions& options,
                      const Eigen::VectorXd& initial) {
  return RigSolver(rig).solve(target, options, initial);
}

Eigen::MatrixXd solve_rig_sequence(const Rig& rig, const std::vector<Eigen::MatrixXd>& targets,
                                   const SolveOptions& options, std::vector<SolveResult>* results,
                                   const std::function<void(int)>& progress) {
  if (options.smoothness < 0.0 || !std::isfinite(options.smoothness))
    throw InputError(rig.source, "--smoothness", "expected a finite value >= 0");
  const Prepared pr(rig);
  const int T = static_cast<int>(targets.size());
  for (int t = 0; t < T; ++t)
    check_target(rig, targets[static_cast<size_t>(t)], "frame " + std::to_string(t));
  std::vector<Eigen::VectorXd> y(static_cast<size_t>(T));
  for (int t = 0; t < T; ++t)
    y[static_cast<size_t>(t)] = flatten_active(pr, targets[static_cast<size_t>(t)]);
  std::vector<Eigen::VectorXd> p(static_cast<size_t>(T));
  std::vector<SolveResult> res(static_cast<size_t>(T));
  Eigen::VectorXd start = rig.default_parameters();
  for (int t = 0; t < T; ++t) {
    res[static_cast<size_t>(t)] = solve_one(pr, y[static_cast<size_t>(t)], start, {}, 0.0, options);
    p[static_cast<size_t>(t)] = start = res[static_cast<size_t>(t)].parameters;
    if (progress) progress(t + 1);
  }
  if (options.smoothness > 0.0) {
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      for (int t = 0; t < T; ++t) {
        std::vector<const Eigen::VectorXd*> nb;
        if (t > 0) nb.push_back(&p[static_cast<size_t>(t - 1)]);
        if (t + 1 < T) nb.push_back(&p[static_cast<size_t>(t + 1)]);
        res[static_cast<size_t>(t)] =
            solve_one(pr, y[static_cast<size_t>(t)], p[static_cast<size_t>(t)], nb,
                      options.smoothness, options);
        p[static_cast<size_t>(t)] = res[static_cast<size_t>(t)].parameters;
      }
    }
  }
  Eigen::MatrixXd out(T, pr.P);
  for (int t = 0; t < T; ++t) {
    out.row(t) = p[static_cast<size_t>(t)].transpose();
    if (results) finish_result(pr, targets[static_cast<size_t>(t)], res[static_cast<size_t>(t)]);
  }
  if (results) *results = std::move(res);
  return out;
}

Eigen::MatrixXd transfer_expression(const Eigen::MatrixXd& actor_neutral,
                                    const Eigen::MatrixXd& actor_posed,
                                    const Eigen::MatrixXd& character_neutral) {
  if (actor_neutral.rows() != actor_posed.rows() ||
      actor_neutral.rows() != character_neutral.rows() || actor_neutral.cols() != 3 ||
      actor_posed.cols() != 3 || character_neutral.cols() != 3)
    throw InputError("", "transfer",
                     "actor neutral " + std::to_string(actor_neutral.rows()) + ", actor pose " +
                         std::to_string(actor_posed.rows()) + " and character neutral " +
                         std::to_string(character_neutral.rows()) +
                         " vertices: expected one topology (same vertex count, x y z)");
  return character_neutral + (actor_posed - actor_neutral);
}

}  // namespace rig
