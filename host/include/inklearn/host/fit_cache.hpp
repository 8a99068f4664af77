#pragma once
/// \file fit_cache.hpp
/// Mixture fits one run hands to the next (docs/studies.md, "Shared fits"). Variants of a study
/// often differ only after the fit (GMM and GMM+DA differ in the deviation analysis alone); the
/// study runner gives such runs of one item one FitCache, so the second run takes the first one's
/// fits instead of repeating them. A fit is reused only when everything it depends on is the
/// same: the plugin, its resolved parameters, the seed and the samples (equal values, same_values). Fits are
/// deterministic for a seed (tests/conformance checks it for every mixture plugin), so a reused
/// fit is the fit the run would have computed. The steps that follow a stroke's fit before the
/// variants differ (its time encoding, joint model and regression: GMM and GMM+DA differ only
/// after them) are kept the same way, keyed by everything they depend on.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/types.hpp"
#include "inklearn/time_encoding/time_encoding.hpp"

namespace inklearn::host {

/// Whether a and b have the same shape and equal values: the test by which work done on one
/// matrix is reused for another (the fit caches here, the stroke measures' memos).
inline bool same_values(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

/// A stroke's time encoding, the joint model built from it and the regression on t.
struct StrokeRegression {
  TimeEncoding time;
  Mixture joint;
  Trajectory regression;
};

/// Not thread-safe: one cache per worker and group of runs.
class FitCache {
 public:
  /// The cached fit of `samples` by `plugin_id` with `params` and `seed`, else `fit()`, which is
  /// then cached. Within one cache, plugin ids name the same plugin (one registry per study).
  FitResult get(const std::string& plugin_id, const nlohmann::json& params, std::uint64_t seed,
                const Eigen::MatrixXd& samples, const std::function<FitResult()>& fit);
  /// How many get() calls returned a cached fit.
  std::size_t reused() const { return reused_; }

  /// The cached regression of the stroke with `samples` and `median` whose fit and regression
  /// settings `key` names in full (the caller's duty: the fit's plugin, parameters and seed, the
  /// time encoding's, joint model's and regressor's settings), else `compute()`, then cached.
  StrokeRegression regression(const std::string& key, const Eigen::MatrixXd& samples, const Eigen::MatrixXd& median,
                              const std::function<StrokeRegression()>& compute);
  /// How many regression() calls returned a cached regression.
  std::size_t reused_regressions() const { return reused_regressions_; }

 private:
  struct Entry {
    std::string key;  // plugin id, seed and the parameters' canonical JSON
    Eigen::MatrixXd samples;
    FitResult fit;
  };
  struct RegressionEntry {
    std::string key;
    Eigen::MatrixXd samples, median;
    StrokeRegression result;
  };
  std::vector<Entry> entries_;
  std::vector<RegressionEntry> regressions_;
  std::size_t reused_ = 0, reused_regressions_ = 0;
};

}  // namespace inklearn::host
