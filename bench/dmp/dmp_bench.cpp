// Benchmark of the "dmp" plugin (issue 2): a 2-D demonstration of 1000 samples, 50 basis functions
// per dimension; times learn() and a 1000-step rollout() and reports the rollout's RMSE to the demo.
// Prints one JSON line per measurement (bench_util.hpp), then the peers' anchor figures as separate
// lines: movement_primitives and dmpbbo cannot be installed here, so their figures were measured
// elsewhere on this kind of machine and are NOT same-run measurements.
//
// Usage: bench_dmp PLUGIN_DIR [LASA_MAT]
//   PLUGIN_DIR = <build>/lib/inklearn/plugins; LASA_MAT = a LASA .mat file (its first demo is used).
//   Without LASA_MAT the demo is a synthetic C-like curve with minimum-jerk timing (1000 samples).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <matio.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "bench_util.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"
#include "inklearn/core/loader.hpp"

namespace {

constexpr int kBasis = 50;

struct Demo {
  inklearn::Trajectory trajectory;
  std::string source;
};

/// Field `name` (a double matrix with `rows` rows) of demos{1} in a LASA .mat file.
Eigen::MatrixXd lasa_field(matvar_t* demo, const char* name, int rows, const std::string& path) {
  matvar_t* field = Mat_VarGetStructFieldByName(demo, name, 0);
  if (field == nullptr || field->class_type != MAT_C_DOUBLE || field->rank != 2 ||
      field->dims[0] != static_cast<std::size_t>(rows))
    throw std::runtime_error(path + ": demos{1}." + name + " is not a " + std::to_string(rows) + " x N double matrix");
  return Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(field->data), rows,
                                           static_cast<Eigen::Index>(field->dims[1]));
}

/// The first demonstration of a LASA .mat file (time 1 x N, pos 2 x N).
Demo lasa_demo(const std::string& path) {
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (mat == nullptr) throw std::runtime_error(path + ": cannot open as a MATLAB file");
  matvar_t* demos = Mat_VarRead(mat, "demos");
  Mat_Close(mat);
  if (demos == nullptr || demos->class_type != MAT_C_CELL) {
    Mat_VarFree(demos);
    throw std::runtime_error(path + ": no 'demos' cell array");
  }
  Demo d;
  try {
    matvar_t* first = Mat_VarGetCell(demos, 0);
    if (first == nullptr || first->class_type != MAT_C_STRUCT)
      throw std::runtime_error(path + ": demos{1} is not a struct");
    d.trajectory.time = lasa_field(first, "t", 1, path).transpose();
    d.trajectory.position = lasa_field(first, "pos", 2, path).transpose();
  } catch (...) {
    Mat_VarFree(demos);
    throw;
  }
  Mat_VarFree(demos);
  d.source = std::filesystem::path(path).stem().string() + " demo 1 (LASA)";
  return d;
}

/// A C-like arc with minimum-jerk timing over 2 s, at LASA scale.
Demo synthetic_demo() {
  Demo d;
  const int n = 1000;
  d.trajectory.time = Eigen::VectorXd::LinSpaced(n, 0.0, 2.0);
  d.trajectory.position.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double u = d.trajectory.time[i] / 2.0, s = u * u * u * (10 - 15 * u + 6 * u * u);
    const double a = 1.2 * M_PI * s + 0.3;
    d.trajectory.position.row(i) << 40.0 * std::cos(a), 30.0 * std::sin(a) + 10.0 * s;
  }
  d.source = "synthetic C-like arc, minimum-jerk timing";
  return d;
}

void print_anchor(const char* task, const char* peer, double peer_seconds, double ours_seconds) {
  inklearn::bench::emit_anchor({{"task", task}, {"N", 1000}, {"n_basis", kBasis}}, peer, peer_seconds, ours_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s PLUGIN_DIR [LASA_MAT]\n", argv[0]);
    return 2;
  }
  inklearn::PluginRegistry registry;
  registry.load_file(std::filesystem::path(argv[1]) / "inklearn_plugin_dmp.so");
  const Demo demo = argc == 3 ? lasa_demo(argv[2]) : synthetic_demo();
  const inklearn::Trajectory& y = demo.trajectory;
  const double extent = (y.position.colwise().maxCoeff() - y.position.colwise().minCoeff()).maxCoeff();
  const nlohmann::json base = {{"N", y.steps()}, {"D", y.dim()}, {"n_basis", kBasis}, {"data", demo.source}};

  double learn_median = 0.0, rollout_median = 0.0;
  for (const char* integrator : {"euler", "rk4"}) {
    const auto dmp =
        registry.create_as<inklearn::MovementPrimitive>("dmp", {{"n_basis", kBasis}, {"integrator", integrator}});
    nlohmann::json fields = base;
    fields["impl"] = "inklearn dmp";
    fields["integrator"] = integrator;
    if (std::string(integrator) == "euler") {  // learning does not depend on the integrator
      fields["task"] = "dmp_learn";
      fields["goal_s"] = 1e-3;
      const auto t = inklearn::bench::time_it([&] { dmp->learn(y, {}); }, 300, 10);
      inklearn::bench::emit(fields, t);
      learn_median = t.median_s;
    }
    dmp->learn(y, {});
    inklearn::Trajectory r;
    fields["task"] = "dmp_rollout";
    fields["goal_s"] = 6e-3;
    const auto t = inklearn::bench::time_it([&] { r = dmp->rollout({}); }, 300, 10);
    fields["steps"] = r.steps();
    inklearn::bench::emit(fields, t);
    if (std::string(integrator) == "euler") rollout_median = t.median_s;

    const Eigen::VectorXd err = (r.position - y.position).rowwise().norm();
    nlohmann::json acc = base;
    acc["task"] = "dmp_rollout_error";
    acc["impl"] = "inklearn dmp";
    acc["integrator"] = integrator;
    acc["rmse"] = std::sqrt(err.squaredNorm() / static_cast<double>(err.size()));
    acc["rmse_rel_extent"] = acc["rmse"].get<double>() / extent;
    acc["max_error_rel_extent"] = err.maxCoeff() / extent;
    acc["end_error_rel_extent"] = err[err.size() - 1] / extent;
    std::printf("%s\n", acc.dump().c_str());
  }
  // Anchors from issue 2 (same task sizes: 1000 samples, 50 basis functions, 2-D).
  print_anchor("dmp_learn", "movement_primitives", 6e-3, learn_median);
  print_anchor("dmp_rollout", "dmpbbo (C++ step-wise integration)", 13e-3, rollout_median);
  return 0;
}
