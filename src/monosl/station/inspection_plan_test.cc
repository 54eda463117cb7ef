#include "monosl/station/inspection_plan.h"

#include <gtest/gtest.h>

#include <fstream>

#include "monosl/station/station_config.h"
#include "monosl/testing/error_message.h"
#include "monosl/testing/temporary_folder.h"

namespace monosl::station {
namespace {

using testing::ErrorMessageOf;

constexpr const char* kPlan = R"(
plan: door-left
product: front door, left
features:
  - name: fender-top
    description: door to fender, top
    module: door
    gap_mm: {nominal: 4.0, tolerance: 0.3}
    flush_mm: {nominal: 0.0, tolerance: 0.5}
    reference: right
    frames: 3
    marker: [0.1, 0.2]
  - name: sill
    module: door
    gap_mm: {nominal: 5.0, tolerance: 0.4}
    edge: rounded
    edge_radius_mm: 1.5
)";

TEST(InspectionPlan, ReadsTheFeaturesInOrderWithTheirOwnOptions) {
  const InspectionPlan plan = ParsePlan(kPlan, "door.yaml", "");
  EXPECT_EQ(plan.name, "door-left");
  EXPECT_EQ(plan.product, "front door, left");
  ASSERT_EQ(plan.features.size(), 2u);
  const PlanFeature& top = plan.features[0];
  EXPECT_EQ(top.name, "fender-top");
  EXPECT_EQ(top.reference, gapflush::ReferenceSide::kRight);
  EXPECT_EQ(top.frames, 3);
  EXPECT_DOUBLE_EQ(top.marker_x, 0.1);
  ASSERT_EQ(top.tolerances.size(), 2u);
  EXPECT_EQ(top.tolerances[0].value, "gap_mm");
  EXPECT_DOUBLE_EQ(top.tolerances[0].tolerance, 0.3);
  EXPECT_DOUBLE_EQ(plan.features[1].edge_radius_mm, 1.5);
  EXPECT_EQ(plan.features[1].tolerances.size(), 1u);
  EXPECT_EQ(plan.Find("sill"), &plan.features[1]);
  EXPECT_EQ(plan.Find("hood"), nullptr);
}

TEST(InspectionPlan, ItsJsonReadsBackAsTheSamePlan) {
  const InspectionPlan plan = ParsePlan(kPlan, "door.yaml", "");
  const nlohmann::json json = PlanJson(plan);
  EXPECT_EQ(PlanJson(ParsePlan(json.dump(), "stored", "")), json);
}

TEST(InspectionPlan, NamesTheFileAndKeyOfWhatIsWrong) {
  const std::string base = "plan: p\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}";
  auto error = [&](const std::string& extra) { return ErrorMessageOf([&] { ParsePlan(base + extra + "}\n", "p.yaml", ""); }); };
  EXPECT_EQ(error(""), "");
  EXPECT_NE(error(", colour: red").find("p.yaml: features[0]: unknown key 'colour'"), std::string::npos) << error(", colour: red");
  EXPECT_EQ(ErrorMessageOf([] { ParsePlan("plan: p\nfeaturs: []\n", "p.yaml", ""); }), "p.yaml: unknown key 'featurs' (see docs/station.md)");
  EXPECT_NE(error(", frames: 0").find("features[0]"), std::string::npos);
  EXPECT_NE(error(", frames: 0").find("frames"), std::string::npos);
  EXPECT_NE(error(", frames: 2.5").find("features[0].frames must be a whole number"), std::string::npos);
  EXPECT_NE(error(", marker: [1.5, 0]").find("marker[0]"), std::string::npos);
  EXPECT_NE(error(", marker: 3").find("features[0].marker must be [x, y]"), std::string::npos);
  EXPECT_NE(error(", reference: top").find("p.yaml: features[0].reference: reference side must be left or right, got 'top'"), std::string::npos)
      << error(", reference: top");
  EXPECT_NE(error(", edge: rounded").find("edge_radius_mm > 0"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\nfeatures:\n  - {name: A B, module: door, gap_mm: {nominal: 4, tolerance: 0.3}}\n", "p.yaml", ""); })
                .find("features[0].name must be"),
            std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\nfeatures:\n  - {name: a, module: door}\n", "p.yaml", ""); }).find("needs gap_mm or flush_mm"),
            std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: -1}}\n", "p.yaml", ""); })
                .find("tolerance"),
            std::string::npos);
  const std::string twice = "plan: p\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}}\n"
                            "  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}}\n";
  EXPECT_NE(ErrorMessageOf([&] { ParsePlan(twice, "p.yaml", ""); }).find("'a' is used twice"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("features: []\n", "p.yaml", ""); }).find("missing 'plan'"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\nfeatures: []\n", "p.yaml", ""); }).find("has no features"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\npicture: door.png\nfeatures: []\n", "p.yaml", "/nowhere"); }).find("no picture file"),
            std::string::npos);
}

