#include "monosl/stripe/extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/testing/synthetic_stripes.h"
#include "monosl/testing/rendered_scene.h"

namespace monosl::stripe {
namespace {

using namespace monosl::testing;

// RMS error of an estimator on synthetic stripes of σ 1.5 px and A/σ 50,
// and the worst end error along the stripes.
void SyntheticErrors(Estimator estimator, double* rms, double* bias, double* worst_end) {
  std::vector<SyntheticLine> lines;
  for (int k = 0; k < 3; ++k) {
    SyntheticLine l;
    l.y0 = 40.0 + 60.0 * k + 0.37 * k;
    l.slope = 0.01 * (k - 1);
    l.x_start = 20.25 + 3.3 * k;
    l.x_end = 300.6 - 2.1 * k;
    l.amplitude = 5000.0;
    l.sigma = 1.5;
    lines.push_back(l);
  }
  const cv::Mat image = MakeSyntheticStripes(320, 200, lines, 1000.0, 100.0, 7);
  StripeOptions options;
  options.estimator = estimator;
  const StripeResult result = StripeExtractor(options).Extract(image);
  ASSERT_EQ(result.pieces.size(), 3u);
  EXPECT_EQ(result.direction, StripeDirection::kAcross) << "detected";
  double sum2 = 0, sum = 0;
  int n = 0;
  *worst_end = 0;
  for (size_t k = 0; k < 3; ++k) {
    const StripePiece& p = result.pieces[k];
    for (const StripePoint& s : p.points) {
      if (s.pixel.x() < lines[k].x_start + 6 || s.pixel.x() > lines[k].x_end - 6) continue;
      const double e = s.pixel.y() - lines[k].CentreAt(s.pixel.x());
      sum2 += e * e;
      sum += e;
      ++n;
    }
    *worst_end = std::max({*worst_end, std::abs(p.ends[0].x() - lines[k].x_start), std::abs(p.ends[1].x() - lines[k].x_end)});
  }
  *rms = std::sqrt(sum2 / n);
  *bias = sum / n;
}

TEST(StripeExtractor, EstimatorsAgainstTheCramerRaoBound) {
  const double bound = CentreCramerRaoBound(1.5, 50.0);  // per column
  struct Case {
    Estimator estimator;
    double limit;  // × the bound
  };
  for (const Case c : {Case{Estimator::kSteger, 1.5}, Case{Estimator::kCentreOfMass, 2.5}, Case{Estimator::kGaussian3, 3.0}}) {
    double rms = 0, bias = 0, worst_end = 0;
    SyntheticErrors(c.estimator, &rms, &bias, &worst_end);
    EXPECT_LT(rms, c.limit * bound) << ToString(c.estimator);
    EXPECT_LT(std::abs(bias), 0.01) << ToString(c.estimator);
    EXPECT_LT(worst_end, 0.3) << ToString(c.estimator);
  }
}

TEST(StripeExtractor, MatchesSimulatorTruthOnAGapAndFlushSpecimen) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions options;
  options.laser.sheet_sigma_mm = 0.15;
  options.camera.supersampling = 3;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"gap", "5"}, {"flush", "1.0"}}, options);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  EXPECT_EQ(result.status, StripeStatus::kOk) << result.reason;
  int panel_pieces = 0;
  double sum2 = 0;
  int n = 0;
  for (const StripePiece& piece : result.pieces) {
    ASSERT_GE(piece.plane, 0);
    const sim::TruthPiece* truth = TruthFor(piece, scene.truth, piece.plane);
    ASSERT_NE(truth, nullptr) << "a piece of plane " << piece.plane << " lies on no true stripe";
    const std::string surface = scene.simulation.views[0].scene.primitives[truth->points[truth->points.size() / 2].primitive].name;
    if (surface == "floor") continue;
    ++panel_pieces;
    for (const StripePoint& p : piece.points) {
      const double y = TruthRowAt(*truth, p.pixel.x());
      if (std::isnan(y) || p.pixel.x() < truth->points.front().pixel.x() + 4 || p.pixel.x() > truth->points.back().pixel.x() - 4) continue;
      sum2 += (p.pixel.y() - y) * (p.pixel.y() - y);
      ++n;
    }
    // The panels end at the joint. The reference piece's right end is its
    // panel's corner. The measured panel's wall faces the laser and the
    // camera sees it obliquely: its stripe begins at the wall's foot and
    // climbs to the corner, so the light ends between the two.
    if (surface == "reference_top") {
      EXPECT_LT(std::abs(piece.ends[1].x() - truth->points.back().pixel.x()), 0.3) << "plane " << piece.plane;
    } else {
      const sim::Scene& s = scene.simulation.views[0].scene;
      double corner = NAN;
      for (const sim::TruthPoint& t : truth->points) {
        if (s.primitives[t.primitive].name == "measured_top") {
          corner = t.pixel.x();
          break;
        }
      }
      EXPECT_GT(piece.ends[0].x(), truth->points.front().pixel.x() - 0.3) << "plane " << piece.plane;
      EXPECT_LT(piece.ends[0].x(), corner + 0.3) << "plane " << piece.plane;
    }
  }
  EXPECT_EQ(panel_pieces, 10);
  EXPECT_LT(std::sqrt(sum2 / n), 0.05);
}

