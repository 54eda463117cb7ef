#pragma once

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/sinks/mqtt_publisher.h"
#include "monosl/station/event_hub.h"
#include "monosl/station/frame_keeper.h"
#include "monosl/station/iso_time.h"
#include "monosl/station/metrics.h"
#include "monosl/station/results_store.h"
#include "monosl/station/station_config.h"
#include "monosl/station/station_module.h"

namespace monosl::station {

class Inspections;

// An error a request is answered with: its HTTP status and message.
class RequestError : public Error {
 public:
  RequestError(int status, const std::string& message) : Error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// The measurement station: its modules, each measuring on request or by
// itself, every result judged, stored, announced on the event stream and
// published to the plant's MQTT broker.
class Station {
 public:
  // Opens the store, the broker connection and every module. Throws monosl::Error.
  explicit Station(StationConfig config);
  ~Station();
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;

  // Starts the modules that measure by themselves (trigger continuous, range).
  void Start();
  // Stops them and wakes the event stream's clients.
  void Stop();

  // Measures `module` now, from its source or from `upload` (may be empty),
  // and records the result. Throws RequestError (404 unknown module, 422
  // an image it cannot measure, 503 a source that cannot deliver).
  ResultRecord Measure(const std::string& module, const cv::Mat& upload = cv::Mat(), const std::string& upload_name = "");

  // PUT …/tolerances: the module's tolerances from now on, kept in the store
  // so that a restart keeps them. Throws RequestError (404, 400, 503).
  void SetTolerances(const std::string& module, std::vector<ToleranceBand> bands);

  // GET /api/modules: each module's configuration, state, sensor, last
  // result and capability over the last results.
  nlohmann::json ModulesJson();
  // The record as the API gives it: its fields, values, verdict and links.
  nlohmann::json RecordJson(const ResultRecord& record) const;
  // Fills in the values of a record stored before they were kept with it.
  void CompleteValues(ResultRecord* record) const;
  // The overlay or kept frame of a result, inside the data folder; empty when there is none.
  std::filesystem::path OverlayFile(const ResultRecord& record) const;
  std::filesystem::path FrameFile(const ResultRecord& record) const;

  // A plan feature's measurement: judged by the feature's gauge, stored with
  // the inspection's entry in one transaction (see ResultsStore::RecordFeature),
  // then announced as a result. Throws monosl::Error when the store fails.
  FeatureEntry RecordFeature(StationModule& module, ModuleResult&& result, const std::vector<ToleranceBand>& bands, FeatureEntry entry,
                             int64_t completed_ms);
  // Sends an event of `type` to the event stream and to MQTT at monosl/<station>/<type>.
  void Announce(const std::string& type, const nlohmann::json& data);

  StationModule* FindModule(const std::string& name);
  Inspections& inspections() { return *inspections_; }
  ResultsStore& store() { return *store_; }
  EventHub& events() { return events_; }
  Metrics& metrics() { return metrics_; }
  const StationConfig& config() const { return config_; }

 private:
  // Stores the result (overlay and frame first), announces and publishes
  // it, and sets the module idle. Throws monosl::Error when the store fails.
  ResultRecord Record(StationModule& module, ModuleResult&& result);
  // The record of a result judged against `bands` (the overlay and frame kept first).
  ResultRecord NewRecord(StationModule& module, ModuleResult& result, const std::vector<ToleranceBand>& bands);
  // After a result is stored: metrics, the event stream, MQTT; the module idle again.
  void AnnounceResult(StationModule& module, const ResultRecord& record, const ModuleResult& result);
  void PublishStatus(StationModule& module);
  void RunContinuously(StationModule* module);
  void PauseUnlessStopping(std::chrono::milliseconds how_long);
  void RestoreTolerances(StationModule& module);
  // The module's tolerances as the configuration gives them (a module's own change with PUT aside).
  const std::vector<ToleranceBand>& ConfiguredTolerances(const std::string& module) const;
  // The module's values in a measurement's result.
  nlohmann::json ValuesOf(const StationModule& module, const nlohmann::json& result) const;

  // Overlays are for the page: JPEG, at most the width ShrinkForPage gives.
  static constexpr const char* kOverlayExtension = ".jpg";

  // One station per data folder: two would remove each other's overlays and
  // frames. Held (an flock on <data>/station.lock) while the station runs.
  class DataFolderLock {
   public:
    explicit DataFolderLock(const std::filesystem::path& data);  // throws monosl::Error when another station holds it
    ~DataFolderLock();
    DataFolderLock(const DataFolderLock&) = delete;
    DataFolderLock& operator=(const DataFolderLock&) = delete;

   private:
    int fd_ = -1;
  };

  StationConfig config_;
  std::unique_ptr<DataFolderLock> data_lock_;
  std::unique_ptr<ResultsStore> store_;
  std::unique_ptr<sinks::MqttPublisher> mqtt_;
  std::vector<std::unique_ptr<StationModule>> modules_;
  EventHub events_{256};  // a client further behind reads the store by id
  Metrics metrics_;
  // Overlays per module, so that a busy module never pushes out another's.
  std::map<std::string, std::unique_ptr<FrameKeeper>> overlays_;
  std::unique_ptr<FrameKeeper> frames_;
  std::unique_ptr<Inspections> inspections_;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> images_kept_{0};  // numbers the kept frames' and overlays' names
  std::vector<std::thread> threads_;
};

// The verdict of a result against the bands: pass, fail, or none (no bands,
// or a status other than ok).
gapflush::Verdict JudgeResult(const nlohmann::json& result, const std::vector<ToleranceBand>& bands);

}  // namespace monosl::station
