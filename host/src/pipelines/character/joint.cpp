// The joint (t, u, v) model a regressor conditions on t (config "character.regression.model";
// method.md §4.1, docs/character-pipeline.md "Regression").
#include <algorithm>
#include <cmath>

#include "inklearn/core/errors.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

// Gaussian components from the weighted moments of the rows of `xi` (N x D) under the weights in
// the columns of `w` (N x K). Columns with (almost) no weight are left out.
Mixture weighted_moments(const Eigen::MatrixXd& xi, const Eigen::MatrixXd& w, double reg) {
  const Eigen::Index d = xi.cols();
  std::vector<Component> components;
  const double total = w.sum();
  for (Eigen::Index k = 0; k < w.cols(); ++k) {
    const double mass = w.col(k).sum();
    if (!(mass > 1e-9 * total) || mass < 1e-6) continue;
    const Eigen::RowVectorXd mean = (w.col(k).transpose() * xi) / mass;
    const Eigen::MatrixXd centred = xi.rowwise() - mean;
    Eigen::MatrixXd cov = (centred.transpose() * w.col(k).asDiagonal() * centred) / mass;
    cov = 0.5 * (cov + cov.transpose()) + reg * Eigen::MatrixXd::Identity(d, d);
    components.push_back(Mixture::linear_component(mass, mean.transpose(), cov));
  }
  if (components.empty()) throw AlgorithmError("joint (t, u, v) model: no component keeps any sample");
  double sum = 0.0;
  for (const auto& c : components) sum += c.weight;
  for (auto& c : components) c.weight /= sum;
  return Mixture(static_cast<int>(d), std::move(components));
}

// Hard weights of K equal slices of [0, max t].
Eigen::MatrixXd time_slices(const Eigen::VectorXd& t, int k) {
  const double duration = t.size() > 0 ? t.maxCoeff() : 0.0;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(t.size(), k);
  for (Eigen::Index n = 0; n < t.size(); ++n) {
    const int slice = duration > 0.0 ? std::min(k - 1, static_cast<int>(t[n] / duration * k)) : 0;
    w(n, slice) = 1.0;
  }
  return w;
}

}  // namespace

Mixture joint_model(JointModel model, const Eigen::MatrixXd& samples, const FitResult& fit, const TimeEncoding& time,
                    int em_iterations, double reg) {
  if (model == JointModel::kTimeline) return joint_time_mixture(fit.mixture, time.timeline);
  Eigen::MatrixXd xi(samples.rows(), 3);
  xi << time.time, samples;
  const Eigen::MatrixXd start = model == JointModel::kPosterior ? fit.mixture.responsibilities(samples)
                                                                : time_slices(time.time, fit.mixture.size());
  Mixture m = weighted_moments(xi, start, reg);
  for (int i = 0; i < em_iterations; ++i) m = weighted_moments(xi, m.responsibilities(xi), reg);
  m.validate();
  return m;
}

}  // namespace inklearn::host::character