TEST(StripeExtractor, StripesDownTheImage) {
  SensorDesign design;
  design.image_width = 486;
  design.image_height = 648;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  design.direction = StripeDirection::kDown;
  design.line_count = 3;
  const Sensor sensor = DesignSensor(design);
  sim::RenderOptions options;
  options.laser.sheet_sigma_mm = 0.15;
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "20"}, {"axis", "90"}}, options);
  for (const Sensor* s : {&sensor, static_cast<const Sensor*>(nullptr)}) {
    SCOPED_TRACE(s ? "with the sensor" : "direction detected");
    const StripeResult result = StripeExtractor({}, s).Extract(scene.frame.image, scene.frame.laser_off);
    EXPECT_EQ(result.direction, StripeDirection::kDown);
    ASSERT_EQ(result.pieces.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      const StripePiece& p = result.pieces[k];
      EXPECT_GT(p.points.back().pixel.y() - p.points.front().pixel.y(), 500.0) << "runs down";
      if (s) {
        EXPECT_EQ(p.plane, static_cast<int>(k));
      }
      // Compare with the truth: per row, the true column.
      const sim::TruthPiece& truth = scene.truth[k];
      double worst = 0;
      for (size_t i = 0; i < p.points.size(); i += 7) {
        for (size_t j = 1; j < truth.points.size(); ++j) {
          const Eigen::Vector2d a = truth.points[j - 1].pixel, b = truth.points[j].pixel;
          const double y = p.points[i].pixel.y();
          if (y >= std::min(a.y(), b.y()) && y <= std::max(a.y(), b.y()) && a.y() != b.y()) {
            worst = std::max(worst, std::abs(p.points[i].pixel.x() - (a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))));
            break;
          }
        }
      }
      EXPECT_LT(worst, 0.15);
    }
  }
}

TEST(StripeExtractor, ColourAnd16BitImagesWithABackground) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions options;
  options.camera.colour = true;
  options.camera.bits = 12;
  options.laser.sheet_sigma_mm = 0.15;
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "10"}, {"texture", "0.3"}}, options);
  ASSERT_EQ(scene.frame.image.type(), CV_16UC3);
  for (LaserColour colour : {LaserColour::kAuto, LaserColour::kRed, LaserColour::kWhite}) {
    StripeOptions o;
    o.laser_colour = colour;
    const StripeResult result = StripeExtractor(o, &sensor).Extract(scene.frame.image, scene.frame.laser_off);
    EXPECT_EQ(result.status, StripeStatus::kOk);
    ASSERT_EQ(result.pieces.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(result.pieces[k].plane, k);
  }
  // The blue channel holds little of a red laser's light; the automatic choice takes the red.
  StripeOptions red, blue;
  red.laser_colour = LaserColour::kRed;
  blue.laser_colour = LaserColour::kBlue;
  const StripeResult in_red = StripeExtractor(red, &sensor).Extract(scene.frame.image, scene.frame.laser_off);
  const StripeResult in_blue = StripeExtractor(blue, &sensor).Extract(scene.frame.image, scene.frame.laser_off);
  ASSERT_FALSE(in_red.pieces.empty());
  const double blue_light = in_blue.pieces.empty() ? 0.0 : in_blue.pieces[0].mean_intensity;
  EXPECT_LT(blue_light, 0.1 * in_red.pieces[0].mean_intensity);
}

