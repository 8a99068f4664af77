#pragma once
// Shared timing helper for bench/ programs: runs a callable `reps` times (after `warmup` runs) and
// prints one JSON line {task, impl, ..., reps, min_s, median_s, max_s} to stdout. Header-only,
// bench-only: no project code depends on it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace inklearn::bench {

struct Timing {
  double min_s = 0, median_s = 0, max_s = 0;
  int reps = 0;
};

/// Min, median and max of measured seconds (at least one).
inline Timing summarise(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  Timing r;
  r.reps = static_cast<int>(t.size());
  r.min_s = t.front();
  r.max_s = t.back();
  const std::size_t n = t.size();
  r.median_s = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  return r;
}

template <class F>
Timing time_it(F&& body, int reps, int warmup = 1) {
  for (int i = 0; i < warmup; ++i) body();
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return summarise(std::move(t));
}

/// Prints `fields` plus the timing as one JSON line and flushes.
inline void emit(nlohmann::json fields, const Timing& t) {
  fields["reps"] = t.reps;
  fields["min_s"] = t.min_s;
  fields["median_s"] = t.median_s;
  fields["max_s"] = t.max_s;
  std::printf("%s\n", fields.dump().c_str());
  std::fflush(stdout);
}

/// Prints a peer's time measured elsewhere (the peer cannot be installed here) as one JSON line
/// beside ours: `fields` (task, sizes) plus impl, anchor, median_s (the peer's),
/// inklearn_median_s, their ratio and a note saying it is not a same-run measurement.
inline void emit_anchor(nlohmann::json fields, const std::string& peer, double peer_seconds, double ours_seconds) {
  fields["impl"] = peer + " (anchor, measured elsewhere on this kind of machine)";
  fields["anchor"] = true;
  fields["median_s"] = peer_seconds;
  fields["inklearn_median_s"] = ours_seconds;
  fields["ratio_peer_over_inklearn"] = peer_seconds / ours_seconds;
  fields["note"] = "not a same-run measurement: the peer cannot be installed here";
  std::printf("%s\n", fields.dump().c_str());
  std::fflush(stdout);
}

}  // namespace inklearn::bench
