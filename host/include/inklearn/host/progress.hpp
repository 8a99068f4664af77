#pragma once
/// \file progress.hpp
/// The host's progress sink: one line per report on a stream (stderr in the CLI), throttled so
/// that chatty stages (an EM iteration loop) print a line at most every `interval_seconds`.
#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

#include "inklearn/core/progress.hpp"

namespace inklearn::host {

class StreamProgress final : public ProgressSink {
 public:
  /// \param quiet when true nothing is printed.
  explicit StreamProgress(std::ostream& out, bool quiet = false, double interval_seconds = 0.5);
  /// Prints "[stage] 42% message" (no percentage when fraction < 0). A line is always printed
  /// when the stage changes or the fraction reaches 1; otherwise at most once per interval.
  void report(std::string_view stage, double fraction, std::string_view message) override;

 private:
  std::ostream& out_;
  bool quiet_;
  std::chrono::duration<double> interval_;
  std::mutex mutex_;
  std::string last_stage_;
  std::chrono::steady_clock::time_point last_time_{};
};

}  // namespace inklearn::host
