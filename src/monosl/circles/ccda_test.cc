#include "monosl/circles/ccda.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "monosl/circles/circle_geometry.h"
#include "monosl/core/error.h"
#include "monosl/core/units.h"
#include "monosl/sim/flat_image.h"
#include "monosl/sim/flat_scenes.h"

namespace monosl::circles {
namespace {

TEST(CircleGeometry, ThreePointsAndLeastSquaresRecoverAnExactCircle) {
  const Eigen::Vector2d centre(40.25, -12.5);
  const double r = 17.3;
  auto at = [&](double deg) -> Eigen::Vector2d { return centre + r * Eigen::Vector2d(std::cos(deg * kRadPerDeg), std::sin(deg * kRadPerDeg)); };
  const auto three = CircleThroughThreePoints(at(10), at(100), at(250));
  ASSERT_TRUE(three);
  EXPECT_NEAR((three->centre - centre).norm(), 0.0, 1e-9);
  EXPECT_NEAR(three->radius, r, 1e-9);
  EXPECT_FALSE(CircleThroughThreePoints({0, 0}, {1, 1}, {2, 2}));  // collinear

  std::vector<Eigen::Vector2d> arc;
  for (double a = 30; a <= 120; a += 3) arc.push_back(at(a));  // a quarter arc only
  double rms = 1;
  const auto fit = FitCircle(arc, &rms);
  ASSERT_TRUE(fit);
  EXPECT_NEAR((fit->centre - centre).norm(), 0.0, 1e-6);
  EXPECT_NEAR(fit->radius, r, 1e-6);
  EXPECT_LT(rms, 1e-6);
}

TEST(CircleGeometry, MidpointCircleHasEachPixelOnceOnTheRim) {
  for (double r : {1.0, 5.0, 12.0, 40.0}) {
    const auto pixels = MidpointCircle({100, 50}, r);
    std::set<std::pair<int, int>> unique;
    for (const auto& p : pixels) {
      unique.insert({p.x(), p.y()});
      EXPECT_NEAR(std::hypot(p.x() - 100, p.y() - 50), r, 0.75) << r;
    }
    EXPECT_EQ(unique.size(), pixels.size()) << r;
    EXPECT_NEAR(static_cast<double>(pixels.size()), 4 * std::sqrt(2.0) * r, 0.1 * r + 4) << r;  // 8 octants of r/√2 pixels
  }
}

TEST(CircleGeometry, DouglasPeuckerKeepsTheCornersOfASquare) {
  std::vector<Eigen::Vector2d> square;
  for (int i = 0; i < 20; ++i) square.emplace_back(i, 0);
  for (int i = 0; i < 20; ++i) square.emplace_back(20, i);
  for (int i = 20; i > 0; --i) square.emplace_back(i, 20);
  for (int i = 20; i > 0; --i) square.emplace_back(0, i);
  const std::vector<int> corners = DouglasPeuckerClosed(square, 1.0);
  ASSERT_EQ(corners.size(), 4u);
  for (int c : corners) {
    const Eigen::Vector2d p = square[c];
    EXPECT_TRUE((p.x() == 0 || p.x() == 20) && (p.y() == 0 || p.y() == 20)) << p.transpose();
  }
}

sim::FlatShape Disc(const Eigen::Vector2d& centre, double r, const Eigen::Vector3d& colour) {
  sim::FlatShape s;
  s.centre = centre;
  s.half_size = Eigen::Vector2d(r, r);
  s.colour = colour;
  return s;
}

cv::Mat Render(const std::vector<sim::FlatShape>& shapes, double noise = 2.0, int width = 320, int height = 240) {
  sim::FlatPicture picture;
  picture.width = width;
  picture.height = height;
  picture.shapes = shapes;
  sim::FlatCamera camera;
  camera.noise_sigma = noise;
  return sim::RenderFlat(picture, camera, 7);
}

const Circle* Nearest(const std::vector<Circle>& found, const Eigen::Vector2d& centre) {
  const Circle* best = nullptr;
  for (const Circle& c : found) {
    if (!best || (c.centre - centre).norm() < (best->centre - centre).norm()) best = &c;
  }
  return best;
}

TEST(CircleDetector, WholeCircleToAHundredthOfItsRadius) {
  const Eigen::Vector2d centre(150.37, 101.81);
  const std::vector<Circle> found = CircleDetector().Detect(Render({Disc(centre, 31.4, {0.9, 0.9, 0.9})}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].centre - centre).norm(), 0.1);
  EXPECT_NEAR(found[0].radius, 31.4, 0.1);
  EXPECT_TRUE(found[0].complete);
  EXPECT_GT(found[0].score, 0.95);
}

TEST(CircleDetector, PartlyHiddenCircleFromItsArcs) {
  const Eigen::Vector2d centre(160.2, 118.6);
  sim::FlatShape board;
  board.kind = sim::FlatShape::Kind::kRectangle;
  board.centre = centre + Eigen::Vector2d(45, 0);  // covers the right ~40 % of the rim
  board.half_size = Eigen::Vector2d(35, 60);
  board.colour = Eigen::Vector3d(0.15, 0.15, 0.15);
  const std::vector<Circle> found = CircleDetector().Detect(Render({Disc(centre, 40, {0.85, 0.8, 0.9}), board}));
  const Circle* c = Nearest(found, centre);
  ASSERT_NE(c, nullptr);
  EXPECT_LT((c->centre - centre).norm(), 0.3);
  EXPECT_NEAR(c->radius, 40.0, 0.3);
  EXPECT_FALSE(c->complete);
  EXPECT_LT(c->score, 0.8);  // the hidden part of the rim does not count
}

TEST(CircleDetector, NoisyImage) {
  const Eigen::Vector2d centre(120.5, 130.25);
  const std::vector<Circle> found = CircleDetector().Detect(Render({Disc(centre, 22, {0.05, 0.05, 0.05})}, 8.0));
  const Circle* c = Nearest(found, centre);
  ASSERT_NE(c, nullptr);
  EXPECT_LT((c->centre - centre).norm(), 0.4);
  EXPECT_NEAR(c->radius, 22.0, 0.4);
}

TEST(CircleDetector, EllipsesAndSquaresAreNotCircles) {
  sim::FlatShape ellipse = Disc({100, 120}, 40, {0.9, 0.9, 0.9});
  ellipse.half_size = Eigen::Vector2d(40, 26);  // axis ratio 0.65
  ellipse.angle_deg = 30;
  sim::FlatShape square;
  square.kind = sim::FlatShape::Kind::kRectangle;
  square.centre = Eigen::Vector2d(240, 120);
  square.half_size = Eigen::Vector2d(7, 7);
  square.angle_deg = 20;
  square.colour = Eigen::Vector3d(0.95, 0.95, 0.95);
  EXPECT_TRUE(CircleDetector().Detect(Render({ellipse, square})).empty());
}

// Ellipses flatter than a round object seen a little from the side (axis
// ratio 0.85 and 0.89) right beside a true circle of the same size and
// colour: only the circle is one, and its rim measures round.
TEST(CircleDetector, NearlyRoundEllipseBesideACircleIsNotTaken) {
  const Eigen::Vector2d centre(80.3, 120.6);
  const Eigen::Vector3d colour(0.85, 0.85, 0.85);
  sim::FlatShape flatter = Disc({160, 120}, 30, colour);
  flatter.half_size = Eigen::Vector2d(30, 25.5);  // 0.85
  flatter.angle_deg = 20;
  sim::FlatShape rounder = Disc({245, 120}, 30, colour);
  rounder.half_size = Eigen::Vector2d(30, 26.7);  // 0.89
  rounder.angle_deg = 75;
  const std::vector<Circle> found = CircleDetector().Detect(Render({Disc(centre, 30, colour), flatter, rounder}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].centre - centre).norm(), 0.15);
  EXPECT_GT(found[0].axis_ratio, 0.99);
  // Without the ellipse test, what is found on an ellipse measures its flattening.
  CircleOptions lenient;
  lenient.min_axis_ratio = 0.0;
  const std::vector<Circle> all = CircleDetector(lenient).Detect(Render({Disc(centre, 30, colour), flatter, rounder}));
  for (const auto& [shape, ratio] : {std::pair{flatter, 0.85}, std::pair{rounder, 0.89}}) {
    const Circle* on = Nearest(all, shape.centre);
    if (on && (on->centre - shape.centre).norm() < 3.0) EXPECT_NEAR(on->axis_ratio, ratio, 0.03);
  }
}

