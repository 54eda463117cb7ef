#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/gapflush/gapflush_types.h"

namespace monosl::station {

// What a module measures.
enum class MeasurementKind { kGapFlush, kSurface, kSlip };

// When a module measures: only when asked (POST …/measure), all the time, or
// all the time but recording only frames with the target in the working range.
enum class Trigger { kRequest, kContinuous, kRange };

// A value of the result judged against nominal ± tolerance.
struct ToleranceBand {
  std::string value;  // a key of the result: gap_mm, flush_mm, angle_deg, distance_mm, slip_mm …
  double nominal = 0.0;
  double tolerance = 0.0;  // pass when |value − nominal| ≤ tolerance
};

struct ModuleConfig {
  std::string name;              // [a-z0-9_-], 1…32 characters: it is part of URLs and MQTT topics
  MeasurementKind kind = MeasurementKind::kGapFlush;
  std::string sensor = "thesis";  // a sensor file (relative to the configuration file) or a built-in sensor
  std::string source;            // a frame-source URI (docs/formats.md "Frame sources")
  Trigger trigger = Trigger::kRequest;
  int combine = 1;               // frames combined into one result, 1…100 (gap & flush, surface)
  double interval_s = 0.0;       // continuous and range: at least this long between frames, 0…3600 s
  std::vector<ToleranceBand> tolerances;
  gapflush::ReferenceSide reference = gapflush::ReferenceSide::kLeft;  // gap & flush: the reference panel
  double edge_radius_mm = 0.0;     // gap & flush: 0 for sharp edges
  double slip_threshold_mm = 0.5;  // slip: an increment above this is an event
};

struct StationConfig {
  std::string name = "station";  // [a-z0-9_-]: part of MQTT topics
  std::vector<ModuleConfig> modules;
  std::string listen = "127.0.0.1";
  int port = 8080;                // 0: any free port
  std::string data_dir = "monosl-data";  // the store (SQLite), overlays and kept frames
  std::string db;                 // empty: <data_dir>/results.sqlite; a path, or postgresql://…
  std::string mqtt;               // host:port, empty for none
  std::string token_file;         // required when listening beyond localhost
  double keep_frames_mb = 0.0;    // frames kept beside their results, oldest removed beyond this; 0 keeps none
  int keep_overlays = 500;        // overlay images kept (the newest), 0…100000
  int capability_window = 50;     // results Cp/Cpk are computed over, 2…10000
  double max_upload_mb = 64;       // larger requests are refused (413), 0.1…1024 MB
  // Inspection plans loaded at start: files (relative paths resolved against
  // the configuration's folder), or "builtin:demo-door" (the demonstration's).
  std::vector<std::string> plans;
};

// Reads a station configuration (YAML or JSON, docs/station.md); paths in it
// are relative to its folder. Throws monosl::Error naming the file, the key
// and what is wrong.
StationConfig LoadStationConfig(const std::string& path);
StationConfig ParseStationConfig(const std::string& text, const std::string& where, const std::string& folder);

// The demonstration station: a gap & flush, a surface and a slip module,
// each on the virtual sensor.
StationConfig DemoStationConfig();

// Throws monosl::Error for a configuration that cannot run (names, ranges,
// a watched folder with trigger request, combine with slip …).
void CheckStationConfig(const StationConfig& config, const std::string& where);

// {value: {nominal, tolerance}, …} as bands; throws monosl::Error naming `where`.
std::vector<ToleranceBand> ParseTolerances(const nlohmann::json& value, const std::string& where);
// The bands as {value: {nominal, tolerance}, …}, the form ParseTolerances reads.
nlohmann::json TolerancesJson(const std::vector<ToleranceBand>& bands);

// "gapflush", "surface", "slip"; "request", "continuous", "range". FromString
// throws monosl::Error("module kind must be gapflush, surface or slip, got 'x'").
const char* ToString(MeasurementKind kind);
MeasurementKind MeasurementKindFromString(const std::string& name);
const char* ToString(Trigger trigger);
Trigger TriggerFromString(const std::string& name);

}  // namespace monosl::station
