#include "monosl/gapflush/gauge.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/testing/test_sensors.h"
#include "monosl/stripe/extractor.h"

namespace monosl::gapflush {
namespace {

using namespace monosl::testing;

// The small test sensor sees the thesis module's field with a quarter of its
// pixels (0.12 mm per pixel at 220 mm), so these tests allow errors of a few
// hundredths of a millimetre; the full-size accuracy is in bench/.
constexpr double kGapToleranceMm = 0.03;
constexpr double kFlushToleranceMm = 0.03;

sim::RenderOptions Options() {
  sim::RenderOptions o;
  o.camera.supersampling = 3;
  o.camera.jitter = true;
  o.laser.sheet_sigma_mm = 0.15;
  return o;
}

struct Rendered {
  sim::SimulationCase simulation;
  sim::RenderedFrame frame;
};

Rendered Render(const Sensor& sensor, const std::string& scene, const std::map<std::string, std::string>& parameters,
                const sim::RenderOptions& options = Options(), uint64_t seed = 1) {
  Rendered r;
  r.simulation = sim::BuildBuiltinScene(scene, sensor, parameters);
  r.frame = sim::Renderer(sensor, r.simulation.views[0].scene, options).Render(seed, true);
  return r;
}

void ExpectTruth(const GapFlushResult& result, const Rendered& r, double flush_sign = 1.0) {
  ASSERT_EQ(result.status, GapFlushStatus::kOk) << result.reason;
  EXPECT_NEAR(result.gap_mm, r.simulation.truth["gap_mm"].get<double>(), kGapToleranceMm);
  EXPECT_NEAR(result.flush_mm, flush_sign * r.simulation.truth["flush_mm"].get<double>(), kFlushToleranceMm);
  int used = 0;
  for (const StripeGapFlush& s : result.stripes) used += s.used;
  EXPECT_GE(used, 4);
}

TEST(GapFlushGauge, SharpEdgesBothFlushSigns) {
  const Sensor sensor = testing::SmallTestSensor();
  const GapFlushGauge gauge(sensor, {});
  for (const std::string flush : {"0.8", "-0.8"}) {
    SCOPED_TRACE("flush " + flush);
    const Rendered r = Render(sensor, "gapflush", {{"gap", "4.5"}, {"flush", flush}});
    const GapFlushResult result = gauge.Measure(r.frame.image);
    ExpectTruth(result, r);
    EXPECT_NEAR(result.distance_mm, 220.0, 0.5);
    EXPECT_NEAR(std::abs(result.joint_direction.y()), 1.0, 0.01);
  }
}

TEST(GapFlushGauge, ReferenceOnTheRightTurnsTheFlushSign) {
  const Sensor sensor = testing::SmallTestSensor();
  GapFlushOptions options;
  options.reference = ReferenceSide::kRight;
  const Rendered r = Render(sensor, "gapflush", {{"gap", "4.5"}, {"flush", "0.6"}});
  ExpectTruth(GapFlushGauge(sensor, options).Measure(r.frame.image), r, -1.0);
}

TEST(GapFlushGauge, RoundedEdges) {
  const Sensor sensor = testing::SmallTestSensor();
  GapFlushOptions options;
  options.edge = EdgeModel::kRadius;
  options.edge_radius_mm = 2.0;
  const Rendered r = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"radius", "2"}});
  ExpectTruth(GapFlushGauge(sensor, options).Measure(r.frame.image), r);
  // Measured as if sharp, the stripe ends on the arcs: the gap comes out too wide.
  const GapFlushResult as_sharp = GapFlushGauge(sensor, {}).Measure(r.frame.image);
  EXPECT_GT(as_sharp.gap_mm, 4.0 + 0.2);
}