// Length of the true stripes that the found points lie on (within 0.7 px), px.
double FoundLength(const StripeResult& result, const std::vector<sim::TruthPiece>& truth) {
  double found = 0;
  for (const sim::TruthPiece& t : truth) {
    for (size_t i = 1; i < t.points.size(); ++i) {
      const Eigen::Vector2d mid = 0.5 * (t.points[i - 1].pixel + t.points[i].pixel);
      bool hit = false;
      for (const StripePiece& p : result.pieces)
        for (const StripePoint& q : p.points) hit = hit || (q.pixel - mid).norm() < 0.7;
      if (hit) found += (t.points[i].pixel - t.points[i - 1].pixel).norm();
    }
  }
  return found;
}

// A red line across a white-and-black chessboard in warm room light, no
// laser-off image, a colour camera without a filter: the paper is nearly as
// bright as the line in the red channel. The line's colour, not its
// brightness, finds it, and the colour is found by itself.
TEST(StripeExtractor, RedLineOnAChessboardInRoomLight) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o;
  o.camera.colour = true;
  o.camera.speckle_contrast = 0.2;
  o.laser.power = 0.35;
  const RenderedScene scene = RenderScene(sensor, "calib_chessboard",
                                          {{"laser", "on"}, {"poses", "1"}, {"ambient", "0.6"}, {"ambient_colour", "1,0.85,0.7"},
                                           {"black_albedo", "0.12"}},
                                          o);
  double truth_length = 0;
  for (const sim::TruthPiece& t : scene.truth)
    for (size_t i = 1; i < t.points.size(); ++i) truth_length += (t.points[i].pixel - t.points[i - 1].pixel).norm();
  ASSERT_GT(truth_length, 500.0);
  const StripeResult by_colour = StripeExtractor().Extract(scene.frame.image);
  EXPECT_EQ(by_colour.laser_colour, LaserColour::kRed);
  EXPECT_EQ(by_colour.status, StripeStatus::kOk) << by_colour.reason;
  // The white squares hold about half the line; what is found lies on it.
  const double found = FoundLength(by_colour, scene.truth);
  EXPECT_GT(found, 0.4 * truth_length);
  size_t points = 0;
  for (const StripePiece& p : by_colour.pieces) points += p.points.size();
  EXPECT_GT(found, 0.9 * points) << "points off the line";
  // By brightness alone the paper drowns the line.
  StripeOptions brightness;
  brightness.laser_colour = LaserColour::kWhite;
  EXPECT_LT(FoundLength(StripeExtractor(brightness).Extract(scene.frame.image), scene.truth), 0.5 * found);
}

TEST(StripeExtractor, PolynomialSmoothingReducesNoiseOnAStraightStripe) {
  SyntheticLine line;
  line.y0 = 60.3;
  line.slope = 0.02;
  line.amplitude = 2000;
  line.sigma = 1.5;
  const cv::Mat image = MakeSyntheticStripes(400, 120, {line}, 500.0, 100.0, 3);
  StripeOptions raw, smooth;
  smooth.polynomial_degree = 2;
  auto rms = [&](const StripeOptions& o) {
    const StripeResult r = StripeExtractor(o).Extract(image);
    double sum2 = 0;
    for (const StripePoint& p : r.pieces.at(0).points) sum2 += std::pow(p.pixel.y() - line.CentreAt(p.pixel.x()), 2);
    return std::sqrt(sum2 / r.pieces.at(0).points.size());
  };
  EXPECT_LT(rms(smooth), 0.5 * rms(raw));
}

