#include "monosl/station/inspections.h"

#include <gtest/gtest.h>

#include <fstream>

#include "monosl/core/sensor_file.h"
#include "monosl/station/qdas_export.h"
#include "monosl/station/station.h"
#include "monosl/testing/error_message.h"
#include "monosl/testing/rendered_scene.h"
#include "monosl/testing/temporary_folder.h"

namespace monosl::station {
namespace {

// Three joints simulated with known gap and flush; the middle one is out of its gap tolerance.
constexpr const char* kPlan = R"(
plan: door
product: test door
features:
  - name: top
    module: door
    gap_mm: {nominal: 4.0, tolerance: 0.2}
    flush_mm: {nominal: 0.0, tolerance: 0.3}
    source: "sim:gapflush?gap=4.05&flush=0.1&frames=2&sweep=1"
    marker: [0.2, 0.2]
  - name: middle
    module: door
    gap_mm: {nominal: 4.0, tolerance: 0.2}
    source: "sim:gapflush?gap=4.5&flush=0&frames=2&sweep=1"
    frames: 2
  - name: bottom
    module: door
    flush_mm: {nominal: 0.2, tolerance: 0.3}
    source: "sim:gapflush?gap=3.9&flush=0.25&frames=2&sweep=1"
)";

class InspectionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SaveSensor(testing::SmallTestSensor(), sensor_path_);
    std::ofstream(folder_ / "door-plan.yaml") << kPlan;
  }
  StationConfig Config() const {
    ModuleConfig door;
    door.name = "door";
    door.sensor = sensor_path_;
    door.source = "sim:gapflush?sensor=" + sensor_path_ + "&gap=4.1&frames=2";
    StationConfig c;
    c.name = "test";
    c.data_dir = (folder_ / "data").string();
    c.modules = {door};
    c.plans = {(folder_ / "door-plan.yaml").string()};
    return c;
  }
  static const nlohmann::json& Feature(const nlohmann::json& inspection, const std::string& name) {
    for (const nlohmann::json& f : inspection["features"]) {
      if (f["name"] == name) return f;
    }
    throw Error("no feature " + name);
  }

  testing::TemporaryFolder temporary_{"monosl-inspections"};
  std::filesystem::path folder_ = temporary_.path();
  std::string sensor_path_ = (folder_ / "small.yaml").string();
};

TEST_F(InspectionsTest, MeasuresThePlanInOrderAndIsCompleteWhenEveryFeatureIsDone) {
  Station station(Config());
  Inspections& inspections = station.inspections();
  nlohmann::json in = inspections.Start({{"plan", "door"}, {"part_id", "VIN0001"}, {"operator", "anna"}});
  const int64_t id = in["id"];
  EXPECT_EQ(in["next"], "top");
  EXPECT_FALSE(in["complete"]);
  EXPECT_EQ(in["counts"]["todo"], 3);

  in = inspections.Measure(id, "");
  const nlohmann::json& top = Feature(in, "top");
  EXPECT_EQ(top["state"], "pass");
  EXPECT_NEAR(top["current"]["values"]["gap_mm"].get<double>(), 4.05, 0.05);   // the simulated joint's ground truth
  EXPECT_NEAR(top["current"]["values"]["flush_mm"].get<double>(), 0.1, 0.05);
  EXPECT_EQ(in["next"], "middle");

  in = inspections.Measure(id, "");
  EXPECT_EQ(Feature(in, "middle")["state"], "fail");  // 4.5 against 4.0 ± 0.2
  EXPECT_NEAR(Feature(in, "middle")["current"]["values"]["gap_mm"].get<double>(), 4.5, 0.05);
  // Its result is a station result too, judged against the feature's own tolerances.
  const std::optional<ResultRecord> stored = station.store().Get(Feature(in, "middle")["current"]["result_id"]);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->verdict, gapflush::Verdict::kFail);
  EXPECT_EQ(stored->tolerances, (nlohmann::json{{"gap_mm", {{"nominal", 4.0}, {"tolerance", 0.2}}}}));

  in = inspections.Measure(id, "");
  EXPECT_EQ(Feature(in, "bottom")["state"], "pass");  // judged on flush alone
  EXPECT_TRUE(in["complete"]);
  EXPECT_TRUE(in["completed"].is_string());
  EXPECT_TRUE(in["next"].is_null());
  EXPECT_EQ(in["counts"]["pass"], 2);
  EXPECT_EQ(in["counts"]["fail"], 1);
  try {
    inspections.Measure(id, "");
    ADD_FAILURE() << "a complete inspection measured an unnamed feature";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 409);
  }
  uint64_t last = 0;
  const std::vector<Event> events = station.events().WaitAfter(&last, std::chrono::milliseconds(0));
  EXPECT_EQ(std::count_if(events.begin(), events.end(), [](const Event& e) { return e.type == "inspection"; }), 4);
}