// A dark metallic panel at high gain, tilted, with rounded edges: its
// stripes are faint, and fainter still down the arcs. The laser-off frame
// takes the room's light away; it must neither add its own noise nor cut
// the difference off at 0, or the faint arcs are lost. The same frame
// measures the same with it as without: within a few micrometres where the
// stripes stand well out of the noise, and measured both ways, each within
// the measurement's own noise of the truth, where they barely do (that
// frame was `ambiguous` with its laser-off frame, measured without).
// Full-size sensor: on the small one these stripes are lost in noise.
TEST(GapFlushGauge, LaserOffFrameMeasuresTheSameAsWithout) {
  const Sensor sensor = BuiltinSensor("thesis");
  GapFlushOptions options;
  options.edge = EdgeModel::kRadius;
  options.edge_radius_mm = 2.0;
  const GapFlushGauge gauge(sensor, options);
  struct Case {
    double laser_power, read_noise_electrons;
    double agreement_mm;  // with against without the laser-off frame
  };
  for (const Case c : {Case{0.4, 40.0, 0.005}, Case{0.2, 60.0, 0.03}}) {
    SCOPED_TRACE("laser power " + std::to_string(c.laser_power));
    sim::RenderOptions dark;
    dark.camera.gain = 3.0;
    dark.camera.read_noise_electrons = c.read_noise_electrons;
    dark.laser.power = c.laser_power;
    const Rendered r = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"radius", "2"}, {"albedo", "0.12"}, {"tilt_x", "7"}}, dark);
    const GapFlushResult without = gauge.Measure(r.frame.image);
    const GapFlushResult with = gauge.Measure(r.frame.image, r.frame.laser_off);
    for (const GapFlushResult* result : {&without, &with}) {
      ASSERT_EQ(result->status, GapFlushStatus::kOk) << (result == &with ? "with" : "without") << " the laser-off frame: " << result->reason;
      EXPECT_NEAR(result->gap_mm, 4.0, 0.025);
      EXPECT_NEAR(result->flush_mm, 0.5, 0.025);
    }
    EXPECT_NEAR(with.gap_mm, without.gap_mm, c.agreement_mm);
    EXPECT_NEAR(with.flush_mm, without.flush_mm, c.agreement_mm);
  }
}

// A band of saturating glare across the stripes on the reference panel (a
// room light mirrored in the paint): the stripes are cut there, and the cut
// is taken neither for the joint nor for an edge.
TEST(GapFlushGauge, SaturatedBandAcrossTheStripesIsNotAnEdge) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}});
  const GapFlushGauge gauge(sensor, {});
  const GapFlushResult clean = gauge.Measure(r.frame.image);
  ASSERT_EQ(clean.status, GapFlushStatus::kOk) << clean.reason;
  // A band narrower than the gap, far from the joint.
  cv::Mat glare = r.frame.image.clone();
  glare.colRange(glare.cols / 4, glare.cols / 4 + glare.cols / 30).setTo(255);
  const GapFlushResult result = gauge.Measure(glare);
  ExpectTruth(result, r);
  EXPECT_NEAR(result.gap_mm, clean.gap_mm, 0.005);
  EXPECT_NEAR(result.flush_mm, clean.flush_mm, 0.005);
}

// Where the tracing lost a stripe whose light goes on (a strong edge or a
// stray light of the scene crossed it), the stripe extractor says how far the
// light runs on past the pieces' ends (StripePiece::light_runs_on_px). These
// cut the stripes as such a loss would, from a frame's own stripes.
struct Cut {
  stripe::StripeResult stripes;
  GapFlushResult clean;
};

// The reference panel's piece of a plane's stripe: the one ending at its edge.
stripe::StripePiece* ReferencePiece(stripe::StripeResult* stripes, const StripeGapFlush& s) {
  stripe::StripePiece* best = nullptr;
  for (stripe::StripePiece& p : stripes->pieces) {
    if (p.plane != s.plane) continue;
    if (!best || std::abs(p.points.back().pixel.x() - s.reference_edge_px.x()) < std::abs(best->points.back().pixel.x() - s.reference_edge_px.x()))
      best = &p;
  }
  return best;
}