// The moving search window (thesis eq. 5-1, 5-2) holds the stripes and
// leaves out a bright patch far from them.
TEST(StripeExtractor, RoiHoldsTheStripesAndLeavesOutRemoteLight) {
  std::vector<SyntheticLine> lines;
  for (int k = 0; k < 3; ++k) {
    SyntheticLine l;
    l.y0 = 200.0 + 40.0 * k;
    l.x_start = 150;
    l.x_end = 500;
    l.amplitude = 3000;
    lines.push_back(l);
  }
  cv::Mat image = MakeSyntheticStripes(640, 480, lines, 500.0, 30.0, 5);
  cv::circle(image, cv::Point(40, 20), 8, cv::Scalar(4000), -1);  // a lamp in the corner
  const StripeResult result = StripeExtractor().Extract(image);
  EXPECT_TRUE(result.roi.contains(cv::Point(150, 200)) && result.roi.contains(cv::Point(499, 280)));
  EXPECT_FALSE(result.roi.contains(cv::Point(40, 20)));
  EXPECT_LT(result.roi.area(), 0.6 * image.total());
  EXPECT_EQ(result.pieces.size(), 3u);
  StripeOptions no_roi;
  no_roi.use_roi = false;
  EXPECT_EQ(StripeExtractor(no_roi).Extract(image).roi, cv::Rect(0, 0, 640, 480));
}

// The thesis's threshold (the brightest 5–10 % of the ROI pass) with the
// removal of small regions (eq. 5-3) finds the same stripes on a clean image.
TEST(StripeExtractor, ThesisThresholdRule) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions options;
  options.laser.sheet_sigma_mm = 0.15;
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "15"}}, options);
  StripeOptions thesis;
  thesis.threshold_rule = ThresholdRule::kThesis;
  thesis.bright_fraction = 0.05;
  thesis.min_region_area_px = 40;
  const StripeResult result = StripeExtractor(thesis, &sensor).Extract(scene.frame.image, scene.frame.laser_off);
  ASSERT_EQ(result.pieces.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(result.pieces[k].plane, k);
}

TEST(StripeExtractor, RejectsUnusableImages) {
  const Sensor sensor = testing::SmallTestSensor();
  const StripeExtractor extractor({}, &sensor);
  try {
    extractor.Extract(cv::Mat(100, 120, CV_8U, cv::Scalar(0)));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the image is 120×100 but the sensor's camera is 648×486"), std::string::npos);
  }
  EXPECT_THROW(StripeExtractor().Extract(cv::Mat()), Error);
  EXPECT_THROW(StripeExtractor().Extract(cv::Mat(10, 10, CV_32F)), Error);
  EXPECT_THROW(StripeExtractor().Extract(cv::Mat(10, 10, CV_8U), cv::Mat(10, 11, CV_8U)), Error);
  StripeOptions bad;
  bad.max_jump_px = 0;
  EXPECT_THROW(StripeExtractor{bad}, Error);
}

}  // namespace
}  // namespace monosl::stripe

