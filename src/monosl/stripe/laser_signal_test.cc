#include "monosl/stripe/laser_signal.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "monosl/stripe/extractor.h"
#include "monosl/testing/rendered_scene.h"

namespace monosl::stripe {
namespace {

using namespace monosl::testing;

// A colour frame whose laser channel (red) holds a mono frame and whose other channels are dark.
cv::Mat RedOnly(const cv::Mat& mono, int channels) {
  std::vector<cv::Mat> planes(channels, cv::Mat::zeros(mono.size(), mono.type()));
  planes[2] = mono;
  cv::Mat out;
  cv::merge(planes, out);
  return out;
}

// An RGGB mosaic of twice the size whose red sites hold a mono frame, the other sites dark.
cv::Mat RedSites(const cv::Mat& mono) {
  cv::Mat raw = cv::Mat::zeros(2 * mono.rows, 2 * mono.cols, mono.type());
  for (int y = 0; y < mono.rows; ++y) {
    for (int x = 0; x < mono.cols; ++x) raw.at<uint8_t>(2 * y, 2 * x) = mono.at<uint8_t>(y, x);
  }
  return raw;
}

cv::Mat Wide(const cv::Mat& m) {
  cv::Mat out;
  m.convertTo(out, CV_MAKETYPE(CV_16U, m.channels()), 256.0);
  return out;
}

struct Point {
  double x, y;
};

// Every centre of a result, mapped by `to_mono` into the mono frame, in order.
template <typename Map>
std::vector<Point> Centres(const StripeResult& r, Map to_mono) {
  std::vector<Point> out;
  for (const StripePiece& p : r.pieces)
    for (const StripePoint& q : p.points) out.push_back(to_mono(q.pixel));
  std::sort(out.begin(), out.end(), [](const Point& a, const Point& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  return out;
}

// Every format that carries the same light as an 8-bit mono frame gives its
// stripe centres: an RGB(A) or Bayer frame whose laser sites hold the mono
// values, a 16-bit frame holding them ×256. Without a laser-off frame a
// colour frame's light is its chromatic contrast, whose profiles are closed
// across the stripes (LaserSignal): there the colour formats give one
// another's centres, and the mono frame's within the closing's effect.
TEST(LaserSignal, EveryFormatGivesTheCentresOfTheMonoFrame) {
  const Sensor sensor = SmallTestSensor();
  sim::RenderOptions options;
  options.camera.speckle_contrast = 0.2;
  options.laser.power = 0.6;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"gap", "3"}, {"flush", "0.5"}}, options);
  const cv::Mat& on = scene.frame.image;
  const cv::Mat& off = scene.frame.laser_off;
  double brightest = 0;
  cv::minMaxLoc(on, nullptr, &brightest);
  ASSERT_LT(brightest, 0.95 * 255) << "below saturation, where a colour frame's core is closed";

  StripeOptions o;
  o.direction = StripeDirection::kAcross;
  StripeOptions red = o;
  red.laser_colour = LaserColour::kRed;
  StripeOptions bayer = red;
  bayer.bayer = BayerPattern::kRGGB;
  auto same = [](const Eigen::Vector2d& p) { return Point{p.x(), p.y()}; };
  auto worst_difference = [](const std::vector<Point>& a, const std::vector<Point>& b) {
    double worst = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max({worst, std::abs(a[i].x - b[i].x), std::abs(a[i].y - b[i].y)});
    return worst;
  };
  auto from_sites = [](const Eigen::Vector2d& p) { return Point{p.x() / 2, p.y() / 2}; };  // red sites at even pixels

  struct Case {
    std::string name;
    cv::Mat image, background;
    const StripeOptions* options;
    bool mosaic;
  };
  for (bool with_off : {false, true}) {
    const cv::Mat mono_off = with_off ? off : cv::Mat();
    const StripeResult mono = StripeExtractor(o).Extract(on, mono_off);
    ASSERT_EQ(mono.status, StripeStatus::kOk) << mono.reason;
    const std::vector<Point> expected = Centres(mono, same);
    ASSERT_GT(expected.size(), 500u);
    auto maybe = [&](const cv::Mat& m) { return with_off ? m : cv::Mat(); };
    const std::vector<Case> cases = {
        {"mono 16-bit", Wide(on), maybe(Wide(off)), &o, false},
        {"BGR 8-bit", RedOnly(on, 3), maybe(RedOnly(off, 3)), &red, false},
        {"BGRA 8-bit", RedOnly(on, 4), maybe(RedOnly(off, 4)), &red, false},
        {"BGR 16-bit", Wide(RedOnly(on, 3)), maybe(Wide(RedOnly(off, 3))), &red, false},
        {"Bayer RGGB 8-bit", RedSites(on), maybe(RedSites(off)), &bayer, true},
        {"Bayer RGGB 16-bit", Wide(RedSites(on)), maybe(Wide(RedSites(off))), &bayer, true},
    };
    std::vector<Point> first_colour;  // the BGR frame's centres
    for (const Case& c : cases) {
      SCOPED_TRACE(c.name + (with_off ? ", with a laser-off frame" : ""));
      const StripeResult r = StripeExtractor(*c.options).Extract(c.image, c.background);
      const std::vector<Point> got = c.mosaic ? Centres(r, from_sites) : Centres(r, same);
      ASSERT_EQ(got.size(), expected.size());
      const bool chromatic = !with_off && c.options != &o;
      if (chromatic && first_colour.empty()) first_colour = got;
      EXPECT_LT(worst_difference(got, chromatic ? first_colour : expected), 0.01);
      EXPECT_LT(worst_difference(got, expected), chromatic ? 0.1 : 0.01);
    }
  }
}

// A laser bright enough to saturate every channel at its core, in a colour
// frame without a laser-off image: the colour shows only in the fringes, and
// the closed core still puts the centres on the line.
TEST(LaserSignal, SaturatedCoreOfAColourLine) {
  const Sensor sensor = SmallTestSensor();
  sim::RenderOptions options;
  options.camera.colour = true;
  options.laser.colour = Eigen::Vector3d(1.0, 0.6, 0.5);
  options.laser.power = 4.0;
  options.laser.sheet_sigma_mm = 0.15;
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "10"}}, options);
  std::vector<cv::Mat> planes;
  cv::split(scene.frame.image, planes);
  double blue_top = 0;
  cv::minMaxLoc(planes[0], nullptr, &blue_top);
  ASSERT_EQ(blue_top, 255.0) << "every channel saturates at the core";

  StripeOptions o;
  o.laser_colour = LaserColour::kRed;
  const StripeResult r = StripeExtractor(o, &sensor).Extract(scene.frame.image);
  ASSERT_EQ(r.status, StripeStatus::kOk) << r.reason;
  double sum2 = 0;
  int n = 0;
  for (const StripePiece& p : r.pieces) {
    const sim::TruthPiece* truth = TruthFor(p, scene.truth, p.plane);
    ASSERT_NE(truth, nullptr);
    for (const StripePoint& q : p.points) {
      const double row = TruthRowAt(*truth, q.pixel.x());
      if (std::isnan(row)) continue;
      sum2 += (q.pixel.y() - row) * (q.pixel.y() - row);
      ++n;
    }
  }
  ASSERT_GT(n, 500);
  EXPECT_LT(std::sqrt(sum2 / n), 0.3);
}

