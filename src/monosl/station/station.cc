#include "monosl/station/station.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <iostream>

#include "monosl/core/version.h"
#include "monosl/station/capability.h"
#include "monosl/station/inspections.h"
#include "monosl/station/iso_time.h"

namespace monosl::station {
namespace {

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

constexpr const char* kOffline = R"({"state":"offline"})";

std::string ModuleTopic(const StationConfig& c, const std::string& module, const std::string& leaf) {
  return "monosl/" + c.name + "/" + module + "/" + leaf;
}

}  // namespace

gapflush::Verdict JudgeResult(const nlohmann::json& result, const std::vector<ToleranceBand>& bands) {
  using gapflush::Verdict;
  if (bands.empty() || result.value("status", "") != "ok") return Verdict::kNone;
  for (const ToleranceBand& band : bands) {
    const auto it = result.find(band.value);
    if (it == result.end() || !it->is_number()) return Verdict::kFail;  // an ok result without the value cannot pass
    if (!(std::abs(it->get<double>() - band.nominal) <= band.tolerance)) return Verdict::kFail;
  }
  return Verdict::kPass;
}

Station::Station(StationConfig config) : config_(std::move(config)) {
  CheckStationConfig(config_, "the station configuration");
  const std::filesystem::path data(config_.data_dir);
  data_lock_ = std::make_unique<DataFolderLock>(data);
  store_ = OpenResultsStore(config_.db.empty() ? (data / "results.sqlite").string() : config_.db, config_.name);
  frames_ = std::make_unique<FrameKeeper>(data / "frames", SIZE_MAX, static_cast<uint64_t>(config_.keep_frames_mb * 1e6));
  for (const ModuleConfig& m : config_.modules) {
    modules_.push_back(std::make_unique<StationModule>(m));
    overlays_[m.name] = std::make_unique<FrameKeeper>(data / "overlays" / m.name, static_cast<size_t>(config_.keep_overlays), UINT64_MAX);
    RestoreTolerances(*modules_.back());
  }
  if (!config_.mqtt.empty()) {
    mqtt_ = std::make_unique<sinks::MqttPublisher>(config_.mqtt, "monosl-" + config_.name + "-" + std::to_string(NowMs()),
                                                   "monosl/" + config_.name + "/status", kOffline);
    mqtt_->Publish("monosl/" + config_.name + "/status", R"({"state":"online"})", true);  // again on every connection
  }
  for (auto& m : modules_) {
    StationModule* module = m.get();
    module->OnStateChange([this, module] { PublishStatus(*module); });
    PublishStatus(*module);
  }
  inspections_ = std::make_unique<Inspections>(*this);
}

Station::DataFolderLock::DataFolderLock(const std::filesystem::path& data) {
  std::error_code ec;
  std::filesystem::create_directories(data, ec);
  const std::string lock_file = (data / "station.lock").string();
  fd_ = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(lock_file + ": cannot open the data folder's lock: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw Error("the data folder " + data.string() + " is used by another running station; give each station its own --data folder");
  }
}

Station::DataFolderLock::~DataFolderLock() { ::close(fd_); }

// Tolerances set while running outlive a restart, unless the configuration's
// own tolerances for the module were edited since: then the file wins.
void Station::RestoreTolerances(StationModule& module) {
  const std::optional<StoredTolerances> stored = store_->LoadTolerances(module.config().name);
  if (!stored || stored->configured != TolerancesJson(ConfiguredTolerances(module.config().name))) return;
  try {
    module.SetTolerances(ParseTolerances(stored->bands, "the stored tolerances of " + module.config().name));
  } catch (const Error& e) {
    std::cerr << "monosl serve: " << e.what() << "; using the configuration's\n";
  }
}

const std::vector<ToleranceBand>& Station::ConfiguredTolerances(const std::string& module) const {
  for (const ModuleConfig& m : config_.modules) {
    if (m.name == module) return m.tolerances;
  }
  throw Error("no module named '" + module + "'");
}

void Station::SetTolerances(const std::string& name, std::vector<ToleranceBand> bands) {
  StationModule* module = FindModule(name);
  if (!module) throw RequestError(404, "no module named '" + name + "'");
  try {
    CheckTolerances(bands, module->value_names(), "tolerances");
  } catch (const Error& e) {
    throw RequestError(400, e.what());
  }
  try {
    store_->SaveTolerances(name, {TolerancesJson(bands), TolerancesJson(ConfiguredTolerances(name)), NowMs()});
  } catch (const Error& e) {
    metrics_.CountStoreError(name);
    throw RequestError(503, std::string("the tolerances were not changed: ") + e.what());
  }
  module->SetTolerances(std::move(bands));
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
  // A goodbye: the retained status says offline (the broker's will is only for a station that vanished).
  if (mqtt_) mqtt_->Close(kOffline, std::chrono::seconds(5));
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
      throw RequestError(503, e.what());
    }
  } else {
    try {
      result = module->MeasureImage(upload, "upload:" + upload_name);
    } catch (const Error& e) {
      module->SetState(ModuleState::kIdle);
      throw RequestError(422, "module " + name + ": " + e.what());
    }
  }
  try {
    return Record(*module, std::move(result));
  } catch (const Error& e) {
    throw RequestError(503, e.what());
  }
}