// Takes `count` points out of a piece from index `from`: two pieces whose facing ends' light runs on over the cut.
void CutPiece(stripe::StripeResult* stripes, stripe::StripePiece* piece, size_t from, size_t count) {
  stripe::StripePiece after = *piece;
  after.points.assign(piece->points.begin() + from + count, piece->points.end());
  piece->points.resize(from);
  const float lost = static_cast<float>(after.points.front().pixel.x() - piece->points.back().pixel.x());
  piece->ends[1] = piece->points.back().pixel;
  piece->light_runs_on_px[1] = lost;
  after.ends[0] = after.points.front().pixel;
  after.light_runs_on_px[0] = lost;
  stripes->pieces.push_back(after);
}

Cut Frame(const Sensor& sensor, const Rendered& r) {
  Cut c;
  c.stripes = stripe::StripeExtractor({}, &sensor).Extract(r.frame.image);
  c.clean = GapFlushGauge(sensor, {}).MeasureStripes(c.stripes);
  return c;
}

TEST(GapFlushGauge, ABreakTheStripesLightRunsOverIsNotTheJoint) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "2"}, {"flush", "0.5"}});
  Cut c = Frame(sensor, r);
  ExpectTruth(c.clean, r);
  // Every stripe loses 60 px (7 mm, wider than the gap) in the middle of the reference panel.
  for (const StripeGapFlush& s : c.clean.stripes) {
    stripe::StripePiece* piece = ReferencePiece(&c.stripes, s);
    ASSERT_NE(piece, nullptr);
    ASSERT_GT(piece->points.size(), 160u);
    CutPiece(&c.stripes, piece, piece->points.size() - 130, 60);
  }
  const GapFlushResult result = GapFlushGauge(sensor, {}).MeasureStripes(c.stripes);
  ExpectTruth(result, r);
  EXPECT_NEAR(result.gap_mm, c.clean.gap_mm, 0.005);
}

TEST(GapFlushGauge, AStripeLostBeforeItsEdgeGivesNoGap) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "2"}, {"flush", "0.5"}});
  Cut c = Frame(sensor, r);
  // Every stripe loses its last 30 px before the reference panel's edge: the
  // break is wider than the gap, and where it begins is not the edge.
  for (const StripeGapFlush& s : c.clean.stripes) {
    stripe::StripePiece* piece = ReferencePiece(&c.stripes, s);
    ASSERT_NE(piece, nullptr);
    piece->points.resize(piece->points.size() - 30);
    piece->ends[1] = piece->points.back().pixel;
    piece->light_runs_on_px[1] = 30;
  }
  const GapFlushResult result = GapFlushGauge(sensor, {}).MeasureStripes(c.stripes);
  EXPECT_EQ(result.status, GapFlushStatus::kNoJoint) << result.reason;
  EXPECT_NE(result.reason.find("light runs on"), std::string::npos) << result.reason;
}

// One joint, one gap: a stripe that breaks elsewhere than at the joint (its
// measured panel lost near the edge, where its light does end: a dark patch)
// does not steer the joint's direction, and the others measure the joint.
TEST(GapFlushGauge, AStripeBrokenOffTheJointDoesNotSteerIt) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "2"}, {"flush", "0.5"}, {"spin", "5"}});
  Cut c = Frame(sensor, r);
  ExpectTruth(c.clean, r);
  const StripeGapFlush& first = c.clean.stripes.front();
  for (stripe::StripePiece& p : c.stripes.pieces) {
    if (p.plane != first.plane || p.points.front().pixel.x() < first.measured_edge_px.x() - 2) continue;
    p.points.erase(p.points.begin(), p.points.begin() + 40);  // 40 px (5 mm) of the measured panel dark
    p.ends[0] = p.points.front().pixel;
  }
  const GapFlushResult result = GapFlushGauge(sensor, {}).MeasureStripes(c.stripes);
  ExpectTruth(result, r);
  for (const StripeGapFlush& s : result.stripes) EXPECT_TRUE(s.plane != first.plane || !s.used) << "plane " << s.plane;
}

