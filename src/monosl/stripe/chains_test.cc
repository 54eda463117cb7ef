// Chains: pieces of one stripe joined across a dim break, never across a
// dark gap or a step.
#include "monosl/stripe/chains.h"

#include <gtest/gtest.h>

#include "monosl/stripe/extractor.h"
#include "monosl/testing/rendered_scene.h"
#include "monosl/testing/synthetic_stripes.h"

namespace monosl::stripe {
namespace {

using testing::SyntheticLine;

SyntheticLine Segment(double y, double x_start, double x_end, double amplitude) {
  SyntheticLine l;
  l.y0 = y;
  l.slope = 0.02;
  l.x_start = x_start;
  l.x_end = x_end;
  l.amplitude = amplitude;
  l.sigma = 1.5;
  return l;
}

// The chains whose pieces lie near row y (at the image's left).
std::vector<const StripeChain*> ChainsNear(const StripeResult& r, double y) {
  std::vector<const StripeChain*> out;
  for (const StripeChain& c : r.chains) {
    const StripePiece& first = r.pieces[c.pieces.front()];
    if (std::abs(first.points.front().pixel.y() - (y + 0.02 * first.points.front().pixel.x())) < 8.0) out.push_back(&c);
  }
  return out;
}

TEST(StripeChains, JoinedAcrossADimBreakNotAcrossAGapOrAStep) {
  const double a = 200;
  const std::vector<SyntheticLine> lines = {
      // A speckle-dark stretch: the light goes on, too faint to be found.
      Segment(40, -1, 150, a), Segment(40, 150, 172, 0.4 * a), Segment(40, 172, 400, a),
      // A gap: nothing between the panels.
      Segment(110, -1, 150, a), Segment(110, 176, 400, a),
      // A step: the light goes on, but moved across by 6 px.
      Segment(180, -1, 150, a), Segment(180, 150, 172, 0.4 * a), Segment(186, 172, 400, a)};
  const cv::Mat image = testing::MakeSyntheticStripes(400, 230, lines, 20.0, 3.0, 7, CV_8U);
  StripeOptions o;
  o.contrast_fraction = 0.5;  // the dim stretch falls below the threshold
  o.direction = StripeDirection::kAcross;
  const StripeResult r = StripeExtractor(o).Extract(image);
  const auto dim = ChainsNear(r, 40), gap = ChainsNear(r, 110), step = ChainsNear(r, 180);
  ASSERT_EQ(dim.size(), 1u) << "the stripe across a dim stretch is one chain";
  EXPECT_EQ(dim[0]->pieces.size(), 2u) << "made of two pieces";
  EXPECT_GT(dim[0]->length_px, 390.0);
  EXPECT_EQ(gap.size(), 2u) << "a gap splits the stripe";
  EXPECT_EQ(step.size(), 2u) << "a step splits the stripe";
}

TEST(StripeChains, EveryStripeOnEveryPanelIsOneChain) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o;
  o.camera.speckle_contrast = 0.4;  // with a blotchy paint: the stripes break into pieces
  o.laser.sheet_sigma_mm = 0.08;
  const testing::RenderedScene scene = testing::RenderScene(sensor, "gapflush", {{"gap", "3"}, {"flush", "0.3"}, {"albedo", "0.5"}, {"texture", "0.8"}}, o);
  StripeOptions options;
  options.max_dropout_px = 0;  // every missed column breaks a piece: the chains must join them
  options.min_piece_length_px = 4;
  const StripeResult r = StripeExtractor(options, &sensor).Extract(scene.frame.image);
  // Per plane, the chains on the panels: two, one each side of the joint.
  std::map<int, int> long_chains;
  size_t pieces_in_long_chains = 0;
  for (const StripeChain& c : r.chains) {
    if (c.length_px < 100) continue;
    ++long_chains[c.plane];
    pieces_in_long_chains += c.pieces.size();
  }
  for (int p = 0; p < 5; ++p) EXPECT_EQ(long_chains[p], 2) << "plane " << p;
  EXPECT_GT(pieces_in_long_chains, 10u) << "the test needs stripes broken into pieces";
}

}  // namespace
}  // namespace monosl::stripe