// A background that is a model of the scene made from the frame (an opening,
// nowhere above it) has no noise to take out and no negative half of a
// difference to keep: it is subtracted as it is, and the signal says it is
// one-sided. A camera's laser-off frame of the same noise is subtracted
// quietened and on a pedestal, its difference two-sided.
TEST(LaserSignal, AModelBackgroundIsSubtractedAsItIs) {
  cv::Mat frame(96, 128, CV_8UC1), laser_off(96, 128, CV_8UC1);
  cv::randn(frame, 40, 4);
  cv::randn(laser_off, 40, 4);
  frame.rowRange(47, 50).setTo(200);  // a stripe across
  cv::Mat model;
  cv::morphologyEx(frame, model, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, 15)));

  const LaserSignal over_model = PrepareLaserSignal(frame, model, LaserColour::kAuto, BayerPattern::kNone, false, BackgroundKind::kModel);
  cv::Mat expected;
  cv::subtract(frame, model, expected);
  EXPECT_EQ(cv::norm(over_model.signal, expected, cv::NORM_INF), 0.0);
  EXPECT_TRUE(over_model.clipped);

  const LaserSignal over_laser_off = PrepareLaserSignal(frame, laser_off, LaserColour::kAuto, BayerPattern::kNone, false);
  EXPECT_FALSE(over_laser_off.clipped);
  // Away from the stripe the difference sits on its pedestal (4 σ of the noise), its noise whole below it.
  cv::Mat away = over_laser_off.signal.rowRange(0, 40).clone().reshape(1, 1);
  cv::sort(away, away, cv::SORT_EVERY_ROW | cv::SORT_ASCENDING);
  const double median = away.at<uint8_t>(0, away.cols / 2), low = away.at<uint8_t>(0, away.cols / 50);
  EXPECT_NEAR(median, 16.0, 3.0);
  EXPECT_GT(low, 0.0) << "the difference's noise is not cut off at 0";
  EXPECT_LT(low, median - 4.0);
}

// The laser-off frame is quietened by its 3×3 median (of each Bayer site's
// own values) as it is subtracted: the signal is the frame minus the
// median-filtered laser-off frame (OpenCV's, border replicated) plus one
// pedestal, to the value, for 8- and 16-bit mono frames and the red sites
// of a mosaic.
TEST(LaserSignal, TheLaserOffFrameIsQuietenedByItsMedian) {
  cv::Mat frame(90, 122, CV_8UC1), laser_off(90, 122, CV_8UC1);
  cv::randn(frame, 120, 12);
  cv::randn(laser_off, 70, 12);
  for (const bool wide : {false, true}) {
    for (const BayerPattern bayer : {BayerPattern::kNone, BayerPattern::kRGGB}) {
      SCOPED_TRACE(std::string(wide ? "16-bit" : "8-bit") + (bayer == BayerPattern::kNone ? " mono" : " RGGB"));
      const cv::Mat on = wide ? Wide(frame) : frame, off = wide ? Wide(laser_off) : laser_off;
      const LaserSignal laser = PrepareLaserSignal(on, off, LaserColour::kRed, bayer, false);
      cv::Mat on_sites = on, off_sites = off;
      if (bayer != BayerPattern::kNone) {  // RGGB: red at even rows and columns
        cv::resize(on, on_sites, on.size() / 2, 0, 0, cv::INTER_NEAREST);
        cv::resize(off, off_sites, off.size() / 2, 0, 0, cv::INTER_NEAREST);
      }
      cv::Mat quiet;
      cv::medianBlur(off_sites, quiet, 3);
      cv::Mat pedestal;  // signal − (frame − quietened laser-off): one value everywhere
      cv::Mat signal32, on32, quiet32;
      laser.signal.convertTo(signal32, CV_32S);
      on_sites.convertTo(on32, CV_32S);
      quiet.convertTo(quiet32, CV_32S);
      pedestal = signal32 - on32 + quiet32;
      double lowest = 0, highest = 0;
      cv::minMaxLoc(pedestal, &lowest, &highest);
      EXPECT_EQ(lowest, highest);
      EXPECT_GT(lowest, 0.0);
    }
  }
}

}  // namespace
}  // namespace monosl::stripe
