// ekfslam.evaluate(): ATE, RPE and EPEN of an estimate against ground truth (eval/).

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;

namespace ekfslam::python {

void add_eval(py::module_& m) {
  m.def(
      "evaluate",
      [](const py::object& gt, const py::object& est, double max_dt_s) {
        eval::EvalOptions options;
        options.max_dt_s = max_dt_s;
        const nlohmann::json metrics = eval::to_json(
            eval::evaluate_trajectory(to_trajectory(gt), to_trajectory(est), options));
        return py::module_::import("json").attr("loads")(metrics.dump());
      },
      py::arg("gt"), py::arg("est"), py::arg("max_dt_s") = 0.02,
      "Metrics of `est` against `gt` (N×8 arrays [t, x, y, z, qx, qy, qz, qw] or TUM files) "
      "as `ekfslam eval --json` prints them: ate_rmse_m, rpe_trans_rmse_m_per_s, epen_pct, ...");
}

}  // namespace ekfslam::python
