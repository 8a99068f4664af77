#include "inklearn/host/progress.hpp"

#include <cmath>
#include <ostream>

namespace inklearn::host {

StreamProgress::StreamProgress(std::ostream& out, bool quiet, double interval_seconds)
    : out_(out), quiet_(quiet), interval_(interval_seconds) {}

void StreamProgress::report(std::string_view stage, double fraction, std::string_view message) {
  if (quiet_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const bool new_stage = stage != last_stage_;
  const bool done = fraction >= 1.0;
  if (!new_stage && !done && now - last_time_ < interval_) return;
  last_stage_ = std::string(stage);
  last_time_ = now;
  out_ << "[" << stage << "]";
  if (fraction >= 0.0) out_ << " " << static_cast<int>(std::lround(std::fmin(fraction, 1.0) * 100.0)) << "%";
  if (!message.empty()) out_ << " " << message;
  out_ << std::endl;
}

}  // namespace inklearn::host