void Station::RunContinuously(StationModule* module) {
  const auto interval = std::chrono::duration<double>(module->config().interval_s);
  const std::string& name = module->config().name;
  while (!stopping_) {
    const auto started = std::chrono::steady_clock::now();
    std::optional<ModuleResult> result;
    try {
      result = module->Step();
    } catch (const Error& e) {
      metrics_.CountSourceError(name);
      if (module->state() == ModuleState::kMeasuring) module->SetState(ModuleState::kIdle);  // a frame it could not measure
      std::cerr << "monosl serve: " << e.what() << "; trying again in 2 s\n";
      PauseUnlessStopping(std::chrono::seconds(2));
    }
    if (result) {
      try {
        Record(*module, std::move(*result));
      } catch (const Error& e) {  // counted as a store error by Record
        std::cerr << "monosl serve: " << e.what() << "; the result is lost, trying again in 2 s\n";
        PauseUnlessStopping(std::chrono::seconds(2));
      }
    }
    while (!stopping_ && std::chrono::steady_clock::now() - started < interval) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void Station::PauseUnlessStopping(std::chrono::milliseconds how_long) {
  const auto until = std::chrono::steady_clock::now() + how_long;
  while (!stopping_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

ResultRecord Station::NewRecord(StationModule& module, ModuleResult& r, const std::vector<ToleranceBand>& bands) {
  ResultRecord record;
  record.station = config_.name;
  record.module = module.config().name;
  record.time_ms = NowMs();
  record.result = std::move(r.measurement.result);
  record.status = record.result.value("status", "unknown");
  record.tolerances = TolerancesJson(bands);  // the ones that judged it, stored with it
  record.values = ValuesOf(module, record.result);
  record.sensor_hash = module.sensor_hash();
  record.software_version = kVersion;
  record.frame_name = r.frame_name;
  const std::string image_name = record.module + "-" + std::to_string(record.time_ms) + "-" + std::to_string(images_kept_++);
  if (config_.keep_frames_mb > 0 && !r.last_frame.image.empty() && frames_->Keep(image_name + ".png", r.last_frame.image)) {
    record.frame_file = image_name + ".png";
  }
  // Written before the record is stored: whoever can read the record can fetch its overlay.
  if (!r.measurement.overlay.empty() && overlays_.at(record.module)->Keep(image_name + kOverlayExtension, ShrinkForPage(r.measurement.overlay))) {
    record.overlay_file = image_name + kOverlayExtension;
  }
  return record;
}

void Station::AnnounceResult(StationModule& module, const ResultRecord& record, const ModuleResult& r) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count();
  metrics_.CountFrames(record.module, r.frames);
  metrics_.CountMeasurement(record.module, record.status, seconds);
  const nlohmann::json announced = RecordJson(record);
  events_.Publish("result", announced.dump());
  if (mqtt_) mqtt_->Publish(ModuleTopic(config_, record.module, "result"), announced.dump());
  module.SetState(ModuleState::kIdle);
}

ResultRecord Station::Record(StationModule& module, ModuleResult&& r) {
  const std::vector<ToleranceBand> bands = module.tolerances();
  ResultRecord record = NewRecord(module, r, bands);
  record.verdict = JudgeResult(record.result, bands);
  try {
    record.id = store_->Insert(record);  // the result is safe from here on
  } catch (const Error&) {
    metrics_.CountStoreError(record.module);
    module.SetState(ModuleState::kIdle);
    throw;
  }
  AnnounceResult(module, record, r);
  return record;
}

FeatureEntry Station::RecordFeature(StationModule& module, ModuleResult&& r, const std::vector<ToleranceBand>& bands, FeatureEntry entry,
                                    int64_t completed_ms) {
  // Judged against the feature's tolerances, as the module's own results are against the module's.
  ResultRecord record = NewRecord(module, r, bands);
  record.verdict = JudgeResult(record.result, bands);
  entry.kind = "measured";
  entry.status = record.status;
  entry.verdict = record.verdict;
  entry.values = record.values;
  entry.reason = record.status == "ok" ? "" : record.result.value("reason", "");
  entry.time_ms = record.time_ms;
  try {
    entry = store_->RecordFeature(&record, entry, completed_ms);  // the measurement is safe from here on
  } catch (const Error&) {
    metrics_.CountStoreError(record.module);
    module.SetState(ModuleState::kIdle);
    throw;
  }
  record.id = entry.result_id;
  AnnounceResult(module, record, r);
  return entry;
}

void Station::Announce(const std::string& type, const nlohmann::json& data) {
  events_.Publish(type, data.dump());
  if (mqtt_) mqtt_->Publish("monosl/" + config_.name + "/" + type, data.dump());
}

nlohmann::json Station::ValuesOf(const StationModule& module, const nlohmann::json& result) const {
  nlohmann::json values = nlohmann::json::object();
  for (const std::string& name : module.value_names()) {
    if (result.contains(name) && result[name].is_number()) values[name] = result[name];
  }
  return values;
}

void Station::PublishStatus(StationModule& module) {
  const nlohmann::json status = {{"module", module.config().name}, {"state", module.state_text()}, {"time", IsoTime(NowMs())}};
  events_.Publish("status", status.dump());
  if (mqtt_) mqtt_->Publish(ModuleTopic(config_, module.config().name, "status"), status.dump(), true);
}

void Station::CompleteValues(ResultRecord* r) const {
  if (!r->values.is_null()) return;
  for (const auto& m : modules_) {
    if (m->config().name == r->module) r->values = ValuesOf(*m, r->result);
  }
}

nlohmann::json Station::RecordJson(const ResultRecord& r) const {
  nlohmann::json out = StoredResultJson(r);
  if (r.values.is_null()) {  // stored before the values were kept with it
    for (const auto& m : modules_) {
      if (m->config().name == r.module) out["values"] = ValuesOf(*m, r.result);
    }
  }
  out["id"] = r.id;
  const std::filesystem::path overlay = OverlayFile(r);
  out["overlay"] = overlay.empty() ? nlohmann::json()
                                   : nlohmann::json("/api/results/" + std::to_string(r.id) + "/overlay" + overlay.extension().string());
  return out;
}

nlohmann::json Station::ModulesJson() {
  nlohmann::json modules = nlohmann::json::array();
  for (auto& m : modules_) {
    const ModuleConfig& c = m->config();
    nlohmann::json tolerances = nlohmann::json::object(), capability = nlohmann::json::object();
    ResultQuery window;
    window.module = c.name;
    window.limit = config_.capability_window;
    const std::vector<ResultRecord> recent = store_->Query(window);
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
        {"state", m->state_text()},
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
