#pragma once

// A small timing harness for the benchmarks: the median of repeated runs of
// a function, in milliseconds, after a warm-up run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace monosl::bench {

inline double MedianMs(const std::function<void()>& work, int repeats = 7) {
  work();  // warm-up: caches, lazy allocations, thread pools
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// Keeps the optimiser from discarding a result.
template <typename T>
inline void KeepAlive(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

}  // namespace monosl::bench
