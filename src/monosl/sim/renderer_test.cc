#include "monosl/sim/renderer.h"

#include <gtest/gtest.h>

#include <iostream>

#include "monosl/core/error.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/stripe_truth.h"
#include "monosl/testing/test_sensors.h"

namespace monosl::sim {
namespace {

// Options that leave only geometry, with a sheet a few pixels wide on the small sensor.
RenderOptions GeometryOnly() {
  RenderOptions o = RenderOptions::Ideal();
  o.laser.sheet_sigma_mm = 0.2;
  return o;
}

// Largest distance, over every column of every truth piece away from its
// ends, between the true stripe line and the centre of mass of the rendered
// laser light in that column.
double WorstCentreError(const Sensor& sensor, const Scene& scene, const RenderOptions& options, int* columns) {
  const Renderer renderer(sensor, scene, options);
  const RenderedFrame frame = renderer.Render(3, true);
  cv::Mat laser;
  cv::subtract(frame.image, frame.laser_off, laser, cv::noArray(), CV_64F);
  const auto pieces = TraceStripes(sensor, scene);
  double worst = 0.0;
  *columns = 0;
  for (const TruthPiece& piece : pieces) {
    for (size_t i = 1; i < piece.points.size(); ++i) {
      const Eigen::Vector2d a = piece.points[i - 1].pixel, b = piece.points[i].pixel;
      // Columns crossed between a and b, well inside the piece and the image.
      for (int x = static_cast<int>(std::ceil(std::min(a.x(), b.x()))); x <= std::floor(std::max(a.x(), b.x())); ++x) {
        if (x < piece.points.front().pixel.x() + 10 || x > piece.points.back().pixel.x() - 10) continue;
        const double t = (x - a.x()) / (b.x() - a.x());
        const double y_true = a.y() + t * (b.y() - a.y());
        const int y0 = static_cast<int>(std::round(y_true));
        if (y0 < 10 || y0 >= laser.rows - 10) continue;
        double sum = 0, moment = 0;
        for (int y = y0 - 9; y <= y0 + 9; ++y) {
          sum += laser.at<double>(y, x);
          moment += y * laser.at<double>(y, x);
        }
        worst = std::max(worst, std::abs(moment / sum - y_true));
        ++*columns;
      }
    }
  }
  return worst;
}

TEST(Renderer, StripeCentreOnAPlaneMatchesTheProjectedIntersection) {
  const Sensor sensor = testing::SmallTestSensor();
  for (const std::string angle : {"0", "35"}) {
    const SimulationCase plane = BuildBuiltinScene("plane", sensor, {{"angle", angle}, {"axis", "30"}});
    int columns = 0;
    const double worst = WorstCentreError(sensor, plane.views[0].scene, GeometryOnly(), &columns);
    EXPECT_GT(columns, 5 * 400) << "every line must be measured along most of the image";
    EXPECT_LT(worst, 0.05) << "plane at " << angle << "°";
    std::cout << "plane at " << angle << "°: worst centre error " << worst << " px over " << columns << " columns\n";
  }
}

TEST(Renderer, StripeCentreIsRightThroughLensDistortion) {
  SensorParts parts = testing::SmallTestSensor().parts();
  parts.camera = PinholeCamera(parts.camera.width(), parts.camera.height(), parts.camera.camera_matrix(),
                               {-0.25, 0.12, 1e-3, -5e-4, 0.0});
  const Sensor sensor = Sensor::FromParts(parts);
  const SimulationCase plane = BuildBuiltinScene("plane", sensor, {{"angle", "20"}});
  int columns = 0;
  const double worst = WorstCentreError(sensor, plane.views[0].scene, GeometryOnly(), &columns);
  EXPECT_GT(columns, 5 * 400);
  EXPECT_LT(worst, 0.05);
}

TEST(Renderer, SameSeedSameBytesOtherSeedOtherNoise) {
  const Sensor sensor = testing::SmallTestSensor();
  const SimulationCase scene = BuildBuiltinScene("gapflush", sensor, {{"albedo", "0.3"}});
  RenderOptions options;
  options.camera.speckle_contrast = 0.5;
  options.camera.jitter = true;
  const Renderer renderer(sensor, scene.views[0].scene, options);
  const RenderedFrame a = renderer.Render(11, true), b = renderer.Render(11, true), c = renderer.Render(12, true);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.laser_off, b.laser_off, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_L1), 1000.0);
  EXPECT_GT(cv::norm(a.image, a.laser_off, cv::NORM_L1), 1000.0) << "laser-off noise is independent";
}