// Lamps mirrored in a clear coat: saturated bands across every stripe,
// wider than the gap, the same in the laser-off frame. The stripes break
// there; a break under clipped pixels is not the joint.
TEST(GapFlushGauge, LampsMirroredInGlossyPaintAreNotTheJoint) {
  const Sensor sensor = testing::SmallTestSensor();
  const GapFlushGauge gauge(sensor, {});
  const Rendered r = Render(sensor, "gapflush",
                            {{"gap", "2"}, {"flush", "0.5"}, {"albedo", "0.3"}, {"coat", "0.06"}, {"room_lights", "2"}, {"room_light_width", "5"}});
  const GapFlushResult with_off = gauge.Measure(r.frame.image, r.frame.laser_off);
  ExpectTruth(with_off, r);
  ExpectTruth(gauge.Measure(r.frame.image), r);
  // What was hidden is said when nothing else breaks: the same bands over panels without a gap.
  const Rendered closed = Render(sensor, "gapflush",
                                 {{"gap", "0.05"}, {"flush", "0"}, {"albedo", "0.3"}, {"coat", "0.06"}, {"room_lights", "2"}, {"room_light_width", "5"}});
  const GapFlushResult none = gauge.Measure(closed.frame.image, closed.frame.laser_off);
  EXPECT_NE(none.status, GapFlushStatus::kOk) << none.gap_mm;
}

TEST(GapFlushGauge, RotatedJointAndTiltedPanels) {
  const Sensor sensor = testing::SmallTestSensor();
  const GapFlushGauge gauge(sensor, {});
  const Rendered rotated = Render(sensor, "gapflush", {{"gap", "5"}, {"flush", "0.4"}, {"spin", "5"}});
  const GapFlushResult result = gauge.Measure(rotated.frame.image);
  ExpectTruth(result, rotated);
  // The stripes cross the joint 5° off square: along the stripes the opening is 5/cos 5° wide.
  EXPECT_NEAR(std::abs(result.joint_direction.x()), std::sin(5.0 * kRadPerDeg), 0.01);
  const Rendered tilted = Render(sensor, "gapflush", {{"gap", "5"}, {"flush", "0.4"}, {"tilt_x", "10"}, {"tilt_y", "-8"}});
  ExpectTruth(gauge.Measure(tilted.frame.image), tilted);
}

// A bright floor behind the gap shows a stripe of every line through it:
// deeper than both panels, it is not taken for one.
TEST(GapFlushGauge, FloorSeenThroughTheGapIsLeftOut) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "6"}, {"flush", "0.4"}, {"floor_albedo", "0.7"}});
  ExpectTruth(GapFlushGauge(sensor, {}).Measure(r.frame.image), r);
}

TEST(GapFlushGauge, NarrowGap) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "1.2"}, {"flush", "0.3"}});
  ExpectTruth(GapFlushGauge(sensor, {}).Measure(r.frame.image), r);
}

TEST(GapFlushGauge, VerdictAgainstTolerances) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}});
  GapFlushOptions options;
  options.gap_tolerance = Tolerance{4.05, 0.1};
  options.flush_tolerance = Tolerance{0.5, 0.1};
  EXPECT_EQ(GapFlushGauge(sensor, options).Measure(r.frame.image).verdict, Verdict::kPass);
  options.flush_tolerance = Tolerance{0.8, 0.1};
  EXPECT_EQ(GapFlushGauge(sensor, options).Measure(r.frame.image).verdict, Verdict::kFail);
  EXPECT_EQ(GapFlushGauge(sensor, {}).Measure(r.frame.image).verdict, Verdict::kNone);
}

