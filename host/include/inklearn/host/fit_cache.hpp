#pragma once
/// \file fit_cache.hpp
/// Mixture fits one run hands to the next (docs/studies.md, "Shared fits"). Variants of a study
/// often differ only after the fit (GMM and GMM+DA differ in the deviation analysis alone); the
/// study runner gives such runs of one item one FitCache, so the second run takes the first one's
/// fits instead of repeating them. A fit is reused only when everything it depends on is the
/// same: the plugin, its resolved parameters, the seed and the samples, bit for bit. Fits are
/// deterministic for a seed (tests/conformance checks it for every mixture plugin), so a reused
/// fit is the fit the run would have computed.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/kinds/mixture_model.hpp"

namespace inklearn::host {

/// Not thread-safe: one cache per worker and group of runs.
class FitCache {
 public:
  /// The cached fit of `samples` by `plugin_id` with `params` and `seed`, else `fit()`, which is
  /// then cached. Within one cache, plugin ids name the same plugin (one registry per study).
  FitResult get(const std::string& plugin_id, const nlohmann::json& params, std::uint64_t seed,
                const Eigen::MatrixXd& samples, const std::function<FitResult()>& fit);
  /// How many get() calls returned a cached fit.
  std::size_t reused() const { return reused_; }

 private:
  struct Entry {
    std::string key;  // plugin id, seed and the parameters' canonical JSON
    Eigen::MatrixXd samples;
    FitResult fit;
  };
  std::vector<Entry> entries_;
  std::size_t reused_ = 0;
};

}  // namespace inklearn::host