TEST(InspectionPlan, AFeatureNeedsAGapAndFlushModuleOfTheStation) {
  const InspectionPlan plan = ParsePlan(kPlan, "door.yaml", "");
  ModuleConfig door, panel;
  door.name = "door";
  panel.name = "door";
  panel.kind = MeasurementKind::kSurface;
  EXPECT_EQ(ErrorMessageOf([&] { CheckPlanModules(plan, {door}, "door.yaml"); }), "");
  EXPECT_NE(ErrorMessageOf([&] { CheckPlanModules(plan, {}, "door.yaml"); }).find("features[0].module: the station has no module 'door'"),
            std::string::npos);
  EXPECT_NE(ErrorMessageOf([&] { CheckPlanModules(plan, {panel}, "door.yaml"); }).find("measures surface"), std::string::npos);
}

TEST(InspectionPlan, APictureFileIsReadIntoThePlanAndChecked) {
  testing::TemporaryFolder folder("monosl-plan");
  std::ofstream(folder.path() / "door.svg") << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"></svg>";
  std::ofstream(folder.path() / "notes.txt") << "not a picture";
  const std::string features = "features:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}}\n";
  const InspectionPlan plan = ParsePlan("plan: p\npicture: door.svg\n" + features, "p.yaml", folder.path().string());
  EXPECT_EQ(plan.picture.rfind("data:image/svg+xml;base64,", 0), 0u);
  const auto [bytes, type] = PictureBytes(plan.picture);
  EXPECT_EQ(type, "image/svg+xml");
  EXPECT_EQ(bytes.rfind("<svg", 0), 0u);
  EXPECT_NE(ErrorMessageOf([&] { ParsePlan("plan: p\npicture: notes.txt\n" + features, "p.yaml", folder.path().string()); })
                .find("not a PNG, JPEG or SVG"),
            std::string::npos);
  // A plan sent over the API reads no file of the station's, however it names it.
  const std::string absolute = (folder.path() / "door.svg").string();
  EXPECT_NE(ErrorMessageOf([&] { ParsePlan("plan: p\npicture: " + absolute + "\n" + features, "the plan", ""); }).find("data:image"),
            std::string::npos);
  EXPECT_EQ(ParsePlan(PlanJson(plan).dump(), "the plan", "").picture, plan.picture);
}

TEST(InspectionPlan, TheDemoPlanIsADoorOfSixFeaturesOnTheDemoStation) {
  const InspectionPlan plan = DemoPlan();
  EXPECT_EQ(plan.features.size(), 6u);
  CheckPlan(plan, "demo");
  EXPECT_EQ(ErrorMessageOf([&] { CheckPlanModules(plan, DemoStationConfig().modules, "demo"); }), "");
  EXPECT_EQ(DemoStationConfig().plans, std::vector<std::string>{"builtin:demo-door"});
}

TEST(StationConfig, ListsItsPlanFilesResolvedAgainstItsFolder) {
  const StationConfig c = ParseStationConfig("plans: [plans/door.yaml, 'builtin:demo-door']\nmodules:\n  - {name: a, measure: surface, source: 'sim:plane'}\n",
                                             "s.yaml", "/etc/monosl");
  EXPECT_EQ(c.plans, (std::vector<std::string>{"/etc/monosl/plans/door.yaml", "builtin:demo-door"}));
  EXPECT_NE(ErrorMessageOf([] { ParsePlan("plan: p\n", "x", ""); }), "");
  EXPECT_NE(ErrorMessageOf([] { ParseStationConfig("plans: door.yaml\nmodules: []\n", "s.yaml", "/x"); }).find("plans must be a list"),
            std::string::npos);
}

}  // namespace
}  // namespace monosl::station