TEST(CircleDetector, RegionOfInterestKeepsImageCoordinates) {
  const Eigen::Vector2d a(80.4, 90.6), b(230.7, 140.2);
  const cv::Mat image = Render({Disc(a, 25, {0.9, 0.9, 0.9}), Disc(b, 25, {0.9, 0.9, 0.9})});
  const std::vector<Circle> found = CircleDetector().Detect(image, cv::Rect(180, 80, 110, 120));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].centre - b).norm(), 0.15);
}

TEST(CircleDetector, SimulatedClutterScenes) {
  // Five 640×480 scenes of the `circles` benchmark family (other seeds than the benchmark's).
  int expected = 0, hits = 0, false_positives = 0;
  const CircleDetector detector;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const sim::FlatSimulation s = sim::BuildFlatScene("circles", {}, seed);
    const std::vector<Circle> found = detector.Detect(s.images[0]);
    std::vector<bool> used(found.size(), false);
    for (const auto& t : s.truth["circles"]) {
      const Eigen::Vector2d centre(t["x"].get<double>(), t["y"].get<double>());
      for (size_t i = 0; i < found.size(); ++i) {
        if (!used[i] && (found[i].centre - centre).norm() <= 1.0) {
          used[i] = true;
          hits += t["expected"].get<bool>();
          break;
        }
      }
      expected += t["expected"].get<bool>();
    }
    for (size_t i = 0; i < found.size(); ++i) false_positives += !used[i];
  }
  const double recall = static_cast<double>(hits) / expected, precision = static_cast<double>(hits) / (hits + false_positives);
  EXPECT_GE(recall, 0.9);
  EXPECT_GE(precision, 0.9);
}