namespace monosl::stripe {
namespace {

TEST(StripeExtractor, LeavesTheCallersImagesAlone) {
  SyntheticLine line;
  line.y0 = 50;
  const cv::Mat image = MakeSyntheticStripes(200, 100, {line}, 300.0, 10.0, 1);
  const cv::Mat background(image.size(), image.type(), cv::Scalar(250));
  const cv::Mat before = image.clone();
  StripeExtractor().Extract(image, background);
  EXPECT_EQ(cv::norm(image, before, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace monosl::stripe

namespace monosl::stripe {
namespace {

// Two sloping lines, one clipped for all its length (its peak ten times the
// clip level), one not: the clipped line's centres are as true as the
// other's, and the result says which share of the stripe points is clipped.
TEST(StripeExtractor, ClippedLineCentresAndTheirShare) {
  SyntheticLine clipped, clear;
  clipped.y0 = 80.5;
  clipped.slope = 0.031;
  clipped.amplitude = 2400;
  clear.y0 = 200.25;
  clear.slope = 0.031;
  clear.amplitude = 120;
  for (SyntheticLine* l : {&clipped, &clear}) {
    l->x_start = 20;
    l->x_end = 620;
    l->sigma = 1.6;
  }
  const cv::Mat image = MakeSyntheticStripes(640, 300, {clipped, clear}, 12.0, 2.0, 5, CV_8U);
  StripeOptions o;
  o.direction = StripeDirection::kAcross;
  const StripeResult r = StripeExtractor(o).Extract(image);
  ASSERT_EQ(r.status, StripeStatus::kOk) << r.reason;
  double worst[2] = {0, 0};
  size_t counts[2] = {0, 0}, saturated[2] = {0, 0};
  for (const StripePiece& p : r.pieces) {
    for (const StripePoint& q : p.points) {
      const int k = std::abs(q.pixel.y() - clipped.CentreAt(q.pixel.x())) < 5 ? 0 : 1;
      const SyntheticLine& line = k == 0 ? clipped : clear;
      worst[k] = std::max(worst[k], std::abs(q.pixel.y() - line.CentreAt(q.pixel.x())));
      ++counts[k];
      saturated[k] += q.saturated;
    }
  }
  EXPECT_GT(counts[0], 550u);
  EXPECT_GT(counts[1], 550u);
  EXPECT_EQ(saturated[0], counts[0]);
  EXPECT_EQ(saturated[1], 0u);
  EXPECT_LT(worst[0], 0.1) << "clipped line";
  EXPECT_LT(worst[1], 0.2) << "clear line, noise σ 2 at amplitude 120";
  EXPECT_NEAR(r.saturated_fraction, static_cast<double>(counts[0]) / (counts[0] + counts[1]), 1e-9);
  EXPECT_NEAR(r.saturated_fraction, 0.5, 0.05);
}

}  // namespace
}  // namespace monosl::stripe

namespace monosl::stripe {
namespace {

// A saturated band of glare (a room light mirrored in the paint) across two
// lines: its clipped columns hold no stripe, however the line's own clipped
// core would be told apart, so the lines are interrupted there; either side
// they are found as before, and nothing is found in the band.
TEST(StripeExtractor, SaturatedBandInterruptsTheLines) {
  std::vector<SyntheticLine> lines(2);
  lines[0].y0 = 100.3;
  lines[1].y0 = 190.6;
  for (SyntheticLine& l : lines) {
    l.slope = 0.02;
    l.x_start = 20;
    l.x_end = 620;
    l.amplitude = 150;
    l.sigma = 1.6;
  }
  cv::Mat image = MakeSyntheticStripes(640, 300, lines, 12.0, 2.0, 9, CV_8U);
  const int band_from = 300, band_to = 345;
  image.colRange(band_from, band_to + 1).setTo(255);
  StripeOptions o;
  o.direction = StripeDirection::kAcross;
  const StripeResult r = StripeExtractor(o).Extract(image);
  ASSERT_EQ(r.status, StripeStatus::kOk) << r.reason;
  int in_band = 0, on_lines = 0;
  for (const StripePiece& p : r.pieces) {
    for (const StripePoint& q : p.points) {
      if (q.pixel.x() >= band_from - 0.5 && q.pixel.x() <= band_to + 0.5) ++in_band;
      for (const SyntheticLine& l : lines) on_lines += std::abs(q.pixel.y() - l.CentreAt(q.pixel.x())) < 0.3;
    }
  }
  EXPECT_EQ(in_band, 0);
  EXPECT_GT(on_lines, 2 * (600 - (band_to - band_from + 1)) - 40);
}

}  // namespace
}  // namespace monosl::stripe
