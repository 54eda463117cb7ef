#include "monosl/station/station.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_file.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/station/station_config.h"
#include "monosl/testing/error_message.h"
#include "monosl/testing/rendered_scene.h"
#include "monosl/testing/temporary_folder.h"

namespace monosl::station {
namespace {

// A station of small simulated modules in a temporary folder.
class StationTest : public ::testing::Test {
 protected:
  void SetUp() override { SaveSensor(testing::SmallTestSensor(), sensor_path_); }

  ModuleConfig Door(const std::string& source_settings = "gap=4.1&flush=0.3&frames=4&sweep=2") const {
    ModuleConfig door;
    door.name = "door";
    door.kind = MeasurementKind::kGapFlush;
    door.sensor = sensor_path_;
    door.source = "sim:gapflush?sensor=" + sensor_path_ + "&" + source_settings;
    door.tolerances = {{"gap_mm", 4.0, 0.2}, {"flush_mm", 0.3, 0.1}};
    return door;
  }
  StationConfig Config(std::vector<ModuleConfig> modules) const {
    StationConfig c;
    c.name = "test";
    c.data_dir = (folder_ / "data").string();
    c.modules = std::move(modules);
    return c;
  }
  cv::Mat Joint(double gap) const {
    return testing::RenderScene(testing::SmallTestSensor(), "gapflush", {{"gap", std::to_string(gap)}}).frame.image;
  }

  testing::TemporaryFolder temporary_{"monosl-station"};
  std::filesystem::path folder_ = temporary_.path();
  std::string sensor_path_ = (folder_ / "small.yaml").string();
};

TEST_F(StationTest, MeasuresFromTheSourceJudgesAndStoresTheResult) {
  Station station(Config({Door()}));
  const ResultRecord r = station.Measure("door");
  EXPECT_EQ(r.status, "ok");
  EXPECT_NEAR(r.result["gap_mm"].get<double>(), 4.1, 0.05);
  EXPECT_NEAR(r.result["flush_mm"].get<double>(), 0.3, 0.05);
  EXPECT_EQ(r.verdict, gapflush::Verdict::kPass);
  EXPECT_EQ(r.frame_name, "sim:gapflush#0");
  EXPECT_EQ(r.sensor_hash.size(), 64u);
  const std::optional<ResultRecord> stored = station.store().Get(r.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->result, r.result);
  EXPECT_FALSE(station.OverlayFile(r).empty());
  const cv::Mat overlay = cv::imread(station.OverlayFile(r).string());
  EXPECT_EQ(overlay.cols, 648);
  uint64_t last = 0;
  const std::vector<Event> events = station.events().WaitAfter(&last, std::chrono::milliseconds(0));
  EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const Event& e) { return e.type == "result"; }));
  EXPECT_NE(station.metrics().Prometheus().find("monosl_measurements_total{module=\"door\",status=\"ok\"} 1"), std::string::npos);
}

TEST_F(StationTest, EachModuleKeepsItsOwnOverlaysAndNoLinkPointsAtOneThatIsGone) {
  ModuleConfig other = Door();
  other.name = "other";
  StationConfig config = Config({Door(), other});
  config.keep_overlays = 2;
  Station station(config);
  const ResultRecord first = station.Measure("door");
  for (int i = 0; i < 4; ++i) station.Measure("other");
  EXPECT_FALSE(station.OverlayFile(first).empty()) << "a busy module pushed out another module's overlay";
  EXPECT_TRUE(station.RecordJson(first)["overlay"].is_string());
  station.Measure("door");
  station.Measure("door");
  EXPECT_TRUE(station.OverlayFile(first).empty());
  EXPECT_TRUE(station.RecordJson(first)["overlay"].is_null()) << "the record links to an overlay that is gone";
}

TEST_F(StationTest, AChangedToleranceChangesTheVerdictOfTheNextResult) {
  Station station(Config({Door()}));
  station.FindModule("door")->SetTolerances({{"gap_mm", 3.0, 0.2}});
  EXPECT_EQ(station.Measure("door").verdict, gapflush::Verdict::kFail);
  EXPECT_NE(testing::ErrorMessageOf([&] { station.FindModule("door")->SetTolerances({{"angle_deg", 3.0, 0.2}}); })
                .find("not a value of this measurement (gap_mm, flush_mm)"),
            std::string::npos);
}

