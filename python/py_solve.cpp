// Rig.solve and Rig.solve_sequence: the rig-space solve (rig/solve.h), as `rigmap solve`.
#include <utility>

#include "bindings.h"
#include "rig/error.h"
#include "rig/solve.h"

namespace rigmap_python {

namespace {

py::object solve_result(const rig::SolveResult& r) {
  py::dict d;
  d["parameters"] = r.parameters;
  d["residual_rms"] = r.residual_rms;
  d["residual_max"] = r.residual_max;
  d["iterations"] = r.iterations;
  return std::move(d);
}

Eigen::MatrixXd target_argument(const rig::Rig& r, const Eigen::MatrixXd& target) {
  if (target.cols() != 3 ||
      target.rows() != static_cast<Eigen::Index>(r.neutral().trimesh.n_vertices())) {
    throw rig::InputError(r.source, "",
                          "target is " + std::to_string(target.rows()) + " x " +
                              std::to_string(target.cols()) + ", expected the rig's " +
                              std::to_string(r.neutral().trimesh.n_vertices()) + " x 3 vertices");
  }
  return target;
}

}  // namespace

void bind_rig_solve(py::class_<PyRig, std::shared_ptr<PyRig>>& cls) {
  cls.def(
      "solve",
      [](const PyRig& r, const Eigen::MatrixXd& target, const py::object& initial,
         int max_iterations, double step_tolerance) {
        rig::SolveOptions options;
        options.max_iterations = max_iterations;
        options.step_tolerance = step_tolerance;
        const Eigen::MatrixXd t = target_argument(*r.rig, target);
        const Eigen::VectorXd start =
            initial.is_none() ? Eigen::VectorXd() : parameter_argument(*r.rig, initial);
        rig::SolveResult result;
        {
          py::gil_scoped_release release;
          result = rig::solve_rig(*r.rig, t, options, start);
        }
        return solve_result(result);
      },
      py::arg("target"), py::arg("initial") = py::none(), py::arg("max_iterations") = 50,
      py::arg("step_tolerance") = 1e-12,
      R"(The rig-space solve: the parameters, within their ranges, whose posed mesh is closest to
target (V x 3, the rig's topology). Returns a dict: parameters, residual_rms, residual_max,
iterations. Releases the GIL.)");
  cls.def(
      "solve_sequence",
      [](const PyRig& r, const std::vector<Eigen::MatrixXd>& targets, double smoothness, int sweeps,
         const std::function<void(int)>& progress) {
        std::vector<Eigen::MatrixXd> checked;
        for (const auto& t : targets) checked.push_back(target_argument(*r.rig, t));
        rig::SolveOptions options;
        options.smoothness = smoothness;
        options.sweeps = sweeps;
        py::gil_scoped_release release;
        std::function<void(int)> report;
        if (progress) {
          report = [&progress](int done) {
            py::gil_scoped_acquire acquire;
            progress(done);
          };
        }
        return rig::solve_rig_sequence(*r.rig, checked, options, nullptr, report);
      },
      py::arg("targets"), py::arg("smoothness") = 0.0, py::arg("sweeps") = 4,
      py::arg("progress") = nullptr,
      R"(T x #P parameters for a list of targets (each V x 3), as `rigmap solve --meshes`:
frame t starts from frame t-1's answer; smoothness couples neighbouring frames. progress(done) is
called as frames complete. Releases the GIL.)");
}

}  // namespace rigmap_python
