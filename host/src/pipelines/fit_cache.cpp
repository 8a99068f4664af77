#include "inklearn/host/fit_cache.hpp"

namespace inklearn::host {

FitResult FitCache::get(const std::string& plugin_id, const nlohmann::json& params, std::uint64_t seed,
                        const Eigen::MatrixXd& samples, const std::function<FitResult()>& fit) {
  // nlohmann::json keeps object keys sorted, so dump() is canonical.
  std::string key = plugin_id + '\n' + std::to_string(seed) + '\n' + params.dump();
  for (const Entry& e : entries_)
    if (e.key == key && same_values(e.samples, samples)) {
      ++reused_;
      return e.fit;
    }
  FitResult result = fit();
  entries_.push_back({std::move(key), samples, result});
  return result;
}

StrokeRegression FitCache::regression(const std::string& key, const Eigen::MatrixXd& samples,
                                      const Eigen::MatrixXd& median, const std::function<StrokeRegression()>& compute) {
  for (const RegressionEntry& e : regressions_)
    if (e.key == key && same_values(e.samples, samples) && same_values(e.median, median)) {
      ++reused_regressions_;
      return e.result;
    }
  StrokeRegression result = compute();
  regressions_.push_back({key, samples, median, result});
  return result;
}

}  // namespace inklearn::host
