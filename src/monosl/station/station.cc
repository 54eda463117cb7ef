#include "monosl/station/station.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>

#include "monosl/core/version.h"
#include "monosl/station/capability.h"
#include "monosl/station/iso_time.h"

namespace monosl::station {
namespace {

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string ModuleTopic(const StationConfig& c, const std::string& module, const std::string& leaf) {
  return "monosl/" + c.name + "/" + module + "/" + leaf;
}

}  // namespace

std::string JudgeResult(const nlohmann::json& result, const std::vector<ToleranceBand>& bands) {
  if (bands.empty() || result.value("status", "") != "ok") return "none";
  for (const ToleranceBand& band : bands) {
    const auto it = result.find(band.value);
    if (it == result.end() || !it->is_number()) return "fail";  // an ok result without the value cannot pass
    if (!(std::abs(it->get<double>() - band.nominal) <= band.tolerance)) return "fail";
  }
  return "pass";
}

Station::Station(StationConfig config) : config_(std::move(config)) {
  CheckStationConfig(config_, "the station configuration");
  const std::filesystem::path data(config_.data_dir);
  store_ = OpenResultsStore(config_.db.empty() ? (data / "results.sqlite").string() : config_.db);
  frames_ = std::make_unique<FrameKeeper>(data / "frames", SIZE_MAX, static_cast<uint64_t>(config_.keep_frames_mb * 1e6));
  for (const ModuleConfig& m : config_.modules) {
    modules_.push_back(std::make_unique<StationModule>(m));
    overlays_[m.name] = std::make_unique<FrameKeeper>(data / "overlays" / m.name, static_cast<size_t>(config_.keep_overlays), UINT64_MAX);
  }
  if (!config_.mqtt.empty()) {
    mqtt_ = std::make_unique<sinks::MqttPublisher>(config_.mqtt, "monosl-" + config_.name + "-" + std::to_string(NowMs()),
                                                   "monosl/" + config_.name + "/status", R"({"state":"offline"})");
    mqtt_->Publish("monosl/" + config_.name + "/status", R"({"state":"online"})", true);
  }
  for (auto& m : modules_) PublishStatus(*m);
}

Station::~Station() { Stop(); }

void Station::Start() {
  acquire::StopRequested() = false;
  for (auto& m : modules_) {
    if (m->config().trigger != Trigger::kRequest) threads_.emplace_back(&Station::RunContinuously, this, m.get());
  }
}

void Station::Stop() {
  stopping_ = true;
  if (!threads_.empty()) acquire::StopRequested() = true;  // a watched folder waiting for its next image gives up
  events_.Close();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

StationModule* Station::FindModule(const std::string& name) {
  for (auto& m : modules_) {
    if (m->config().name == name) return m.get();
  }
  return nullptr;
}

ResultRecord Station::Measure(const std::string& name, const cv::Mat& upload, const std::string& upload_name) {
  StationModule* module = FindModule(name);
  if (!module) throw RequestError(404, "no module named '" + name + "'");
  ModuleResult result;
  if (upload.empty()) {
    try {
      result = module->MeasureFromSource();
    } catch (const Error& e) {
      metrics_.CountSourceError(name);
      PublishStatus(*module);
      throw RequestError(503, e.what());
    }
  } else {
    try {
      result = module->MeasureImage(upload, "upload:" + upload_name);
    } catch (const Error& e) {
      throw RequestError(422, "module " + name + ": " + e.what());
    }
  }
  return Record(*module, std::move(result));
}

void Station::RunContinuously(StationModule* module) {
  const auto interval = std::chrono::duration<double>(module->config().interval_s);
  while (!stopping_) {
    const auto started = std::chrono::steady_clock::now();
    try {
      std::optional<ModuleResult> result = module->Step();
      if (result) Record(*module, std::move(*result));
    } catch (const Error& e) {
      metrics_.CountSourceError(module->config().name);
      PublishStatus(*module);
      std::cerr << "monosl serve: " << e.what() << "; trying again in 2 s\n";
      for (int i = 0; i < 20 && !stopping_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    while (!stopping_ && std::chrono::steady_clock::now() - started < interval) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

ResultRecord Station::Record(StationModule& module, ModuleResult&& r) {
  ResultRecord record;
  record.module = module.config().name;
  record.time_ms = NowMs();
  record.result = std::move(r.measurement.result);
  record.status = record.result.value("status", "unknown");
  record.verdict = JudgeResult(record.result, module.tolerances());
  record.sensor_hash = module.sensor_hash();
  record.software_version = kVersion;
  record.frame_name = r.frame_name;
  const std::string image_name = record.module + "-" + std::to_string(record.time_ms) + "-" + std::to_string(images_kept_++) + ".png";
  if (config_.keep_frames_mb > 0 && !r.last_frame.image.empty() && frames_->Keep(image_name, r.last_frame.image)) {
    record.frame_file = image_name;
  }
  // Written before the record is stored: whoever can read the record can fetch its overlay.
  if (!r.measurement.overlay.empty() && overlays_.at(record.module)->Keep(image_name, ShrinkForPage(r.measurement.overlay))) {
    record.overlay_file = image_name;
  }
  record.id = store_->Insert(record);  // the result is safe from here on
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count();
  metrics_.CountFrames(record.module, r.frames);
  metrics_.CountMeasurement(record.module, record.status, seconds);
  const nlohmann::json announced = RecordJson(record);
  events_.Publish("result", announced.dump());
  if (mqtt_) mqtt_->Publish(ModuleTopic(config_, record.module, "result"), announced.dump());
  PublishStatus(module);
  return record;
}

void Station::PublishStatus(StationModule& module) {
  const nlohmann::json status = {{"module", module.config().name}, {"state", module.state()}, {"time", IsoTime(NowMs())}};
  events_.Publish("status", status.dump());
  if (mqtt_) mqtt_->Publish(ModuleTopic(config_, module.config().name, "status"), status.dump(), true);
}

nlohmann::json Station::RecordJson(const ResultRecord& r) const {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& m : modules_) {
    if (m->config().name != r.module) continue;
    for (const std::string& name : m->value_names()) {
      if (r.result.contains(name) && r.result[name].is_number()) values[name] = r.result[name];
    }
  }
  nlohmann::json out = {{"id", r.id},
                        {"module", r.module},
                        {"time", IsoTime(r.time_ms)},
                        {"time_ms", r.time_ms},
                        {"status", r.status},
                        {"verdict", r.verdict},
                        {"values", values},
                        {"frame_name", r.frame_name},
                        {"frame_kept", !r.frame_file.empty()},
                        {"sensor_hash", r.sensor_hash},
                        {"software_version", r.software_version},
                        {"overlay", OverlayFile(r).empty() ? nlohmann::json() : nlohmann::json("/api/results/" + std::to_string(r.id) + "/overlay.png")},
                        {"result", r.result}};
  return out;
}

nlohmann::json Station::ModulesJson() {
  nlohmann::json modules = nlohmann::json::array();
  for (auto& m : modules_) {
    const ModuleConfig& c = m->config();
    nlohmann::json tolerances = nlohmann::json::object(), capability = nlohmann::json::object();
    const std::vector<ResultRecord> recent = store_->Query({c.name, 0, 0, config_.capability_window});
    for (const ToleranceBand& band : m->tolerances()) {
      tolerances[band.value] = {{"nominal", band.nominal}, {"tolerance", band.tolerance}};
      std::vector<double> values;
      for (const ResultRecord& r : recent) {
        if (r.status == "ok" && r.result.contains(band.value) && r.result[band.value].is_number()) values.push_back(r.result[band.value]);
      }
      const Capability cap = ComputeCapability(values, band.nominal, band.tolerance);
      capability[band.value] = {{"count", cap.count}, {"mean", cap.mean}, {"sd", cap.sd},
                                {"cp", cap.cp ? nlohmann::json(*cap.cp) : nlohmann::json()},
                                {"cpk", cap.cpk ? nlohmann::json(*cap.cpk) : nlohmann::json()}};
    }
    const Sensor& s = m->sensor();
    nlohmann::json entry = {
        {"name", c.name},
        {"measure", ToString(c.kind)},
        {"trigger", ToString(c.trigger)},
        {"combine", c.combine},
        {"source", c.source},
        {"state", m->state()},
        {"values", m->value_names()},
        {"tolerances", tolerances},
        {"capability", capability},
        {"capability_window", config_.capability_window},
        {"sensor", {{"file", c.sensor}, {"hash", m->sensor_hash()}, {"calibrated", m->calibration_date()},
                    {"image_width", s.camera().width()}, {"image_height", s.camera().height()}, {"laser_lines", s.plane_count()}}},
        {"last_result", recent.empty() ? nlohmann::json() : RecordJson(recent.front())}};
    modules.push_back(entry);
  }
  return modules;
}

std::filesystem::path Station::OverlayFile(const ResultRecord& record) const {
  const auto keeper = overlays_.find(record.module);
  if (keeper == overlays_.end() || record.overlay_file.empty()) return {};
  return keeper->second->Find(record.overlay_file);
}

std::filesystem::path Station::FrameFile(const ResultRecord& record) const { return frames_->Find(record.frame_file); }

}  // namespace monosl::station
