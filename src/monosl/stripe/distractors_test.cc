// Detection against what is bright but is not the laser: saturating stray
// lights in only one of the laser-on and laser-off frames, a white glow
// beside a dim colour line, and the visibility rule's edge (docs/architecture.md,
// "What monosl finds"): a line whose contrast-to-noise is 5 over 60 px is
// found, one at 2 is honestly not.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>


#include "monosl/stripe/extractor.h"
#include "monosl/testing/synthetic_stripes.h"

namespace monosl::stripe {
namespace {

using namespace monosl::testing;

// Adds a round Gaussian glow (σ `sigma`, peak `peak` levels) to every channel of an 8-bit image, saturating.
void AddGlow(cv::Mat* image, cv::Point2d centre, double sigma, double peak) {
  for (int y = 0; y < image->rows; ++y) {
    uint8_t* row = image->ptr<uint8_t>(y);
    for (int x = 0; x < image->cols; ++x) {
      const double level = peak * std::exp(-0.5 * (std::pow(x - centre.x, 2) + std::pow(y - centre.y, 2)) / (sigma * sigma));
      if (level < 0.5) continue;
      for (int c = 0; c < image->channels(); ++c) {
        uint8_t& v = row[image->channels() * x + c];
        v = static_cast<uint8_t>(std::min(255.0, v + level));
      }
    }
  }
}

std::vector<SyntheticLine> Lines(int count, double first_row, double spacing, double x_start, double x_end, double amplitude) {
  std::vector<SyntheticLine> lines;
  for (int k = 0; k < count; ++k) {
    SyntheticLine l;
    l.y0 = first_row + spacing * k + 0.3 * k;
    l.slope = 0.015 * (k - 1);
    l.x_start = x_start;
    l.x_end = x_end;
    l.amplitude = amplitude;
    l.sigma = 1.5;
    lines.push_back(l);
  }
  return lines;
}

// Per true line, the length (px along x) of it that found centres cover
// within `tolerance_px`; `off_line`: found centres farther than that from every line,
// in pieces of at least `min_piece_points` centres.
std::vector<double> CoveredLengths(const StripeResult& r, const std::vector<SyntheticLine>& lines, double tolerance_px, int* off_line,
                                   size_t min_piece_points = 1) {
  std::vector<std::vector<bool>> covered(lines.size());
  for (size_t k = 0; k < lines.size(); ++k) covered[k].assign(4096, false);
  *off_line = 0;
  for (const StripePiece& p : r.pieces) {
    for (const StripePoint& s : p.points) {
      bool on = false;
      for (size_t k = 0; k < lines.size(); ++k) {
        if (s.pixel.x() < lines[k].x_start || s.pixel.x() > lines[k].x_end) continue;
        if (std::abs(s.pixel.y() - lines[k].CentreAt(s.pixel.x())) <= tolerance_px) {
          covered[k][static_cast<size_t>(std::lround(s.pixel.x()))] = true;
          on = true;
        }
      }
      if (!on && p.points.size() >= min_piece_points) ++*off_line;
    }
  }
  std::vector<double> lengths;
  for (const auto& c : covered) lengths.push_back(static_cast<double>(std::count(c.begin(), c.end(), true)));
  return lengths;
}

// A saturating lamp lights the laser-on frame only, over one of the lines;
// another lights the laser-off frame only. The difference holds a bright
// round blob and a hole: neither may take the threshold, the window or the
// colour from the lines.
TEST(StripeDistractors, StrayLightInTheLaserOnFrameOnly) {
  const std::vector<SyntheticLine> lines = Lines(3, 120.0, 60.0, 40.0, 600.0, 50.0);
  cv::Mat on = MakeSyntheticStripes(640, 400, lines, 40.0, 3.0, 11, CV_8U);
  cv::Mat off = MakeSyntheticStripes(640, 400, {}, 40.0, 3.0, 12, CV_8U);
  AddGlow(&on, {320, 180}, 18.0, 600.0);  // over the middle line
  AddGlow(&off, {520, 330}, 12.0, 600.0);
  const StripeResult r = StripeExtractor().Extract(on, off);
  ASSERT_EQ(r.status, StripeStatus::kOk) << r.reason;
  int off_line = 0;
  const std::vector<double> covered = CoveredLengths(r, lines, 1.0, &off_line);
  for (size_t k = 0; k < lines.size(); ++k) {
    // The lamp saturates about ±2.5 σ of the middle line: that much of it is lost, no more.
    EXPECT_GT(covered[k], (k == 1 ? 0.8 : 0.95) * (lines[k].x_end - lines[k].x_start)) << "line " << k;
  }
  EXPECT_EQ(off_line, 0) << "centres on the lamp";
  EXPECT_TRUE(r.roi.contains(cv::Point(41, 119)) && r.roi.contains(cv::Point(599, 246))) << r.roi;
}

// A dim red line (35 levels in red, 12 % and 5 % of that leaking into green
// and blue) in a grey room, and saturating white glows beside it, brighter
// than anything else in every channel. Without a laser-off frame, and with
// one that holds glows of its own elsewhere (a lamp, a reflection or a
// person moving between the exposures): the colour is chosen, the threshold
// set and the line found as if the glows were not there.
TEST(StripeDistractors, SaturatingWhiteGlowBesideADimColourLine) {
  const std::vector<SyntheticLine> lines = Lines(2, 150.0, 120.0, 30.0, 610.0, 35.0);
  auto colour_frame = [&](double scale, uint64_t seed) {
    std::vector<SyntheticLine> red = lines, green = lines, blue = lines;
    for (auto& l : red) l.amplitude *= scale;
    for (auto& l : green) l.amplitude *= 0.12 * scale;
    for (auto& l : blue) l.amplitude *= 0.05 * scale;
    cv::Mat image;
    cv::merge(std::vector<cv::Mat>{MakeSyntheticStripes(640, 400, blue, 62.0, 2.5, seed, CV_8U),
                                   MakeSyntheticStripes(640, 400, green, 66.0, 2.5, seed + 1, CV_8U),
                                   MakeSyntheticStripes(640, 400, red, 70.0, 2.5, seed + 2, CV_8U)},
              image);
    return image;
  };
  cv::Mat on = colour_frame(1.0, 21), off = colour_frame(0.0, 31);
  AddGlow(&on, {300, 185}, 10.0, 800.0);  // 35 px from the first line
  AddGlow(&on, {480, 60}, 25.0, 800.0);
  AddGlow(&off, {150, 330}, 20.0, 800.0);
  AddGlow(&off, {560, 210}, 8.0, 800.0);
  for (const bool with_off : {false, true}) {
    const StripeResult r = StripeExtractor().Extract(on, with_off ? off : cv::Mat());
    const std::string what = with_off ? "with the laser-off frame" : "without a laser-off frame";
    ASSERT_EQ(r.status, StripeStatus::kOk) << what << ": " << r.reason;
    EXPECT_EQ(r.laser_colour, LaserColour::kRed) << what;
    int off_line = 0;
    // The laser's own channel of the difference keeps the laser-on glow's
    // flanks, where its profile narrows: a few centres there make a
    // fragment far shorter than any stripe, which no chain takes up.
    const std::vector<double> covered = CoveredLengths(r, lines, 1.0, &off_line, with_off ? 10 : 1);
    for (size_t k = 0; k < lines.size(); ++k) EXPECT_GT(covered[k], 0.9 * (lines[k].x_end - lines[k].x_start)) << what << ", line " << k;
    EXPECT_EQ(off_line, 0) << what << ": centres on the glows";
  }
}

// The visibility rule: a line whose peak stands 5 noise σ above its
// surroundings over 60 px is found; one at 2 σ is not, and the answer says
// there is no stripe rather than offering noise. Dark paint at high gain:
// a low, noisy background, 8 bits.
TEST(StripeDistractors, VisibilityRuleEdge) {
  const double noise = 4.0;
  for (const double cnr : {5.0, 2.0}) {
    for (uint64_t seed = 31; seed < 36; ++seed) {
      SyntheticLine l;
      l.y0 = 100.3;
      l.slope = 0.02;
      l.x_start = 250.0;
      l.x_end = 310.0;  // 60 px
      l.amplitude = cnr * noise;
      l.sigma = 1.5;
      const cv::Mat image = MakeSyntheticStripes(640, 200, {l}, 20.0, noise, seed, CV_8U);
      const StripeResult r = StripeExtractor().Extract(image);
      const std::string what = "CNR " + std::to_string(cnr) + ", seed " + std::to_string(seed);
      if (cnr >= 5.0) {
        ASSERT_EQ(r.status, StripeStatus::kOk) << what << ": " << r.reason;
        int off_line = 0;
        CoveredLengths(r, {l}, 1.5, &off_line);
        EXPECT_EQ(off_line, 0) << what;
        // One piece on the line, its ends within a few pixels of the line's.
        double span = 0;
        for (const StripePiece& p : r.pieces) span = std::max(span, p.ends[1].x() - p.ends[0].x());
        EXPECT_GT(span, 0.8 * (l.x_end - l.x_start)) << what;
      } else {
        EXPECT_EQ(r.status, StripeStatus::kNoStripes) << what;
        EXPECT_NE(r.reason.find("no laser stripe found"), std::string::npos) << what << ": " << r.reason;
      }
    }
  }
}

// A frame with no laser line but two saturating lamps: no stripes, and the
// reason says what was bright and set aside.
TEST(StripeDistractors, LampsWithoutALineAreNamedInTheReason) {
  cv::Mat image = MakeSyntheticStripes(640, 400, {}, 30.0, 3.0, 41, CV_8U);
  AddGlow(&image, {150, 120}, 12.0, 600.0);
  AddGlow(&image, {480, 300}, 20.0, 600.0);
  const StripeResult r = StripeExtractor().Extract(image);
  EXPECT_EQ(r.status, StripeStatus::kNoStripes);
  EXPECT_NE(r.reason.find("2 bright spot(s) or patch(es) without a thin line ignored"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace monosl::stripe
