#pragma once
// Runs independent pieces of work on the machine's cores.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace inklearn::host {

/// Runs fn(k) for every k < n on up to four threads (k = t, t + threads, ... on thread t); fn
/// must only write its own slot k. An exception from fn(k) stops nothing else; once every thread
/// has finished, the one of the lowest k is rethrown, so a failure reads the same as in a loop.
template <class Fn>
void for_each_index(std::size_t n, const Fn& fn) {
  const std::size_t threads = std::min<std::size_t>(std::max(1u, std::min(4u, std::thread::hardware_concurrency())), n);
  std::vector<std::exception_ptr> failed(threads);
  std::vector<std::size_t> failed_at(threads, n);
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t k = t; k < n; k += threads) {
        try {
          fn(k);
        } catch (...) {
          failed[t] = std::current_exception();
          failed_at[t] = k;
          return;
        }
      }
    });
  for (auto& th : pool) th.join();
  const auto first = std::min_element(failed_at.begin(), failed_at.end());
  if (first != failed_at.end() && *first < n) std::rethrow_exception(failed[static_cast<std::size_t>(first - failed_at.begin())]);
}

}  // namespace inklearn::host
