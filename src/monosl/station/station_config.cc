#include "monosl/station/station_config.h"

#include <cmath>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/structured_text.h"
#include "monosl/station/config_section.h"

namespace monosl::station {
namespace {

using nlohmann::json;

using Section = ConfigSection;

constexpr std::initializer_list<EnumName<MeasurementKind>> kKindNames = {
    {MeasurementKind::kGapFlush, "gapflush"}, {MeasurementKind::kSurface, "surface"}, {MeasurementKind::kSlip, "slip"}};
constexpr std::initializer_list<EnumName<Trigger>> kTriggerNames = {
    {Trigger::kRequest, "request"}, {Trigger::kContinuous, "continuous"}, {Trigger::kRange, "range"}};

// A path in the file is relative to the file's folder; a built-in sensor's name stays a name.
std::string Resolve(const std::string& path, const std::string& folder) {
  if (path.empty() || folder.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(folder) / path).lexically_normal().string();
}

ModuleConfig ReadModule(const json& value, const std::string& where, const std::string& folder) {
  const Section s(value, where, {"name", "measure", "sensor", "source", "trigger", "combine", "interval_s", "tolerances", "reference",
                                 "edge_radius_mm", "slip_threshold_mm"});
  ModuleConfig m;
  m.name = s.Text("name", "");
  if (!s.Has("measure")) throw Error(where + ": missing 'measure' (gapflush, surface or slip)");
  m.kind = s.Named("measure", MeasurementKind::kGapFlush, MeasurementKindFromString);
  m.sensor = s.Text("sensor", m.kind == MeasurementKind::kSlip ? "slip" : "thesis");
  if (!IsBuiltinSensor(m.sensor)) m.sensor = Resolve(m.sensor, folder);
  if (!s.Has("source")) throw Error(where + ": missing 'source' (a frame-source URI, e.g. dir:frames?watch=1)");
  m.source = s.Text("source", "");
  // A folder in the URI is relative to the configuration file too.
  if (m.source.rfind("dir:", 0) == 0) m.source = "dir:" + Resolve(m.source.substr(4), folder);
  m.trigger = s.Named("trigger", Trigger::kRequest, TriggerFromString);
  m.combine = s.Integer("combine", 1);
  m.interval_s = s.Number("interval_s", 0);
  if (s.Has("tolerances")) m.tolerances = ParseTolerances(s.Raw("tolerances"), s.Where("tolerances"));
  m.reference = s.Named("reference", m.reference, gapflush::ReferenceSideFromString);
  m.edge_radius_mm = s.Number("edge_radius_mm", 0);
  m.slip_threshold_mm = s.Number("slip_threshold_mm", m.slip_threshold_mm);
  return m;
}

void CheckModule(const ModuleConfig& m, const std::string& where) {
  if (!IsPlainName(m.name)) throw Error(where + ".name must be 1…32 of a-z, 0-9, _ and -, got '" + m.name + "'");
  const OptionCheck check(where);
  check.Range("combine", m.combine, 1, 100);
  check.Range("interval_s", m.interval_s, 0, 3600, "s");
  check.Range("edge_radius_mm", m.edge_radius_mm, 0, 50, "mm");
  check.Range("slip_threshold_mm", m.slip_threshold_mm, 0.001, 100, "mm");
  check.Rule(m.kind != MeasurementKind::kSlip || m.combine == 1, "combine", m.combine,
             "1 for slip (each frame is a reading of its own)");
  check.Rule(m.kind != MeasurementKind::kSlip || m.trigger != Trigger::kRange, "trigger",
             "request or continuous for slip (there is no working range to enter)");
  check.Rule(m.source.find("watch=1") == std::string::npos || m.trigger != Trigger::kRequest, "trigger",
             "continuous or range for a watched folder (it delivers frames as they come, not when asked)");
}

}  // namespace

std::vector<ToleranceBand> ParseTolerances(const nlohmann::json& value, const std::string& where) {
  if (!value.is_object()) throw Error(where + " must map each value to {nominal, tolerance}");
  std::vector<ToleranceBand> bands;
  for (const auto& [key, band] : value.items()) {
    const Section s(band, where + "." + key, {"nominal", "tolerance"});
    if (!s.Has("nominal") || !s.Has("tolerance")) throw Error(where + "." + key + " needs nominal and tolerance");
    bands.push_back({key, s.Number("nominal", 0), s.Number("tolerance", 0)});
    const OptionCheck check(where + "." + key);
    check.Range("nominal", bands.back().nominal, -1e6, 1e6);
    check.Range("tolerance", bands.back().tolerance, 0, 1e6);
  }
  return bands;
}

nlohmann::json TolerancesJson(const std::vector<ToleranceBand>& bands) {
  nlohmann::json out = nlohmann::json::object();
  for (const ToleranceBand& band : bands) out[band.value] = {{"nominal", band.nominal}, {"tolerance", band.tolerance}};
  return out;
}

void CheckStationConfig(const StationConfig& c, const std::string& where) {
  if (!IsPlainName(c.name)) throw Error(where + ": station must be 1…32 of a-z, 0-9, _ and -, got '" + c.name + "'");
  if (c.modules.empty()) throw Error(where + ": has no modules (a list under 'modules:')");
  std::set<std::string> names;
  for (size_t i = 0; i < c.modules.size(); ++i) {
    CheckModule(c.modules[i], where + ": modules[" + std::to_string(i) + "]");
    if (!names.insert(c.modules[i].name).second) throw Error(where + ": module name '" + c.modules[i].name + "' is used twice");
  }
  const OptionCheck check(where);
  check.Range("port", c.port, 0, 65535);
  check.Range("keep_frames_mb", c.keep_frames_mb, 0, 1e6, "MB");
  check.Range("keep_overlays", c.keep_overlays, 0, 100000);
  check.Range("capability_window", c.capability_window, 2, 10000);
  check.Range("max_upload_mb", c.max_upload_mb, 0.1, 1024, "MB");
  check.Rule(!c.listen.empty(), "listen", "an address, e.g. 127.0.0.1 or 0.0.0.0");
}

StationConfig ParseStationConfig(const std::string& text, const std::string& where, const std::string& folder) {
  const json root = ParseStructuredText(text, where);
  const Section s(root, where, {"station", "listen", "port", "data", "db", "mqtt", "token_file", "keep_frames_mb", "keep_overlays",
                                "capability_window", "max_upload_mb", "modules", "plans"});
  StationConfig c;
  c.name = s.Text("station", c.name);
  c.listen = s.Text("listen", c.listen);
  c.port = s.Integer("port", c.port);
  c.data_dir = Resolve(s.Text("data", c.data_dir), folder);
  c.db = s.Text("db", "");
  if (!c.db.empty() && c.db.rfind("postgresql://", 0) != 0 && c.db.rfind("postgres://", 0) != 0) c.db = Resolve(c.db, folder);
  c.mqtt = s.Text("mqtt", "");
  c.token_file = Resolve(s.Text("token_file", ""), folder);
  c.keep_frames_mb = s.Number("keep_frames_mb", c.keep_frames_mb);
  c.keep_overlays = s.Integer("keep_overlays", c.keep_overlays);
  c.capability_window = s.Integer("capability_window", c.capability_window);
  c.max_upload_mb = s.Number("max_upload_mb", c.max_upload_mb);
  if (s.Has("plans")) {
    if (!s.Raw("plans").is_array()) throw Error(where + ": plans must be a list of plan files");
    for (size_t i = 0; i < s.Raw("plans").size(); ++i) {
      const json& plan = s.Raw("plans")[i];
      if (!plan.is_string()) throw Error(where + ": plans[" + std::to_string(i) + "] must be the path of a plan file");
      const std::string path = plan.get<std::string>();
      c.plans.push_back(path.rfind("builtin:", 0) == 0 ? path : Resolve(path, folder));
    }
  }
  if (!s.Has("modules") || !s.Raw("modules").is_array()) throw Error(where + ": needs 'modules', a list of modules");
  const json& modules = s.Raw("modules");
  for (size_t i = 0; i < modules.size(); ++i) {
    c.modules.push_back(ReadModule(modules[i], where + ": modules[" + std::to_string(i) + "]", folder));
  }
  CheckStationConfig(c, where);
  return c;
}

StationConfig LoadStationConfig(const std::string& path) {
  const std::string text = ReadStructuredFileText(path, "station configuration");
  const std::filesystem::path p(path);
  return ParseStationConfig(text, p.filename().string(), p.parent_path().string());
}

StationConfig DemoStationConfig() {
  StationConfig c;
  c.name = "demo";
  ModuleConfig door;
  door.name = "door";
  door.kind = MeasurementKind::kGapFlush;
  door.source = "sim:gapflush?gap=4.1&flush=0.3&frames=40&sweep=8";
  door.tolerances = {{"gap_mm", 4.0, 0.2}, {"flush_mm", 0.3, 0.15}};
  ModuleConfig panel;
  panel.name = "panel";
  panel.kind = MeasurementKind::kSurface;
  panel.source = "sim:plane?frames=20";
  panel.tolerances = {{"angle_deg", 30.0, 0.5}};
  ModuleConfig gripper;
  gripper.name = "gripper";
  gripper.kind = MeasurementKind::kSlip;
  gripper.sensor = "slip";
  gripper.source = "sim:slip_sequence?sensor=slip";
  gripper.trigger = Trigger::kContinuous;
  gripper.interval_s = 1.0;
  // Judged as a gripper is: a step beyond the slip threshold in one frame is a
  // slip event. The scene slips by 0.6 mm and 1 mm at its frames 20 and 40
  // (and by less at 10 and 30): two red results in sixty.
  gripper.tolerances = {{"increment_mm", 0.0, 0.5}};
  c.modules = {door, panel, gripper};
  c.plans = {"builtin:demo-door"};
  return c;
}

const char* ToString(MeasurementKind kind) { return NameOf(kKindNames, kind); }
MeasurementKind MeasurementKindFromString(const std::string& name) { return ValueNamed(kKindNames, "module kind", name); }
const char* ToString(Trigger trigger) { return NameOf(kTriggerNames, trigger); }
Trigger TriggerFromString(const std::string& name) { return ValueNamed(kTriggerNames, "trigger", name); }

}  // namespace monosl::station
