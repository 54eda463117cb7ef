#include "monosl/station/metrics.h"

#include <sstream>

namespace monosl::station {

void Metrics::CountFrames(const std::string& module, int frames) {
  std::lock_guard<std::mutex> lock(mutex_);
  frames_[module] += frames;
}

void Metrics::CountMeasurement(const std::string& module, const std::string& status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++measurements_[{module, status}];
  Latency& l = latency_[module];
  for (size_t i = 0; i < kLatencyBuckets.size(); ++i) l.buckets[i] += seconds <= kLatencyBuckets[i];
  ++l.count;
  l.sum += seconds;
}

void Metrics::CountRequest(int http_status) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[http_status];
}

void Metrics::CountSourceError(const std::string& module) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++source_errors_[module];
}

void Metrics::CountStoreError(const std::string& module) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++store_errors_[module];
}

std::string Metrics::Prometheus() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::ostringstream out;
  out << "# HELP monosl_frames_total Frames measured, by module.\n# TYPE monosl_frames_total counter\n";
  for (const auto& [module, n] : frames_) out << "monosl_frames_total{module=\"" << module << "\"} " << n << "\n";
  out << "# HELP monosl_measurements_total Results stored, by module and status.\n# TYPE monosl_measurements_total counter\n";
  for (const auto& [key, n] : measurements_) {
    out << "monosl_measurements_total{module=\"" << key.first << "\",status=\"" << key.second << "\"} " << n << "\n";
  }
  out << "# HELP monosl_source_errors_total Frames a module's source failed to deliver.\n# TYPE monosl_source_errors_total counter\n";
  for (const auto& [module, n] : source_errors_) out << "monosl_source_errors_total{module=\"" << module << "\"} " << n << "\n";
  out << "# HELP monosl_store_errors_total Results or changes the results store could not take, by module.\n"
         "# TYPE monosl_store_errors_total counter\n";
  for (const auto& [module, n] : store_errors_) out << "monosl_store_errors_total{module=\"" << module << "\"} " << n << "\n";
  out << "# HELP monosl_measurement_seconds From the first frame to the stored result.\n# TYPE monosl_measurement_seconds histogram\n";
  for (const auto& [module, l] : latency_) {
    for (size_t i = 0; i < kLatencyBuckets.size(); ++i) {
      out << "monosl_measurement_seconds_bucket{module=\"" << module << "\",le=\"" << kLatencyBuckets[i] << "\"} " << l.buckets[i] << "\n";
    }
    out << "monosl_measurement_seconds_bucket{module=\"" << module << "\",le=\"+Inf\"} " << l.count << "\n";
    out << "monosl_measurement_seconds_sum{module=\"" << module << "\"} " << l.sum << "\n";
    out << "monosl_measurement_seconds_count{module=\"" << module << "\"} " << l.count << "\n";
  }
  out << "# HELP monosl_http_requests_total HTTP requests answered, by status code.\n# TYPE monosl_http_requests_total counter\n";
  for (const auto& [code, n] : requests_) out << "monosl_http_requests_total{code=\"" << code << "\"} " << n << "\n";
  return out.str();
}

}  // namespace monosl::station
