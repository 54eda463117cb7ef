// Line assignment and robustness: black paint at high gain, saturation,
// stray light, reflections, missing lines, a frame without laser, and a
// sensor whose lines' bands overlap.
#include "monosl/stripe/line_identity.h"

#include <gtest/gtest.h>

#include <set>

#include "monosl/core/sensor_design.h"
#include "monosl/stripe/extractor.h"
#include "monosl/testing/rendered_scene.h"
#include "monosl/testing/synthetic_stripes.h"

namespace monosl::stripe {
namespace {

using namespace monosl::testing;

sim::RenderOptions Options() {
  sim::RenderOptions o;
  o.laser.sheet_sigma_mm = 0.15;
  o.camera.speckle_contrast = 0.2;
  return o;
}

// Every assigned piece lies on a true stripe of its plane; returns how many
// chains lie on panel tops (the real measurement) per plane. A chain may hold
// several pieces: a stripe across a saturating lamp is lost there, its
// position unknown, and the chain bridges the break.
std::map<int, int> CheckAssignments(const RenderedScene& scene, const StripeResult& result) {
  std::map<int, std::set<int>> chains_on_panels;
  const sim::Scene& s = scene.simulation.views[0].scene;
  for (const StripePiece& piece : result.pieces) {
    if (piece.plane < 0) continue;
    const sim::TruthPiece* truth = TruthFor(piece, scene.truth, piece.plane);
    EXPECT_NE(truth, nullptr) << "a piece is assigned plane " << piece.plane << " but lies on no stripe of it, at ("
                              << piece.points[piece.points.size() / 2].pixel.transpose() << ")";
    if (!truth) continue;
    const std::string& surface = s.primitives[truth->points[truth->points.size() / 2].primitive].name;
    if (surface.find("_top") != std::string::npos) chains_on_panels[piece.plane].insert(piece.chain);
  }
  std::map<int, int> on_panels;
  for (const auto& [plane, chains] : chains_on_panels) on_panels[plane] = static_cast<int>(chains.size());
  return on_panels;
}

void ExpectBothPanelsOnEveryPlane(const std::map<int, int>& on_panels, int planes) {
  for (int p = 0; p < planes; ++p) {
    const auto it = on_panels.find(p);
    EXPECT_TRUE(it != on_panels.end() && it->second == 2) << "plane " << p << " should have one chain on each panel";
  }
}

TEST(LineIdentity, BlackPaintAtHighGain) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o = Options();
  o.camera.gain = 6.0;
  o.camera.read_noise_electrons = 20.0;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"albedo", "0.05"}}, o);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  EXPECT_EQ(result.status, StripeStatus::kOk) << result.reason;
  ExpectBothPanelsOnEveryPlane(CheckAssignments(scene, result), 5);
}

TEST(LineIdentity, SaturatedStripes) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o = Options();
  o.laser.power = 3.0;
  o.camera.gain = 2.0;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"albedo", "0.8"}}, o);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  ExpectBothPanelsOnEveryPlane(CheckAssignments(scene, result), 5);
  for (const StripePiece& p : result.pieces) {
    if (p.plane >= 0 && p.points.size() > 100) {
      EXPECT_GT(p.saturated_fraction, 0.5);
    }
  }
  // Flat-topped profiles keep their centre.
  double sum2 = 0;
  int n = 0;
  for (const StripePiece& p : result.pieces) {
    const sim::TruthPiece* truth = p.plane >= 0 ? TruthFor(p, scene.truth, p.plane) : nullptr;
    if (!truth) continue;
    for (size_t i = 5; i + 5 < p.points.size(); ++i) {
      const double y = TruthRowAt(*truth, p.points[i].pixel.x());
      if (std::isnan(y)) continue;
      sum2 += std::pow(p.points[i].pixel.y() - y, 2);
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sum2 / n), 0.1);
}

TEST(LineIdentity, StrayLightSpotsAndReflections) {
  const Sensor sensor = testing::SmallTestSensor();
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"stray_spots", "5"}, {"reflections", "0.25"}}, Options());
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  ExpectBothPanelsOnEveryPlane(CheckAssignments(scene, result), 5);
}

// Lines 1 and 4 dark: three stripes, which other assignments explain too
// (one of them beyond the working range). Nothing is guessed; the reason
// names the assignments that fit, the true one among them.
TEST(LineIdentity, MissingLinesAreAmbiguousUnlessGeometryDecides) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o = Options();
  o.laser.line_power = {1, 0, 1, 1, 0};
  const RenderedScene scene = RenderScene(sensor, "gapflush", {}, o);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  CheckAssignments(scene, result);  // anything assigned is right
  ASSERT_EQ(result.status, StripeStatus::kAmbiguous);
  EXPECT_NE(result.reason.find("lines 0, 2, 3 at 220 mm"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("(beyond the working range)"), std::string::npos) << result.reason;
}

TEST(LineIdentity, FrameWithoutLaserIsAStatusNotAnError) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o = Options();
  o.laser.on = false;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"albedo", "0.3"}}, o);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  EXPECT_EQ(result.status, StripeStatus::kNoStripes);
  EXPECT_TRUE(result.pieces.empty());
  EXPECT_NE(result.reason.find("no laser stripe found"), std::string::npos);
}