// Tolerances set while running are kept in the store: a restart keeps them,
// until the configuration's own tolerances for the module are edited.
TEST_F(StationTest, TolerancesSetWhileRunningSurviveARestartUntilTheFileChanges) {
  const StationConfig config = Config({Door()});
  {
    Station station(config);
    station.SetTolerances("door", {{"gap_mm", 2.0, 0.2}});
    station.SetTolerances("door", {{"gap_mm", 3.0, 0.2}});  // the newest change is the one kept
    EXPECT_THROW(station.SetTolerances("door", {{"angle_deg", 3.0, 0.2}}), RequestError);
  }
  {
    Station station(config);
    ASSERT_EQ(station.FindModule("door")->tolerances().size(), 1u);
    EXPECT_EQ(station.FindModule("door")->tolerances()[0].nominal, 3.0);
    const ResultRecord r = station.Measure("door");
    EXPECT_EQ(r.verdict, gapflush::Verdict::kFail);
    // The result records the tolerances that judged it.
    EXPECT_EQ(r.tolerances, (nlohmann::json{{"gap_mm", {{"nominal", 3.0}, {"tolerance", 0.2}}}}));
    EXPECT_EQ(station.store().Get(r.id)->tolerances, r.tolerances);
  }
  StationConfig edited = config;
  edited.modules[0].tolerances = {{"gap_mm", 4.1, 0.3}};
  Station station(edited);
  ASSERT_EQ(station.FindModule("door")->tolerances().size(), 1u);
  EXPECT_EQ(station.FindModule("door")->tolerances()[0].nominal, 4.1) << "the edited file lost to an older change";
}

// The store's result column holds the judged result, not the measurement's own JSON.
TEST_F(StationTest, TheStoredResultIsTheJudgedOne) {
  Station station(Config({Door()}));
  station.SetTolerances("door", {{"gap_mm", 3.0, 0.2}});
  const ResultRecord r = station.Measure("door");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((folder_ / "data" / "results.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* select = nullptr;
  sqlite3_prepare_v2(db, "SELECT result, verdict FROM results WHERE id = ?", -1, &select, nullptr);
  sqlite3_bind_int64(select, 1, r.id);
  ASSERT_EQ(sqlite3_step(select), SQLITE_ROW);
  const nlohmann::json stored = nlohmann::json::parse(reinterpret_cast<const char*>(sqlite3_column_text(select, 0)));
  const std::string verdict = reinterpret_cast<const char*>(sqlite3_column_text(select, 1));
  sqlite3_finalize(select);
  sqlite3_close(db);
  EXPECT_EQ(verdict, "fail");
  EXPECT_EQ(stored["verdict"].get<std::string>(), verdict) << "the row and its result disagree";
  EXPECT_EQ(stored["station"], "test");
  EXPECT_EQ(stored["module"], "door");
  EXPECT_EQ(stored["values"]["gap_mm"], r.result["gap_mm"]);
  EXPECT_EQ(stored["tolerances"]["gap_mm"]["nominal"], 3.0);
  EXPECT_EQ(stored["result"], r.result);  // the measurement's own JSON, inside
  const nlohmann::json api = station.RecordJson(r);
  for (const char* key : {"station", "module", "time", "status", "verdict", "values", "tolerances", "frame_name", "result"}) {
    EXPECT_EQ(api[key], stored[key]) << key;
  }
}

// The state says measuring from the first frame asked for until the result
// is stored, and every change is announced.
TEST_F(StationTest, TheStateIsMeasuringWhileAResultIsMadeAndEachChangeIsAnnounced) {
  Station station(Config({Door()}));
  std::vector<std::string> seen;
  uint64_t last = station.events().last_id();
  station.Measure("door");
  for (const Event& e : station.events().WaitAfter(&last, std::chrono::milliseconds(0))) {
    const nlohmann::json data = nlohmann::json::parse(e.data);
    seen.push_back(e.type == "status" ? data["state"].get<std::string>() : e.type);
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"measuring", "result", "idle"}));
  EXPECT_EQ(station.FindModule("door")->state(), ModuleState::kIdle);
}

