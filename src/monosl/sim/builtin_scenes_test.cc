#include "monosl/sim/builtin_scenes.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/simulation_output.h"
#include "monosl/testing/test_sensors.h"

namespace monosl::sim {
namespace {

// Every built-in scene renders and its truth carries what measurements check.
TEST(BuiltinScenes, EveryOneRendersWithItsTruth) {
  const Sensor sensor = testing::SmallTestSensor();
  const std::map<std::string, std::vector<std::string>> expected_keys = {
      {"gapflush", {"gap_mm", "flush_mm", "stripes", "reference_normal"}},
      {"sample_pattern", {"gap_mm", "flush_mm", "stripes", "position"}},
      {"plane", {"normal", "angle_deg", "distance_mm", "range_mm"}},
      {"steps", {"cells", "laser_from_specimen"}},
      {"boxes", {"boxes", "laser_from_specimen"}},
      {"calib_rectangle", {"laser_planes", "camera_from_laser", "poses", "rectangle_mm"}},
      {"calib_chessboard", {"laser_planes", "poses", "square_mm", "board_inner_corners"}},
      {"slip_sequence", {"frames", "label_mm", "frame_rate_hz"}},
  };
  ASSERT_EQ(BuiltinScenes().size(), expected_keys.size());
  for (const BuiltinScene& builtin : BuiltinScenes()) {
    std::map<std::string, std::string> small;
    if (builtin.name == "calib_rectangle" || builtin.name == "calib_chessboard") small["poses"] = "2";
    if (builtin.name == "slip_sequence") small = {{"frames", "3"}, {"event_frames", "1"}, {"slips", "0.5"}, {"rotations", "1"}};
    const SimulationCase simulation = BuildBuiltinScene(builtin.name, sensor, small);
    ASSERT_FALSE(simulation.views.empty()) << builtin.name;
    for (const std::string& key : expected_keys.at(builtin.name)) {
      EXPECT_TRUE(simulation.truth.contains(key)) << builtin.name << " truth lacks " << key;
    }
    RenderOptions options;
    options.camera.supersampling = 1;
    const auto views = RenderSimulation(sensor, simulation, options, 1);
    ASSERT_EQ(views.size(), simulation.views.size());
    double max_value;
    cv::minMaxLoc(views[0].frame.image, nullptr, &max_value);
    EXPECT_GT(max_value, 50.0) << builtin.name << " renders a dark image";
  }
}

TEST(BuiltinScenes, SamplePatternCarriesTheThesisTable) {
  const Sensor sensor = testing::SmallTestSensor();
  const double gaps[] = {10.164, 10.172, 10.188}, flushes[] = {0.94, 2.13, 5.21};
  for (int k = 0; k < 3; ++k) {
    const SimulationCase s = BuildBuiltinScene("sample_pattern", sensor, {{"position", std::string("S").append(std::to_string(k + 1))}});
    EXPECT_DOUBLE_EQ(s.truth["gap_mm"].get<double>(), gaps[k]);
    EXPECT_DOUBLE_EQ(s.truth["flush_mm"].get<double>(), flushes[k]);
  }
}

TEST(BuiltinScenes, CalibrationTargetsAreInView) {
  const Sensor sensor = testing::SmallTestSensor();
  const SimulationCase s = BuildBuiltinScene("calib_rectangle", sensor, {{"poses", "6"}, {"tilt", "50"}});
  ASSERT_EQ(s.views.size(), 6u);
  for (const SimView& v : s.views) {
    EXPECT_TRUE(v.laser_off_image);
    for (const auto& vertex : v.truth["vertices_px"]) {
      EXPECT_GT(vertex[0].get<double>(), 0.0);
      EXPECT_LT(vertex[0].get<double>(), sensor.camera().width());
    }
  }
}

TEST(BuiltinScenes, BadParametersAreRejectedClearly) {
  const Sensor sensor = testing::SmallTestSensor();
  try {
    BuildBuiltinScene("gapflush", sensor, {{"gapp", "3"}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no parameter 'gapp'; its parameters are: gap, flush"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(BuildBuiltinScene("gapflush", sensor, {{"gap", "wide"}}), Error);
  EXPECT_THROW(BuildBuiltinScene("gapflush", sensor, {{"gap", "-1"}}), Error);
  EXPECT_THROW(BuildBuiltinScene("nonesuch", sensor), Error);
  EXPECT_THROW(BuildBuiltinScene("sample_pattern", sensor, {{"position", "S9"}}), Error);
}

}  // namespace
}  // namespace monosl::sim