TEST_F(InspectionsTest, ARemeasureKeepsTheOldValueMarkedSupersededAndASkipNeedsAReason) {
  Station station(Config());
  Inspections& inspections = station.inspections();
  const int64_t id = inspections.Start({{"plan", "door"}, {"part_id", "VIN0002"}})["id"];
  const nlohmann::json first = inspections.Measure(id, "middle");
  const int64_t first_entry = Feature(first, "middle")["current"]["id"];
  EXPECT_EQ(first["next"], "top") << "a named feature is measured out of order; the next one stays the first to do";
  const nlohmann::json again = inspections.Measure(id, "middle");
  const nlohmann::json& middle = Feature(again, "middle");
  ASSERT_EQ(middle["superseded"].size(), 1u);
  EXPECT_EQ(middle["superseded"][0]["id"], first_entry);
  EXPECT_EQ(middle["superseded"][0]["superseded_by"], middle["current"]["id"]);
  EXPECT_NE(middle["current"]["id"], first_entry);
  EXPECT_EQ(station.store().FeatureEntries(id).size(), 2u);

  try {
    inspections.Skip(id, "top", "");
    ADD_FAILURE() << "a skip without a reason was taken";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 400);
  }
  nlohmann::json in = inspections.Skip(id, "top", "trim strip covers the joint");
  EXPECT_EQ(Feature(in, "top")["state"], "skipped");
  EXPECT_EQ(Feature(in, "top")["current"]["reason"], "trim strip covers the joint");
  EXPECT_FALSE(in["complete"]);
  in = inspections.Skip(id, "", "no access");  // the next to do: bottom
  EXPECT_EQ(Feature(in, "bottom")["state"], "skipped");
  EXPECT_TRUE(in["complete"]);
  try {
    inspections.Measure(id, "hood");
    ADD_FAILURE();
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 404);
  }
}

TEST_F(InspectionsTest, AnInspectionGoesOnAfterARestart) {
  int64_t id = 0, measured = 0;
  {
    Station station(Config());
    id = station.inspections().Start({{"plan", "door"}, {"part_id", "VIN0003"}})["id"];
    measured = Feature(station.inspections().Measure(id, ""), "top")["current"]["id"];
  }
  Station station(Config());
  nlohmann::json in = station.inspections().Get(id);
  EXPECT_EQ(Feature(in, "top")["current"]["id"], measured);
  EXPECT_EQ(in["next"], "middle");
  in = station.inspections().Measure(id, "");
  EXPECT_EQ(Feature(in, "middle")["state"], "fail");
  EXPECT_EQ(in["plan_version"], station.inspections().PlanJson("door")["version"]) << "an unchanged plan file made a new version";
}

TEST_F(InspectionsTest, AnEditedPlanIsANewVersionAndOldInspectionsKeepTheirs) {
  int64_t id = 0, version = 0;
  {
    Station station(Config());
    const nlohmann::json in = station.inspections().Start({{"plan", "door"}, {"part_id", "VIN0004"}});
    id = in["id"];
    version = in["plan_version"];
  }
  std::string edited = kPlan;
  edited.replace(edited.find("tolerance: 0.2"), 14, "tolerance: 0.6");
  std::ofstream(folder_ / "door-plan.yaml") << edited;
  Station station(Config());
  EXPECT_NE(station.inspections().PlanJson("door")["version"], version);
  EXPECT_EQ(station.inspections().Get(id)["plan_version"], version);
  const nlohmann::json in = station.inspections().Measure(id, "middle");
  EXPECT_EQ(Feature(in, "middle")["state"], "fail") << "the old inspection was judged against the edited plan";
}

TEST_F(InspectionsTest, RefusesBadStartsAndPlans) {
  Station station(Config());
  auto status = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const RequestError& e) {
      return e.status();
    }
    return 0;
  };
  Inspections& i = station.inspections();
  EXPECT_EQ(status([&] { i.Start({{"plan", "roof"}, {"part_id", "X"}}); }), 404);
  EXPECT_EQ(status([&] { i.Start({{"plan", "door"}}); }), 400);
  EXPECT_EQ(status([&] { i.Start({{"plan", "door"}, {"part_id", "A\nB"}}); }), 400);
  EXPECT_EQ(status([&] { i.Start({{"plan", "door"}, {"part_id", "X"}, {"colour", "red"}}); }), 400);
  EXPECT_EQ(status([&] { i.Get(999); }), 404);
  EXPECT_EQ(status([&] { i.UploadPlan("plan: other\nfeatures:\n  - {name: a, module: roof, gap_mm: {nominal: 4, tolerance: 0.2}}\n"); }), 400);
  EXPECT_EQ(status([&] { i.UploadPlan("plan: other\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.2}}\n"); }), 0);
  EXPECT_EQ(i.PlansJson()["plans"].size(), 2u);
}