TEST_F(StationTest, OneDataFolderServesOneStation) {
  Station first(Config({Door()}));
  EXPECT_NE(testing::ErrorMessageOf([&] { Station second(Config({Door()})); }).find("is used by another running station"),
            std::string::npos);
}

TEST_F(StationTest, CombinesFramesIntoOneResult) {
  ModuleConfig door = Door();
  door.combine = 3;
  Station station(Config({door}));
  const ResultRecord r = station.Measure("door");
  EXPECT_EQ(r.result["images_total"], 3);
  EXPECT_EQ(r.result["images_used"], 3);
  EXPECT_EQ(r.frame_name, "sim:gapflush#0 … sim:gapflush#2");
  EXPECT_NEAR(r.result["gap_mm"].get<double>(), 4.1, 0.05);
}

TEST_F(StationTest, StartsItsSourceAgainAtItsEnd) {
  Station station(Config({Door("frames=2&sweep=1")}));
  EXPECT_EQ(station.Measure("door").frame_name, "sim:gapflush#0");
  EXPECT_EQ(station.Measure("door").frame_name, "sim:gapflush#1");
  EXPECT_EQ(station.Measure("door").frame_name, "sim:gapflush#0");
}

TEST_F(StationTest, MeasuresAnUploadAndRefusesOneItCannot) {
  Station station(Config({Door()}));
  const ResultRecord r = station.Measure("door", Joint(3.9), "part.png");
  EXPECT_EQ(r.frame_name, "upload:part.png");
  EXPECT_NEAR(r.result["gap_mm"].get<double>(), 3.9, 0.05);
  try {
    station.Measure("door", cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), "small.png");
    FAIL() << "measured an image of the wrong size";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_NE(std::string(e.what()).find("100×100"), std::string::npos) << e.what();
  }
}

TEST_F(StationTest, UnknownModulesAndFailingSourcesAreRequestErrors) {
  ModuleConfig broken = Door();
  broken.name = "broken";
  broken.source = "dir:" + (folder_ / "no-such-folder").string();
  Station station(Config({Door(), broken}));
  try {
    station.Measure("roof");
    FAIL();
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 404);
  }
  try {
    station.Measure("broken");
    FAIL();
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 503);
    EXPECT_NE(std::string(e.what()).find("no-such-folder"), std::string::npos) << e.what();
  }
  EXPECT_EQ(station.FindModule("broken")->state(), ModuleState::kSourceError);
  EXPECT_EQ(station.FindModule("broken")->state_text().rfind("source error: ", 0), 0u);
  EXPECT_EQ(station.store().Count(), 0);
}

// Trigger range: frames without a joint end a group early and are not recorded.
TEST_F(StationTest, RangeTriggerRecordsOnlyFramesWithTheTargetInRange) {
  const std::filesystem::path frames = folder_ / "frames";
  std::filesystem::create_directories(frames);
  cv::imwrite((frames / "a0.png").string(), Joint(4.0));
  cv::imwrite((frames / "a1.png").string(), Joint(4.0));
  cv::imwrite((frames / "b.png").string(), cv::Mat(486, 648, CV_8UC1, cv::Scalar(3)));
  ModuleConfig door = Door();
  door.source = "dir:" + frames.string();
  door.trigger = Trigger::kRange;
  door.combine = 5;
  StationModule module(door);
  EXPECT_FALSE(module.Step());
  EXPECT_FALSE(module.Step());
  const std::optional<ModuleResult> group = module.Step();  // the empty frame ends the group of two
  ASSERT_TRUE(group);
  EXPECT_EQ(group->frames, 2);
  EXPECT_EQ(group->measurement.result["images_used"], 2);
  EXPECT_NEAR(group->measurement.result["gap_mm"].get<double>(), 4.0, 0.05);
}