// A one-line profiler held square to the joint: the joint's direction cannot
// be seen, so it is taken square to the stripe, and the result says so.
TEST(GapFlushGauge, OneLineSensorMeasuresAlongItsProfile) {
  const Sensor sensor = testing::SmallTestSensor(1);
  const GapFlushGauge gauge(sensor, {});
  EXPECT_EQ(gauge.StripesNeeded(), 1);
  const Rendered r = Render(sensor, "gapflush", {{"gap", "3.5"}, {"flush", "0.6"}, {"tilt_y", "6"}});
  const GapFlushResult result = gauge.Measure(r.frame.image);
  ASSERT_EQ(result.status, GapFlushStatus::kOk) << result.reason;
  EXPECT_TRUE(result.joint_direction_assumed);
  EXPECT_NEAR(result.gap_mm, 3.5, kGapToleranceMm);
  EXPECT_NEAR(result.flush_mm, 0.6, kFlushToleranceMm);
  // A multi-line sensor sees the joint's direction.
  EXPECT_FALSE(GapFlushGauge(testing::SmallTestSensor(), {}).Measure(Render(testing::SmallTestSensor(), "gapflush", {}).frame.image).joint_direction_assumed);
}

TEST(GapFlushGauge, StatusesWhenTheMeasurementCannotBeTrusted) {
  const Sensor sensor = testing::SmallTestSensor();
  const GapFlushGauge gauge(sensor, {});
  sim::RenderOptions dark = Options();
  dark.laser.on = false;
  EXPECT_EQ(gauge.Measure(Render(sensor, "gapflush", {}, dark).frame.image).status, GapFlushStatus::kNoStripes);
  EXPECT_EQ(gauge.Measure(Render(sensor, "plane", {{"angle", "5"}}).frame.image).status, GapFlushStatus::kNoJoint);
  const GapFlushResult far = gauge.Measure(Render(sensor, "gapflush", {{"distance", "276"}}).frame.image);
  EXPECT_EQ(far.status, GapFlushStatus::kOutOfRange);
  EXPECT_NE(far.reason.find("outside its working range 172–268 mm"), std::string::npos) << far.reason;
  sim::RenderOptions one_line = Options();
  one_line.laser.line_power = {0, 0, 1, 0, 0};
  // One stripe of five lines: its line is not known, and the reason names the alternatives.
  const GapFlushResult one = gauge.Measure(Render(sensor, "gapflush", {}, one_line).frame.image);
  EXPECT_EQ(one.status, GapFlushStatus::kAmbiguous);
  EXPECT_NE(one.reason.find("line 2 at 220 mm"), std::string::npos) << one.reason;
  sim::RenderOptions bright = Options();
  bright.laser.power = 4.0;
  bright.camera.gain = 2.0;
  EXPECT_EQ(gauge.Measure(Render(sensor, "gapflush", {{"albedo", "0.9"}}, bright).frame.image).status, GapFlushStatus::kSaturated);
}

// Stripes that disagree: the measured panel's ends moved on three stripes.
TEST(GapFlushGauge, DisagreeingStripesAreInconsistent) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered r = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}});
  stripe::StripeResult stripes = stripe::StripeExtractor({}, &sensor).Extract(r.frame.image);
  const GapFlushGauge gauge(sensor, {});
  ASSERT_EQ(gauge.MeasureStripes(stripes).status, GapFlushStatus::kOk);
  int moved = 0;
  const double shifts[] = {6.0, -5.0, 9.0};  // pixels: far more than the 2.5 px the stripes may scatter by
  for (stripe::StripePiece& p : stripes.pieces) {
    if (p.plane >= 1 && p.plane <= 3 && p.ends[0].x() > sensor.camera().width() / 2.0) p.ends[0].x() += shifts[moved++ % 3];
  }
  ASSERT_EQ(moved, 3);
  const GapFlushResult result = gauge.MeasureStripes(stripes);
  EXPECT_EQ(result.status, GapFlushStatus::kInconsistent) << result.reason;
}

TEST(GapFlushGauge, SeveralImagesDiscardTheNonConformingOnes) {
  const Sensor sensor = testing::SmallTestSensor();
  const Rendered a = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}}, Options(), 1);
  const Rendered b = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}}, Options(), 2);
  sim::RenderOptions dark = Options();
  dark.laser.on = false;
  const Rendered off = Render(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}}, dark, 3);
  const GapFlushResult result = GapFlushGauge(sensor, {}).Measure({a.frame.image, off.frame.image, b.frame.image}, {});
  EXPECT_EQ(result.status, GapFlushStatus::kOk);
  EXPECT_EQ(result.images_total, 3);
  EXPECT_EQ(result.images_used, 2);
  EXPECT_NEAR(result.gap_mm, 4.0, kGapToleranceMm);
  const std::vector<cv::Mat> one{a.frame.image}, two{a.frame.image, a.frame.image};
  EXPECT_THROW(GapFlushGauge(sensor, {}).Measure(one, two), Error);
}