TEST(CircleDetector, OpenCvSampleStuffJpg) {
  const cv::Mat image = cv::imread(std::string(MONOSL_OPENCV_SAMPLES) + "/stuff.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "opencv-doc's sample images are missing (scripts/install-deps installs them)";
  // Round objects seen a little from the side: their rims measure axis
  // ratios 0.91–0.98, and the default options take them.
  const std::vector<Circle> found = CircleDetector().Detect(image);
  // The centres OpenCV's own ellipse-detector test expects.
  for (const Eigen::Vector2d& expected : {Eigen::Vector2d(226.9, 57.2), Eigen::Vector2d(393.1, 187.0), Eigen::Vector2d(208.5, 307.5)}) {
    const Circle* c = Nearest(found, expected);
    ASSERT_NE(c, nullptr);
    EXPECT_LT((c->centre - expected).norm(), 3.0) << expected.transpose();
  }
}

TEST(CircleDetector, BadInputIsAClearError) {
  EXPECT_THROW(CircleDetector().Detect(cv::Mat()), Error);
  EXPECT_THROW(CircleDetector().Detect(cv::Mat::zeros(100, 100, CV_32F)), Error);
  CircleOptions bad;
  bad.min_radius_px = 50;
  bad.max_radius_px = 10;
  EXPECT_THROW(CircleDetector{bad}, Error);
  EXPECT_TRUE(CircleDetector().Detect(cv::Mat::zeros(100, 100, CV_8U)).empty());  // nothing to find is no error
}

}  // namespace
}  // namespace monosl::circles