TEST_F(StationTest, ASlipModuleFollowsItsObjectFromTheFirstFrame) {
  ModuleConfig gripper;
  gripper.name = "gripper";
  gripper.kind = MeasurementKind::kSlip;
  gripper.sensor = "slip";
  gripper.source = "sim:slip_sequence?sensor=slip";
  Station station(Config({gripper}));
  const ResultRecord first = station.Measure("gripper");
  EXPECT_EQ(first.status, "ok");
  EXPECT_EQ(first.result["slip_mm"], 0.0);
  const ResultRecord second = station.Measure("gripper");
  EXPECT_EQ(second.result["frame"], 1);
}

// The demo's gripper is judged against what its scene does: the scene's
// ground truth flags a slip event at frames 20 (0.6 mm) and 40 (1 mm) of
// sixty, and the demo's tolerances fail those and no others.
TEST_F(StationTest, TheDemoGripperFailsOnlyWhereItsSceneSlips) {
  const StationConfig demo = DemoStationConfig();
  const ModuleConfig& gripper = demo.modules[2];
  ASSERT_EQ(gripper.source, "sim:slip_sequence?sensor=slip");
  const sim::SimulationCase scene = sim::BuildBuiltinScene("slip_sequence", BuiltinSensor("slip"));
  std::vector<int> events, failed;
  for (const nlohmann::json& frame : scene.truth["frames"]) {
    if (frame["event"].get<bool>()) events.push_back(frame["frame"].get<int>());
    const nlohmann::json truth = {{"status", "ok"}, {"slip_mm", frame["slip_mm"]}, {"increment_mm", frame["increment_mm"]},
                                  {"rotation_deg", frame["rotation_deg"]}};
    if (JudgeResult(truth, gripper.tolerances) == gapflush::Verdict::kFail) failed.push_back(frame["frame"].get<int>());
  }
  EXPECT_EQ(events, (std::vector<int>{20, 40}));
  EXPECT_EQ(failed, events);
  // And as measured: the first frames, before any slip, pass.
  StationConfig config = demo;
  config.data_dir = (folder_ / "data").string();
  config.modules = {gripper};
  config.plans.clear();  // the demo's plan is measured on its door module
  config.modules[0].trigger = Trigger::kRequest;
  Station station(config);
  EXPECT_EQ(station.Measure("gripper").verdict, gapflush::Verdict::kPass);
  EXPECT_EQ(station.Measure("gripper").verdict, gapflush::Verdict::kPass);
}

TEST_F(StationTest, RefusesASensorThatCannotMeasureTheModule) {
  ModuleConfig gripper;
  gripper.name = "gripper";
  gripper.kind = MeasurementKind::kSlip;
  gripper.sensor = sensor_path_;  // five lines
  gripper.source = "sim:slip_sequence";
  EXPECT_NE(testing::ErrorMessageOf([&] { Station station(Config({gripper})); }).find("needs a one-line sensor"), std::string::npos);
}

TEST(JudgeResult, PassesWithinEveryBandOnly) {
  const nlohmann::json ok = {{"status", "ok"}, {"gap_mm", 4.1}, {"flush_mm", -0.2}};
  EXPECT_EQ(JudgeResult(ok, {{"gap_mm", 4.0, 0.2}}), gapflush::Verdict::kPass);
  EXPECT_EQ(JudgeResult(ok, {{"gap_mm", 4.0, 0.2}, {"flush_mm", 0.0, 0.1}}), gapflush::Verdict::kFail);
  EXPECT_EQ(JudgeResult(ok, {}), gapflush::Verdict::kNone);
  EXPECT_EQ(JudgeResult({{"status", "inconsistent"}, {"gap_mm", 4.0}}, {{"gap_mm", 4.0, 0.2}}), gapflush::Verdict::kNone);
  EXPECT_EQ(JudgeResult({{"status", "ok"}}, {{"gap_mm", 4.0, 0.2}}), gapflush::Verdict::kFail);
}

}  // namespace
}  // namespace monosl::station
