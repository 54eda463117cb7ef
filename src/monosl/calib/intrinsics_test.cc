#include "monosl/calib/intrinsics.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/image_file.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/testing/test_sensors.h"

namespace monosl::calib {
namespace {

// OpenCV's sample chessboards (Debian's opencv-doc), the 13 views its own
// calibration test uses.
std::vector<std::string> OpenCvSampleViews() {
  std::vector<std::string> paths;
  for (int k : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[32];
    std::snprintf(name, sizeof name, "/left%02d.jpg", k);
    paths.push_back(std::string(MONOSL_OPENCV_SAMPLES) + name);
  }
  return paths;
}

// OpenCV's test calibrates these to RMS 0.196 px, fx 532.81, fy 532.93,
// cx 342.50, cy 233.89 (flags 0, cornerSubPix window 5×5).
TEST(Intrinsics, MatchesOpenCvOnItsOwnSampleImages) {
  std::vector<cv::Mat> images;
  const auto paths = OpenCvSampleViews();
  for (const std::string& p : paths) images.push_back(ReadImage(p));
  IntrinsicsOptions options;
  options.target = CalibrationTarget::Chessboard({9, 6}, 25.0);
  options.fix_k3 = FixK3::kNo;  // as the reference: flags 0
  const IntrinsicsResult r = CalibrateIntrinsics(images, paths, options);
  EXPECT_NEAR(r.camera.fx(), 532.81, 0.005 * 532.81);
  EXPECT_NEAR(r.camera.fy(), 532.93, 0.005 * 532.93);
  EXPECT_NEAR(r.camera.cx(), 342.50, 0.005 * 342.50);
  EXPECT_NEAR(r.camera.cy(), 233.89, 0.005 * 233.89);
  EXPECT_NEAR(r.rms_px, 0.196, 0.05);
  int used = 0;
  for (const ViewReport& v : r.views) used += v.used;
  EXPECT_GE(used, 12);
}

// A wide lens (6 mm, ±25°) with distortion, so every parameter is well determined.
Sensor WideLensSensor() {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 8.8;
  design.focal_length_mm = 6.0;
  design.working_distance_mm = 150;
  design.working_half_range_mm = 50;
  SensorParts parts = DesignSensor(design).parts();
  parts.camera = PinholeCamera(parts.camera.width(), parts.camera.height(), parts.camera.camera_matrix(), {-0.15, 0.08, 0, 0, 0});
  return Sensor::FromParts(parts);
}

TEST(Intrinsics, RecoversASimulatedCameraAndRejectsBadViews) {
  const Sensor sensor = WideLensSensor();
  const sim::SimulationCase boards =
      sim::BuildBuiltinScene("calib_chessboard", sensor, {{"poses", "16"}, {"square", "6"}, {"board", "7x5"}, {"tilt", "50"}, {"distance", "150"}});
  sim::RenderOptions options;
  options.camera.supersampling = 3;
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  for (size_t k = 0; k < boards.views.size(); ++k) {
    options.laser.on = false;
    images.push_back(sim::Renderer(sensor, boards.views[k].scene, options).Render(k + 1).image);
    names.push_back(boards.views[k].name);
  }
  images.push_back(cv::Mat(images[0].size(), images[0].type(), cv::Scalar(90)));  // no board at all
  names.push_back("blank");
  IntrinsicsOptions intrinsics;
  intrinsics.target = CalibrationTarget::Chessboard({7, 5}, 6.0);
  std::vector<std::string> progress;  // what a progress line would say, view by view
  intrinsics.on_view = [&](size_t k, size_t n, const ViewReport& v) {
    progress.push_back(std::to_string(k + 1) + "/" + std::to_string(n) + " " + v.name + (v.used ? " found" : " not found"));
    EXPECT_GT(v.search_s, 0.0);
  };
  const IntrinsicsResult r = CalibrateIntrinsics(images, names, intrinsics);
  ASSERT_EQ(progress.size(), images.size());
  EXPECT_EQ(progress.front(), "1/17 " + names.front() + " found");
  EXPECT_EQ(progress.back(), "17/17 blank not found");
  intrinsics.on_view = nullptr;
  EXPECT_NEAR(r.camera.fx(), sensor.camera().fx(), 0.002 * sensor.camera().fx());
  EXPECT_NEAR(r.camera.cx(), sensor.camera().cx(), 2.5);
  EXPECT_NEAR(r.camera.cy(), sensor.camera().cy(), 2.5);
  EXPECT_NEAR(r.camera.distortion()[0], -0.15, 0.01);
  EXPECT_LT(r.rms_px, 0.2);
  EXPECT_FALSE(r.views.back().used);
  EXPECT_NE(r.views.back().reason.find("no 7×5 chessboard found"), std::string::npos);
  // Too few views is an error that says what each view lacked.
  try {
    CalibrateIntrinsics({images.back(), images[0]}, {"blank", "one"}, intrinsics);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only 1 of 2 views show the board, 3 needed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blank: no 7×5 chessboard found"), std::string::npos);
  }
}

// A plate of 7×5 dark circles at 6 mm pitch, as machine-vision plates are:
// the same camera as from a chessboard. Circle centres under perspective are
// slightly off the centres of their images, so the tolerance is a little wider.
TEST(Intrinsics, CircleGrid) {
  const Sensor sensor = WideLensSensor();
  const sim::SimulationCase plates = sim::BuildBuiltinScene(
      "calib_chessboard", sensor,
      {{"poses", "16"}, {"square", "6"}, {"board", "7x5"}, {"tilt", "40"}, {"distance", "150"}, {"pattern", "circles"}});
  sim::RenderOptions options;
  options.camera.supersampling = 3;
  options.laser.on = false;
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  for (size_t k = 0; k < plates.views.size(); ++k) {
    images.push_back(sim::Renderer(sensor, plates.views[k].scene, options).Render(k + 1).image);
    names.push_back(plates.views[k].name);
  }
  IntrinsicsOptions intrinsics;
  intrinsics.target = CalibrationTarget::Circles({7, 5}, 6.0);
  const IntrinsicsResult r = CalibrateIntrinsics(images, names, intrinsics);
  int used = 0;
  for (const ViewReport& v : r.views) used += v.used;
  EXPECT_GE(used, 12);
  EXPECT_NEAR(r.camera.fx(), sensor.camera().fx(), 0.004 * sensor.camera().fx());
  EXPECT_NEAR(r.camera.cx(), sensor.camera().cx(), 3.0);
  EXPECT_NEAR(r.camera.cy(), sensor.camera().cy(), 3.0);
  EXPECT_NEAR(r.camera.distortion()[0], -0.15, 0.02);
  // The asymmetric layout's points: rows a pitch apart, every other row shifted half a column spacing.
  const auto asymmetric = CalibrationTarget::Circles({4, 3}, 10.0, true).Points();
  EXPECT_FLOAT_EQ(asymmetric[4].x, 10.0f);
  EXPECT_FLOAT_EQ(asymmetric[4].y, 10.0f);
  EXPECT_FLOAT_EQ(asymmetric[1].x, 20.0f);
}

TEST(Intrinsics, ParsesBoardSizes) {
  EXPECT_EQ(ParseBoardSize("9x6").columns, 9);
  EXPECT_EQ(ParseBoardSize("9X6").rows, 6);
  EXPECT_THROW(ParseBoardSize("9x"), Error);
  EXPECT_THROW(ParseBoardSize("1x6"), Error);
  EXPECT_THROW(ParseBoardSize("nine"), Error);
}

}  // namespace
}  // namespace monosl::calib
