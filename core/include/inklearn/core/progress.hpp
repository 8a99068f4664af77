#pragma once
/// \file progress.hpp
/// Progress reporting and run context shared by every plugin call.
#include <cstdint>
#include <string_view>

#include "inklearn/core/export.hpp"

namespace inklearn {

/// Receives progress from long-running calls. Implementations must be cheap and thread-safe
/// when one sink is shared between parallel items.
class INKLEARN_CORE_EXPORT ProgressSink {
 public:
  virtual ~ProgressSink();
  /// \param stage short name ("em", "lwr", ...); \param fraction in [0, 1] or negative when
  /// unknown; \param message free text (for example "iter 12 logL -1234.5").
  virtual void report(std::string_view stage, double fraction, std::string_view message) = 0;
};

/// Everything a plugin call gets besides its data: the seed (all randomness must derive from it,
/// so equal seeds give bit-identical results) and an optional progress sink.
struct RunContext {
  std::uint64_t seed = 1;
  ProgressSink* progress = nullptr;

  void report(std::string_view stage, double fraction, std::string_view message) const {
    if (progress != nullptr) progress->report(stage, fraction, message);
  }
};

}  // namespace inklearn
