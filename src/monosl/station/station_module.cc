#include "monosl/station/station_module.h"

#include <openssl/evp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"

namespace monosl::station {
namespace {

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < length; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

namespace {

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The hash of what the sensor file says: its bytes, or a built-in sensor as
// it would be written to a file.
std::string SensorHash(const std::string& sensor_argument, const Sensor& sensor) {
  if (!IsBuiltinSensor(sensor_argument) || std::filesystem::is_regular_file(sensor_argument)) {
    return Sha256Hex(FileBytes(sensor_argument));
  }
  const std::filesystem::path temporary =
      std::filesystem::temp_directory_path() / ("monosl-sensor-" + std::to_string(::getpid()) + "-" + sensor_argument + ".yaml");
  SaveSensor(sensor, temporary.string());
  const std::string hash = Sha256Hex(FileBytes(temporary.string()));
  std::filesystem::remove(temporary);
  return hash;
}

std::string FileTimeIso(const std::string& path) {
  std::error_code ec;
  const auto written = std::filesystem::last_write_time(path, ec);
  if (ec) return "unknown";
  const auto system = std::chrono::file_clock::to_sys(written);
  const std::time_t t = std::chrono::system_clock::to_time_t(system);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

Sensor LoadModuleSensor(const ModuleConfig& config) {
  if (IsBuiltinSensor(config.sensor) && !std::filesystem::is_regular_file(config.sensor)) return BuiltinSensor(config.sensor);
  return LoadSensor(config.sensor);
}

}  // namespace

void CheckTolerances(const std::vector<ToleranceBand>& bands, const std::vector<std::string>& value_names, const std::string& where) {
  for (const ToleranceBand& band : bands) {
    if (std::find(value_names.begin(), value_names.end(), band.value) != value_names.end()) continue;
    std::string names;
    for (const std::string& n : value_names) names += (names.empty() ? "" : ", ") + n;
    throw Error(where + ": tolerances." + band.value + " is not a value of this measurement (" + names + ")");
  }
}

StationModule::StationModule(const ModuleConfig& config)
    : config_(config), sensor_(LoadModuleSensor(config)), trigger_(config.combine, config.trigger == Trigger::kRange) {
  try {
    acquire::CheckSourceUri(config_.source);  // at start, not at the first measurement
    measurer_ = MakeMeasurer(config_, sensor_);
  } catch (const Error& e) {
    throw Error("module " + config_.name + ": " + e.what());
  }
  CheckTolerances(config_.tolerances, measurer_->ValueNames(), "module " + config_.name);
  sensor_hash_ = SensorHash(config_.sensor, sensor_);
  calibration_date_ = IsBuiltinSensor(config_.sensor) && !std::filesystem::is_regular_file(config_.sensor) ? "built-in" : FileTimeIso(config_.sensor);
}

acquire::Frame StationModule::NextFrame() { return NextFrameOf(source_, config_.source, *measurer_); }

acquire::Frame StationModule::NextFrameOf(std::unique_ptr<acquire::FrameSource>& source, const std::string& uri, Measurer& measurer) {
  acquire::Frame frame;
  try {
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (!source) source = acquire::OpenSource(uri);
      if (source->Next(&frame)) {
        if (frame.image.empty() && !frame.encoded.empty()) frame.image = DecodeImage(frame.encoded, frame.name);
        frame.encoded.clear();
        return frame;
      }
      source.reset();  // at its end: start again, with a new reference for what follows the object
      measurer.Restart();
    }
  } catch (const Error& e) {
    source.reset();
    SetState(ModuleState::kSourceError, e.what());
    throw Error("module " + config_.name + ": " + e.what());
  }
  SetState(ModuleState::kSourceError, "no frames");
  throw Error("module " + config_.name + ": the source " + uri + " delivered no frames");
}

ModuleResult StationModule::Finish(std::vector<acquire::Frame> frames, std::vector<Measurement> parts, Measurer& measurer) {
  ModuleResult out;
  out.frames = static_cast<int>(frames.size());
  out.started = frames.front().arrived;
  out.frame_name = frames.front().name;
  if (frames.size() > 1) out.frame_name += " … " + frames.back().name;
  out.measurement = frames.size() == 1 ? std::move(parts.front()) : measurer.Combine(frames, parts);
  out.last_frame = std::move(frames.back());
  return out;
}

ModuleResult StationModule::MeasureFromSource() {
  std::lock_guard<std::mutex> lock(measuring_);
  SetState(ModuleState::kMeasuring);  // from the first frame asked for: a simulated or triggered frame takes its time too
  std::vector<acquire::Frame> frames;
  std::vector<Measurement> parts;
  for (int i = 0; i < config_.combine; ++i) {
    frames.push_back(NextFrame());
    parts.push_back(measurer_->Measure(frames.back()));
  }
  return Finish(std::move(frames), std::move(parts), *measurer_);
}

ModuleResult StationModule::MeasureFeature(FeatureGauge& gauge) {
  std::lock_guard<std::mutex> lock(measuring_);
  SetState(ModuleState::kMeasuring);
  std::vector<acquire::Frame> frames;
  std::vector<Measurement> parts;
  for (int i = 0; i < gauge.frames; ++i) {
    frames.push_back(gauge.source_uri.empty() ? NextFrame() : NextFrameOf(gauge.source, gauge.source_uri, *gauge.measurer));
    parts.push_back(gauge.measurer->Measure(frames.back()));
  }
  return Finish(std::move(frames), std::move(parts), *gauge.measurer);
}

std::unique_ptr<Measurer> StationModule::FeatureMeasurer(const ModuleConfig& feature_options) const {
  return MakeGapFlushMeasurer(feature_options, sensor_, true);
}

ModuleResult StationModule::MeasureImage(const cv::Mat& image, const std::string& name) {
  std::lock_guard<std::mutex> lock(measuring_);
  SetState(ModuleState::kMeasuring);
  acquire::Frame frame;
  frame.image = image;
  frame.name = name;
  frame.arrived = std::chrono::steady_clock::now();
  std::vector<Measurement> parts{measurer_->Measure(frame)};
  return Finish({frame}, std::move(parts), *measurer_);
}

std::optional<ModuleResult> StationModule::Step() {
  std::lock_guard<std::mutex> lock(measuring_);
  acquire::Frame frame = NextFrame();  // waiting for a frame is not measuring
  SetState(ModuleState::kMeasuring);
  Measurement m = measurer_->Measure(frame);
  const bool in_range = m.target_in_range;
  std::optional<std::vector<MeasuredFrame>> group = trigger_.Add({std::move(frame), std::move(m)}, in_range);
  if (!group) {
    SetState(ModuleState::kIdle);
    return std::nullopt;
  }
  std::vector<acquire::Frame> frames;
  std::vector<Measurement> parts;
  for (MeasuredFrame& f : *group) {
    frames.push_back(std::move(f.frame));
    parts.push_back(std::move(f.measurement));
  }
  return Finish(std::move(frames), std::move(parts), *measurer_);
}

std::vector<ToleranceBand> StationModule::tolerances() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return config_.tolerances;
}

void StationModule::SetTolerances(std::vector<ToleranceBand> bands) {
  CheckTolerances(bands, measurer_->ValueNames(), "module " + config_.name);
  std::lock_guard<std::mutex> lock(state_mutex_);
  config_.tolerances = std::move(bands);
}

std::string StateText(ModuleState state, const std::string& reason) {
  switch (state) {
    case ModuleState::kIdle: return "idle";
    case ModuleState::kMeasuring: return "measuring";
    case ModuleState::kSourceError: return "source error: " + reason;
  }
  return "?";
}

ModuleState StationModule::state() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return state_;
}

std::string StationModule::state_text() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return StateText(state_, state_reason_);
}

void StationModule::SetState(ModuleState state, const std::string& reason) {
  std::function<void()> listener;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (state_ == state && state_reason_ == reason) return;
    state_ = state;
    state_reason_ = reason;
    listener = state_listener_;
  }
  if (listener) listener();
}

void StationModule::OnStateChange(std::function<void()> listener) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  state_listener_ = std::move(listener);
}

}  // namespace monosl::station