TEST_F(InspectionsTest, TheReportShowsEachFeatureWithItsValuesVerdictAndOverlay) {
  Station station(Config());
  Inspections& inspections = station.inspections();
  const int64_t id = inspections.Start({{"plan", "door"}, {"part_id", "VIN<5>"}, {"operator", "anna"}})["id"];
  inspections.Measure(id, "");
  inspections.Measure(id, "");
  inspections.Skip(id, "", "no access");
  const std::string html = inspections.ReportHtml(id);
  EXPECT_NE(html.find("VIN&lt;5&gt;"), std::string::npos);
  EXPECT_EQ(html.find("VIN<5>"), std::string::npos) << "the part id went into the page unescaped";
  EXPECT_NE(html.find("data-overall=\"fail\""), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"pass\" data-feature=\"top\">"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\" data-feature=\"middle\">"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"skipped\" data-feature=\"bottom\">"), std::string::npos);
  EXPECT_NE(html.find("no access"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/jpeg;base64,"), std::string::npos);
  EXPECT_NE(html.find(station.FindModule("door")->sensor_hash()), std::string::npos);
  EXPECT_NE(html.find("4.000 ± 0.200"), std::string::npos);
}

TEST_F(InspectionsTest, TheDfqHoldsACharacteristicPerToleratedValueAndTheOkValues) {
  Station station(Config());
  Inspections& inspections = station.inspections();
  const int64_t id = inspections.Start({{"plan", "door"}, {"part_id", "VIN0006"}})["id"];
  inspections.Measure(id, "");
  std::string dfq;
  inspections.Dfq("door", 0, [&dfq](const std::string& text) {
    dfq += text;
    return true;
  });
  EXPECT_EQ(dfq.rfind("K0100 4\r\n", 0), 0u) << dfq.substr(0, 40);  // top gap, top flush, middle gap, bottom flush
  EXPECT_NE(dfq.find("K2001/1 top.gap\r\n"), std::string::npos);
  EXPECT_NE(dfq.find("K2110/3 3.8000\r\n"), std::string::npos);
  EXPECT_NE(dfq.find("K0014/1 VIN0006\r\n"), std::string::npos);
  EXPECT_EQ(dfq.find("K0001/3"), std::string::npos) << "an unmeasured feature has a value";
  EXPECT_EQ(Latin1("4 ± 0.2 …"), "4 \xB1 0.2 ?");
}

// A drift built into the store: 21 parts about 4.00, then parts at
// 4.05, all inside 4.0 ± 0.2. The seventh in a row above the centre line,
// a real measurement, is announced as an SPC event; the sixth is not.
TEST_F(InspectionsTest, TheSeventhPartInARowAboveTheCentreIsAnSpcEvent) {
  Station station(Config());
  Inspections& inspections = station.inspections();
  const int64_t plan_id = inspections.PlanJson("door")["version"];
  auto stored_part = [&](double gap) {
    const int64_t id = station.store().InsertInspection({0, plan_id, "door", "old", "", 1, 0});
    FeatureEntry e;
    e.inspection_id = id;
    e.feature = "top";
    e.kind = "measured";
    e.status = "ok";
    e.verdict = gapflush::Verdict::kPass;
    e.values = {{"gap_mm", gap}, {"flush_mm", 0.1}};
    e.time_ms = 1;
    station.store().RecordFeature(nullptr, e, 0);
  };
  for (int i = 0; i < 21; ++i) stored_part(i % 2 ? 4.02 : 3.98);  // the last below the centre
  for (int i = 0; i < 5; ++i) stored_part(4.05);
  auto run_rules_announced = [&](uint64_t* last) {
    std::vector<std::string> rules;
    for (const Event& e : station.events().WaitAfter(last, std::chrono::milliseconds(0))) {
      if (e.type != "spc") continue;
      const nlohmann::json data = nlohmann::json::parse(e.data);
      EXPECT_EQ(data["feature"], "top");
      for (const nlohmann::json& rule : data["rules"]) {
        if (data["value"] == "gap_mm") rules.push_back(rule["rule"]);
      }
    }
    return std::count(rules.begin(), rules.end(), "7_on_one_side");
  };
  uint64_t last = station.events().last_id();
  inspections.Measure(inspections.Start({{"plan", "door"}, {"part_id", "sixth"}})["id"], "top");  // gap 4.05
  EXPECT_EQ(run_rules_announced(&last), 0) << "six in a row was flagged";
  inspections.Measure(inspections.Start({{"plan", "door"}, {"part_id", "seventh"}})["id"], "top");
  EXPECT_EQ(run_rules_announced(&last), 1) << "the seventh in a row was not flagged";
  const nlohmann::json spc = inspections.Spc("door", 50);
  const nlohmann::json& gap = spc["features"][0]["charts"]["gap_mm"];
  EXPECT_EQ(gap["values"].size(), 28u);
  EXPECT_TRUE(gap["ucl"].is_number() && gap["cpk"].is_number());
}

}  // namespace
}  // namespace monosl::station