// No laser, but a textured, lit scene with stray light spots, and a frame of
// pure noise: no stripes, and the reason says what was seen.
TEST(LineIdentity, NoLaserLightIsNoStripesWhateverElseIsBright) {
  const Sensor sensor = testing::SmallTestSensor();
  sim::RenderOptions o = Options();
  o.laser.on = false;
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"texture", "0.3"}, {"stray_spots", "4"}, {"ambient", "0.5"}}, o);
  const StripeResult lit = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  EXPECT_EQ(lit.status, StripeStatus::kNoStripes) << lit.reason;
  EXPECT_NE(lit.reason.find("no laser stripe found"), std::string::npos) << lit.reason;
  const cv::Mat noise = MakeSyntheticStripes(648, 486, {}, 100.0, 30.0, 3, CV_8U);
  const StripeResult noisy = StripeExtractor({}, &sensor).Extract(noise);
  EXPECT_EQ(noisy.status, StripeStatus::kNoStripes) << noisy.reason;
  for (const StripePiece& p : noisy.pieces) EXPECT_LT(p.plane, 0);
}

// A sensor with a wide baseline: each line's band over the working range
// overlaps its neighbours', so position alone does not decide.
Sensor OverlappingBandsSensor() {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  design.baseline_mm = 45.0;
  design.line_spacing_deg = 2.5;
  return DesignSensor(design);
}

TEST(LineIdentity, LineOrderDecidesWhenBandsOverlap) {
  const Sensor sensor = OverlappingBandsSensor();
  const RenderedScene scene = RenderScene(sensor, "gapflush", {{"distance", "200"}}, Options());
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  int multi = 0;
  for (const StripePiece& p : result.pieces) multi += p.candidate_planes.size() > 1;
  EXPECT_GT(multi, 0) << "the test needs a sensor whose bands overlap";
  EXPECT_EQ(result.status, StripeStatus::kOk) << result.reason;
  ExpectBothPanelsOnEveryPlane(CheckAssignments(scene, result), 5);
}

TEST(LineIdentity, AmbiguityIsReportedNotGuessed) {
  const Sensor sensor = OverlappingBandsSensor();
  sim::RenderOptions o = Options();
  o.laser.line_power = {0, 0, 0, 1, 0};  // one line, which could be several planes
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "0"}, {"distance", "215"}}, o);
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  ASSERT_FALSE(result.pieces.empty());
  CheckAssignments(scene, result);  // anything assigned is right
  bool open = false;
  for (const StripePiece& p : result.pieces) open = open || (p.plane < 0 && p.candidate_planes.size() > 1);
  EXPECT_TRUE(open);
  EXPECT_EQ(result.status, StripeStatus::kAmbiguous);
}

// The small five-line sensor with a given baseline (0: the widest unambiguous one).
Sensor SensorWithBaseline(double baseline_mm) {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  design.baseline_mm = baseline_mm;
  return DesignSensor(design);
}

// A plane beyond the working range (172–268 mm) with its bottom line below
// the frame: the four stripes fit lines 0–3 where it is and lines 1–4 at a
// distance inside the range. With overlapping bands the bend they would give
// the plane is within what the stripes' noise allows: both are reported.
TEST(LineIdentity, AStripeOutOfTheFrameLeavesTwoAssignments) {
  const Sensor sensor = SensorWithBaseline(45.0);
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "10"}, {"distance", "285"}}, Options());
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  CheckAssignments(scene, result);
  ASSERT_EQ(result.status, StripeStatus::kAmbiguous);
  EXPECT_NE(result.reason.find("lines 0–3 at 284 mm (beyond the working range)"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("lines 1–4 at 230 mm"), std::string::npos) << result.reason;
}

// The same with a short baseline: shifted by a line, the stripes would bend
// the plane by several times their noise, so geometry decides.
TEST(LineIdentity, GeometryRulesOutAnAssignmentThatBendsAFlatSurface) {
  const Sensor sensor = SensorWithBaseline(14.0);
  const RenderedScene scene = RenderScene(sensor, "plane", {{"angle", "10"}, {"distance", "320"}}, Options());
  const StripeResult result = StripeExtractor({}, &sensor).Extract(scene.frame.image);
  CheckAssignments(scene, result);
  ASSERT_EQ(result.status, StripeStatus::kOk) << result.reason;
  ASSERT_EQ(result.groups.size(), 1u);
  const IdentityGroup& g = result.groups[0];
  EXPECT_EQ(g.basis, IdentityBasis::kGeometry);
  EXPECT_EQ(g.alternatives.front().first_plane, 0);
  EXPECT_EQ(g.alternatives.front().last_plane, 3);
  ASSERT_GE(g.alternatives.size(), 2u);
  EXPECT_TRUE(g.alternatives[1].ruled_out);
  EXPECT_GT(g.alternatives[1].bend_px, 3.0 * g.alternatives[0].bend_px);
}

}  // namespace
}  // namespace monosl::stripe
