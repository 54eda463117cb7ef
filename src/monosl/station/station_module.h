#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/acquire/frame_source.h"
#include "monosl/acquire/range_trigger.h"
#include "monosl/core/sensor.h"
#include "monosl/station/measurer.h"
#include "monosl/station/station_config.h"

namespace monosl::station {

// What a module is doing.
enum class ModuleState { kIdle, kMeasuring, kSourceError };
// "idle", "measuring" or "source error: <reason>".
std::string StateText(ModuleState state, const std::string& reason);

// A measurement ready to be recorded, with the frame it ends on.
struct ModuleResult {
  Measurement measurement;
  acquire::Frame last_frame;
  std::string frame_name;  // "sim:gapflush#3", "sim:gapflush#3 … #7" when combined, "upload:part.png"
  int frames = 1;
  std::chrono::steady_clock::time_point started;  // when its first frame arrived
};

// How one feature of a plan is measured on a module: a gauge with the
// feature's own options and tolerances, the frames it combines and, for a
// simulated joint, a frame source of its own (else the module's).
struct FeatureGauge {
  std::unique_ptr<Measurer> measurer;
  int frames = 1;
  std::string source_uri;                        // empty: the module's source
  std::unique_ptr<acquire::FrameSource> source;  // opened at its first frame
};

// The hex SHA-256 of `bytes`.
std::string Sha256Hex(const std::string& bytes);

// One sensor module of the station: its sensor, its frame source and its
// measurement. Measuring is serialised per module (a measurement may keep
// state from frame to frame, as slip does); modules measure in parallel.
class StationModule {
 public:
  // Loads the sensor and checks that it suits the measurement; the source
  // is opened at the first frame. Throws monosl::Error.
  explicit StationModule(const ModuleConfig& config);

  // `combine` frames from the source as one result. A source that comes to
  // its end starts again (a slip module's reference with it). Throws
  // monosl::Error when the source cannot deliver.
  ModuleResult MeasureFromSource();
  // `gauge.frames` frames, from the gauge's own source or the module's, as
  // one result of the gauge. Throws monosl::Error when the source cannot deliver.
  ModuleResult MeasureFeature(FeatureGauge& gauge);
  // The measurer of a feature: this module's sensor with the feature's options. Throws monosl::Error.
  std::unique_ptr<Measurer> FeatureMeasurer(const ModuleConfig& feature_options) const;
  // An uploaded image, measured on its own.
  ModuleResult MeasureImage(const cv::Mat& image, const std::string& name);
  // For trigger continuous and range: the next frame; a result once a
  // group is complete (range: only frames with the target in range, the
  // group ending early when the target leaves).
  std::optional<ModuleResult> Step();

  const ModuleConfig& config() const { return config_; }
  const Sensor& sensor() const { return sensor_; }
  const std::string& sensor_hash() const { return sensor_hash_; }
  const std::string& calibration_date() const { return calibration_date_; }  // the sensor file's time, ISO 8601; "built-in"
  std::vector<std::string> value_names() const { return measurer_->ValueNames(); }
  // The tolerances, changeable while running (PUT …/tolerances).
  std::vector<ToleranceBand> tolerances() const;
  void SetTolerances(std::vector<ToleranceBand> bands);

  // Idle, measuring (from the first frame asked for until the result is
  // recorded: the station sets it back), or a source error with its reason.
  ModuleState state() const;
  // The state as the API, the event stream and MQTT show it (StateText).
  std::string state_text() const;
  void SetState(ModuleState state, const std::string& reason = "");
  // Called (outside any lock of the module) after each change of state.
  void OnStateChange(std::function<void()> listener);

 private:
  acquire::Frame NextFrame();
  // The next frame of `source` (opened from `uri` when null), started again at its end.
  acquire::Frame NextFrameOf(std::unique_ptr<acquire::FrameSource>& source, const std::string& uri, Measurer& measurer);
  ModuleResult Finish(std::vector<acquire::Frame> frames, std::vector<Measurement> parts, Measurer& measurer);

  ModuleConfig config_;
  Sensor sensor_;
  std::string sensor_hash_, calibration_date_;
  std::unique_ptr<Measurer> measurer_;
  std::unique_ptr<acquire::FrameSource> source_;
  std::mutex measuring_;  // one measurement at a time
  // Step's frames, gathered into the groups that give one result each.
  struct MeasuredFrame {
    acquire::Frame frame;
    Measurement measurement;
  };
  acquire::RangeTrigger<MeasuredFrame> trigger_;
  mutable std::mutex state_mutex_;  // state_ and the tolerances
  ModuleState state_ = ModuleState::kIdle;
  std::string state_reason_;  // a source error's
  std::function<void()> state_listener_;
};

// Checks that each band names a value the measurement gives. Throws monosl::Error.
void CheckTolerances(const std::vector<ToleranceBand>& bands, const std::vector<std::string>& value_names, const std::string& where);

}  // namespace monosl::station