TEST(GapFlushGauge, RejectsInvalidOptions) {
  const Sensor sensor = testing::SmallTestSensor();
  GapFlushOptions options;
  options.edge = EdgeModel::kRadius;  // without a radius
  EXPECT_THROW(GapFlushGauge(sensor, options), Error);
  options = GapFlushOptions();
  options.surface_window_mm = 0.2;
  EXPECT_THROW(GapFlushGauge(sensor, options), Error);
}

}  // namespace
}  // namespace monosl::gapflush

namespace monosl::gapflush {
namespace {

GapFlushResult Ok(double gap, double flush) {
  GapFlushResult r;
  r.status = GapFlushStatus::kOk;
  r.gap_mm = gap;
  r.flush_mm = flush;
  return r;
}

// Frames of one joint combined: one, two, three and many; agreeing, one
// outlier, and all disagreeing. Two that disagree say so rather than one
// being picked; not-ok frames never count.
TEST(GapFlushGauge, CombinesOneTwoThreeAndManyFrames) {
  const GapFlushGauge gauge(testing::SmallTestSensor(), {});
  GapFlushResult r = gauge.Combine({Ok(4.0, 0.5)});
  EXPECT_EQ(r.status, GapFlushStatus::kOk);
  EXPECT_DOUBLE_EQ(r.gap_mm, 4.0);
  r = gauge.Combine({Ok(4.0, 0.5), Ok(4.01, 0.51)});
  EXPECT_EQ(r.status, GapFlushStatus::kOk);
  EXPECT_NEAR(r.gap_mm, 4.005, 1e-9);
  EXPECT_EQ(r.images_used, 2);
  r = gauge.Combine({Ok(4.0, 0.5), Ok(4.5, 0.5)});
  EXPECT_EQ(r.status, GapFlushStatus::kInconsistent);
  EXPECT_EQ(r.verdict, Verdict::kNone);
  r = gauge.Combine({Ok(4.0, 0.5), Ok(4.01, 0.5), Ok(4.6, 0.5)});
  EXPECT_EQ(r.status, GapFlushStatus::kOk);
  EXPECT_NEAR(r.gap_mm, 4.005, 1e-9);
  EXPECT_EQ(r.images_used, 2);
  EXPECT_EQ(r.images_total, 3);
  r = gauge.Combine({Ok(4.0, 0.5), Ok(4.3, 0.5), Ok(4.6, 0.5)});
  EXPECT_EQ(r.status, GapFlushStatus::kInconsistent);
  std::vector<GapFlushResult> many;
  for (int k = 0; k < 20; ++k) many.push_back(Ok(4.0 + 0.001 * (k % 5), 0.5));
  many.push_back(Ok(9.0, 0.5));
  GapFlushResult not_ok;
  not_ok.status = GapFlushStatus::kNoStripes;
  many.push_back(not_ok);
  r = gauge.Combine(many);
  EXPECT_EQ(r.status, GapFlushStatus::kOk);
  EXPECT_EQ(r.images_used, 20);
  EXPECT_EQ(r.images_total, 22);
  EXPECT_NEAR(r.gap_mm, 4.002, 1e-6);
  std::vector<GapFlushResult> scattered;
  for (int k = 0; k < 10; ++k) scattered.push_back(Ok(4.0 + 0.2 * k, 0.5));
  EXPECT_EQ(gauge.Combine(scattered).status, GapFlushStatus::kInconsistent);
  EXPECT_EQ(gauge.Combine({not_ok, not_ok}).status, GapFlushStatus::kNoStripes);
}

}  // namespace
}  // namespace monosl::gapflush
