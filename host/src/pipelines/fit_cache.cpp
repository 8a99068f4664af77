#include "inklearn/host/fit_cache.hpp"

namespace inklearn::host {

FitResult FitCache::get(const std::string& plugin_id, const nlohmann::json& params, std::uint64_t seed,
                        const Eigen::MatrixXd& samples, const std::function<FitResult()>& fit) {
  // nlohmann::json keeps object keys sorted, so dump() is canonical.
  std::string key = plugin_id + '\n' + std::to_string(seed) + '\n' + params.dump();
  for (const Entry& e : entries_)
    if (e.key == key && e.samples.rows() == samples.rows() && e.samples.cols() == samples.cols() &&
        (e.samples.array() == samples.array()).all()) {
      ++reused_;
      return e.fit;
    }
  FitResult result = fit();
  entries_.push_back({std::move(key), samples, result});
  return result;
}

}  // namespace inklearn::host