TEST(Renderer, NoiseHasTheRequestedStatistics) {
  const Sensor sensor = testing::SmallTestSensor();
  Scene scene;
  Material grey;
  grey.albedo = Eigen::Vector3d::Constant(0.5);
  scene.primitives.push_back(Primitive::Rectangle("wall", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 220)), 500, 500, grey));
  scene.ambient = 0.4;
  RenderOptions options;
  options.laser.on = false;
  options.camera.blur_sigma_px = 0.0;
  options.camera.bits = 16;
  options.camera.full_well_electrons = 10000;
  options.camera.read_noise_electrons = 20;
  options.camera.gain = 2.0;
  const cv::Mat image = Renderer(sensor, scene, options).Render(5).image;
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  const double full = 65535.0, signal = 0.5 * 0.4;
  EXPECT_NEAR(mean[0] / full, 2.0 * signal, 0.002);
  // Shot noise √(0.2 · 10000) e⁻ and read noise 20 e⁻, amplified by the gain.
  const double expected = 2.0 * std::sqrt(signal * 10000 + 20 * 20) / 10000;
  EXPECT_NEAR(stddev[0] / full / expected, 1.0, 0.03);
}

TEST(Renderer, EightBitOutputSaturates) {
  const Sensor sensor = testing::SmallTestSensor();
  const SimulationCase scene = BuildBuiltinScene("plane", sensor, {{"angle", "0"}, {"albedo", "1"}});
  RenderOptions options;
  options.camera.gain = 6.0;
  const cv::Mat image = Renderer(sensor, scene.views[0].scene, options).Render(1).image;
  EXPECT_EQ(image.type(), CV_8UC1);
  double max_value;
  cv::minMaxLoc(image, nullptr, &max_value);
  EXPECT_EQ(max_value, 255.0);
}

TEST(Renderer, ColourImagesShowARedLaserInTheRedChannel) {
  const Sensor sensor = testing::SmallTestSensor();
  const SimulationCase scene = BuildBuiltinScene("plane", sensor, {{"angle", "0"}});
  RenderOptions options = RenderOptions::Ideal();
  options.camera.colour = true;
  const RenderedFrame frame = Renderer(sensor, scene.views[0].scene, options).Render(1, true);
  ASSERT_EQ(frame.image.type(), CV_16UC3);
  cv::Mat difference;
  cv::subtract(frame.image, frame.laser_off, difference, cv::noArray(), CV_32FC3);
  const cv::Scalar sum = cv::sum(difference);
  EXPECT_GT(sum[2], 5.0 * sum[1]);  // BGR: red ≫ green
  EXPECT_GT(sum[2], 5.0 * sum[0]);
}

TEST(Renderer, RejectsInvalidOptions) {
  const Sensor sensor = testing::SmallTestSensor();
  Scene scene;
  RenderOptions options;
  options.camera.supersampling = 0;
  EXPECT_THROW(Renderer(sensor, scene, options), Error);
  options = RenderOptions();
  options.camera.bits = 9;
  EXPECT_THROW(Renderer(sensor, scene, options), Error);
  options = RenderOptions();
  options.laser.sheet_sigma_mm = 0;
  EXPECT_THROW(Renderer(sensor, scene, options), Error);
}

}  // namespace
}  // namespace monosl::sim
