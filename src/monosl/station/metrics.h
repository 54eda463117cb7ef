#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace monosl::station {

// The station's counters, written as Prometheus text (GET /metrics).
class Metrics {
 public:
  void CountFrames(const std::string& module, int frames);
  // A result, by status, with the time from its first frame to the stored result.
  void CountMeasurement(const std::string& module, const std::string& status, double seconds);
  void CountRequest(int http_status);
  void CountSourceError(const std::string& module);
  // A result the store could not take (its database away or failing): not the source's fault.
  void CountStoreError(const std::string& module);
  std::string Prometheus() const;

  // Upper bounds of the latency histogram's buckets, seconds.
  static constexpr std::array<double, 11> kLatencyBuckets = {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};

 private:
  struct Latency {
    std::array<uint64_t, kLatencyBuckets.size()> buckets{};
    uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::string, uint64_t> frames_, source_errors_, store_errors_;
  std::map<std::pair<std::string, std::string>, uint64_t> measurements_;
  std::map<std::string, Latency> latency_;
  std::map<int, uint64_t> requests_;
};

}  // namespace monosl::station
