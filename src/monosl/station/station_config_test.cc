#include "monosl/station/station_config.h"

#include <gtest/gtest.h>

#include "monosl/testing/error_message.h"

namespace monosl::station {
namespace {

using testing::ErrorMessageOf;

constexpr const char* kConfig = R"(
station: line3
port: 9000
data: store
db: results.sqlite
mqtt: broker:1883
keep_frames_mb: 20
modules:
  - name: door-left
    measure: gapflush
    sensor: sensors/door.yaml
    source: dir:frames?watch=1
    trigger: range
    combine: 5
    tolerances:
      gap_mm: {nominal: 4.0, tolerance: 0.2}
      flush_mm: {nominal: 0.0, tolerance: 0.3}
  - name: roof
    measure: surface
    source: sim:plane?frames=3
)";

TEST(StationConfig, ReadsModulesAndResolvesPathsAgainstItsFolder) {
  const StationConfig c = ParseStationConfig(kConfig, "station.yaml", "/etc/monosl");
  EXPECT_EQ(c.name, "line3");
  EXPECT_EQ(c.port, 9000);
  EXPECT_EQ(c.listen, "127.0.0.1");
  EXPECT_EQ(c.data_dir, "/etc/monosl/store");
  EXPECT_EQ(c.db, "/etc/monosl/results.sqlite");
  EXPECT_EQ(c.mqtt, "broker:1883");
  EXPECT_DOUBLE_EQ(c.keep_frames_mb, 20);
  ASSERT_EQ(c.modules.size(), 2u);
  const ModuleConfig& door = c.modules[0];
  EXPECT_EQ(door.kind, MeasurementKind::kGapFlush);
  EXPECT_EQ(door.sensor, "/etc/monosl/sensors/door.yaml");
  EXPECT_EQ(door.source, "dir:/etc/monosl/frames?watch=1");
  EXPECT_EQ(door.trigger, Trigger::kRange);
  EXPECT_EQ(door.combine, 5);
  ASSERT_EQ(door.tolerances.size(), 2u);
  EXPECT_EQ(c.modules[1].sensor, "thesis");  // a built-in sensor stays a name
  EXPECT_EQ(c.modules[1].trigger, Trigger::kRequest);
}

TEST(StationConfig, KeepsAPostgresUriAsItIs) {
  const std::string text = "db: postgresql://gauge@db.plant/results\nmodules:\n  - {name: a, measure: surface, source: 'sim:plane'}\n";
  EXPECT_EQ(ParseStationConfig(text, "s.yaml", "/x").db, "postgresql://gauge@db.plant/results");
}

TEST(StationConfig, TheDemoIsThreeSimulatedModules) {
  const StationConfig c = DemoStationConfig();
  CheckStationConfig(c, "demo");
  ASSERT_EQ(c.modules.size(), 3u);
  EXPECT_EQ(c.modules[0].kind, MeasurementKind::kGapFlush);
  EXPECT_EQ(c.modules[1].kind, MeasurementKind::kSurface);
  EXPECT_EQ(c.modules[2].kind, MeasurementKind::kSlip);
  for (const ModuleConfig& m : c.modules) EXPECT_EQ(m.source.rfind("sim:", 0), 0u) << m.source;
}

struct BadConfig {
  const char* text;
  const char* message;
};

TEST(StationConfig, NamesWhatIsWrong) {
  const BadConfig cases[] = {
      {"modules: []\n", "has no modules"},
      {"modules:\n  - {name: a, measure: gapflush}\n", "missing 'source'"},
      {"modules:\n  - {name: a, source: 'sim:plane'}\n", "missing 'measure'"},
      {"modules:\n  - {name: a, measure: height, source: 'sim:plane'}\n", "must be gapflush, surface or slip, got 'height'"},
      {"modules:\n  - {name: A B, measure: surface, source: 'sim:plane'}\n", "name must be 1…32 of a-z"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane', colour: red}\n",
       "station.yaml: modules[0]: unknown key 'colour' (see docs/station.md)"},
      {"stations: x\nmodules:\n  - {name: a, measure: surface, source: 'sim:plane'}\n", "station.yaml: unknown key 'stations' (see docs/station.md)"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane', trigger: always}\n",
       "station.yaml: modules[0].trigger: trigger must be request, continuous or range, got 'always'"},
      {"modules:\n  - {name: a, measure: gapflush, source: 'sim:gapflush', reference: up}\n",
       "station.yaml: modules[0].reference: reference side must be left or right, got 'up'"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane'}\n  - {name: a, measure: surface, source: 'sim:plane'}\n",
       "'a' is used twice"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane', combine: 0}\n", "combine must be 1…100, got 0"},
      {"modules:\n  - {name: a, measure: slip, source: 'sim:slip_sequence', combine: 3}\n", "1 for slip"},
      {"modules:\n  - {name: a, measure: gapflush, source: 'dir:f?watch=1'}\n", "continuous or range for a watched folder"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane', tolerances: {angle_deg: {nominal: 30}}}\n",
       "needs nominal and tolerance"},
      {"modules:\n  - {name: a, measure: surface, source: 'sim:plane', tolerances: {angle_deg: {nominal: 30, tolerance: -1}}}\n",
       "tolerance must be 0…1e+06, got -1"},
      {"port: 70000\nmodules:\n  - {name: a, measure: surface, source: 'sim:plane'}\n", "port must be 0…65535, got 70000"},
      {"modules: {name: a}\n", "needs 'modules', a list"},
      {"[1, 2]\n", "must be a map"},
  };
  for (const BadConfig& c : cases) {
    const std::string message = ErrorMessageOf([&] { ParseStationConfig(c.text, "station.yaml", ""); });
    EXPECT_NE(message.find(c.message), std::string::npos) << c.text << " gave: " << message;
    EXPECT_EQ(message.rfind("station.yaml", 0), 0u) << message;
  }
}

TEST(StationConfig, ReadsToleranceBandsOfARequest) {
  const std::vector<ToleranceBand> bands = ParseTolerances({{"gap_mm", {{"nominal", 4}, {"tolerance", 0.1}}}}, "tolerances");
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_EQ(bands[0].value, "gap_mm");
  EXPECT_DOUBLE_EQ(bands[0].tolerance, 0.1);
  EXPECT_NE(ErrorMessageOf([] { ParseTolerances(nlohmann::json::array(), "tolerances"); }).find("must map each value"), std::string::npos);
}

// JSON or YAML is told by the content, not by the file's name.
TEST(StationConfig, JsonAndYamlTextReadTheSame) {
  const std::string yaml = "station: line-3\nport: 9000\nmodules:\n  - {name: door, measure: gapflush, source: 'sim:gapflush', reference: right}\n";
  const std::string json =
      R"({"station": "line-3", "port": 9000, "modules": [{"name": "door", "measure": "gapflush", "source": "sim:gapflush", "reference": "right"}]})";
  for (const auto& [text, where] : {std::pair{yaml, "a.json"}, {json, "b.yaml"}, {json, "c.json"}}) {
    const StationConfig c = ParseStationConfig(text, where, "");
    EXPECT_EQ(c.name, "line-3") << where;
    EXPECT_EQ(c.port, 9000) << where;
    ASSERT_EQ(c.modules.size(), 1u) << where;
    EXPECT_EQ(c.modules[0].kind, MeasurementKind::kGapFlush) << where;
    EXPECT_EQ(c.modules[0].reference, gapflush::ReferenceSide::kRight) << where;
  }
}

}  // namespace
}  // namespace monosl::station
