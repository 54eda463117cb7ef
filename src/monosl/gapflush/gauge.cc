#include "monosl/gapflush/gauge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/gapflush/consensus.h"
#include "monosl/gapflush/joint_crossings.h"
#include "monosl/gapflush/panel_surfaces.h"
#include "monosl/core/statistics.h"
#include "monosl/stripe/extractor.h"

namespace monosl::gapflush {
namespace {

constexpr double kAgreePixels = 2.5;   // stripes agree within what this many pixels span at the edges …
constexpr double kSpreadPixels = 4.0;  // … and may spread over this many

// pass or fail against the tolerances given, none without any.
Verdict VerdictFor(double gap, double flush, const GapFlushOptions& o) {
  if (!o.gap_tolerance && !o.flush_tolerance) return Verdict::kNone;
  bool pass = true;
  if (o.gap_tolerance) pass = pass && std::abs(gap - o.gap_tolerance->nominal_mm) <= o.gap_tolerance->tolerance_mm;
  if (o.flush_tolerance) pass = pass && std::abs(flush - o.flush_tolerance->nominal_mm) <= o.flush_tolerance->tolerance_mm;
  return pass ? Verdict::kPass : Verdict::kFail;
}

double Milliseconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Why saturation spoils the stripes, or nothing.
std::string SaturationReason(const stripe::StripeResult& stripes, double limit) {
  double saturated = 0, points = 0;
  for (const stripe::StripePiece& p : stripes.pieces) {
    if (p.plane < 0) continue;
    saturated += p.saturated_fraction * p.points.size();
    points += p.points.size();
  }
  const double share = points > 0 ? saturated / points : 0.0;
  if (share <= limit) return "";
  char text[160];
  std::snprintf(text, sizeof text, "%.0f %% of stripe pixels clipped: shorten the exposure or add a short one", 100.0 * share);
  return text;
}

// When every decided group of stripes lies beyond the working range, why; else nothing.
std::string BeyondRangeReason(const Sensor& sensor, const stripe::StripeResult& stripes) {
  if (!sensor.working_range()) return "";
  std::vector<double> depths;
  for (const stripe::IdentityGroup& g : stripes.groups) {
    if (g.basis == stripe::IdentityBasis::kUndecided || g.alternatives.empty()) continue;
    if (g.alternatives.front().in_range) return "";
    depths.push_back(g.alternatives.front().depth_mm);
  }
  if (depths.empty()) return "";
  char text[200];
  std::snprintf(text, sizeof text, "the stripes are %.1f mm from the sensor, outside its working range %.0f–%.0f mm; no joint found on them",
                Median(depths), sensor.working_range()->min_mm, sensor.working_range()->max_mm);
  return text;
}

// Gap and flush on each stripe (thesis eq. 5-10, 5-11 before averaging).
std::vector<StripeGapFlush> PerStripe(const Sensor& sensor, const std::vector<JointCrossing>& crossings, const JointGeometry& g) {
  std::vector<StripeGapFlush> stripes;
  const Plane& reference = g.reference_surface;
  const Plane& measured = g.measured_surface;
  const Eigen::Isometry3d camera_from_laser = sensor.camera_from_laser();
  for (size_t k = 0; k < crossings.size(); ++k) {
    StripeGapFlush s;
    s.plane = crossings[k].plane;
    s.reference_edge = g.reference_edge[k];
    s.measured_edge = g.measured_edge[k];
    s.reference_edge_px = sensor.camera().Project(camera_from_laser * g.reference_edge[k]);
    s.measured_edge_px = sensor.camera().Project(camera_from_laser * g.measured_edge[k]);
    if (!g.edge_ok[k]) {
      s.note = "its profile does not follow the rounded edge the other stripes show";
    } else if (const auto on_measured = LinePlaneIntersection(g.measured_edge[k], reference.normal, measured)) {
      // The measured surface at its edge, straight above or below it along the reference normal.
      s.gap_mm = (g.measured_edge[k] - g.reference_edge[k]).dot(g.across_joint);
      s.flush_mm = reference.SignedDistance(*on_measured);
    } else {
      s.note = "the measured surface stands square to the reference surface";
    }
    stripes.push_back(s);
  }
  return stripes;
}

// How far apart two stripes' values may lie and still agree, and how far
// the agreeing ones may spread: the options' limits, or what a pixel of the
// image spans at the edges (mm along the stripe), whichever is larger; a
// coarse camera's stripes scatter by that much.
struct Limits {
  double agree_mm, spread_mm;
};

Limits LimitsFor(const Sensor& sensor, const JointGeometry& g, const GapFlushOptions& o) {
  const Eigen::Vector2d along = sensor.stripe_direction() == StripeDirection::kAcross ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
  std::vector<double> spans;
  for (const Eigen::Vector3d& edge : g.reference_edge) {
    const Eigen::Vector2d pixel = sensor.camera().Project(sensor.camera_from_laser() * edge);
    const Eigen::Vector3d next = RayOnPlane(sensor, pixel + along, g.reference_surface);
    if (next.allFinite()) spans.push_back((next - edge).norm());
  }
  const double pixel_mm = spans.empty() ? 0.0 : Median(spans);
  return {std::max(o.outlier_mm, kAgreePixels * pixel_mm), std::max(o.max_spread_mm, kSpreadPixels * pixel_mm)};
}

// What the stripes say of the joint: the status and reason, from the most
// fundamental failure down.
void Judge(const Sensor& sensor, const GapFlushOptions& o, const Limits& limits, int needed, const stripe::StripeResult& stripes,
           const Consensus& c, int measured, GapFlushResult* r) {
  char text[300];
  const bool ambiguous = stripes.status == stripe::StripeStatus::kAmbiguous;
  if (o.check_working_range && sensor.working_range() && !sensor.working_range()->Contains(r->distance_mm)) {
    std::snprintf(text, sizeof text, "the joint is %.1f mm from the sensor, outside its working range %.0f–%.0f mm", r->distance_mm,
                  sensor.working_range()->min_mm, sensor.working_range()->max_mm);
    r->status = GapFlushStatus::kOutOfRange;
    r->reason = text;
  } else if (measured < needed) {
    std::snprintf(text, sizeof text, "only %d stripe(s) cross the joint with a known laser line, %d needed", measured, needed);
    r->status = ambiguous ? GapFlushStatus::kAmbiguous : GapFlushStatus::kTooFewStripes;
    r->reason = ambiguous ? stripes.reason : text;
  } else if (ambiguous) {
    // Stripes whose laser lines are undecided may be what the gauge measured: no value is trusted over them.
    r->status = GapFlushStatus::kAmbiguous;
    r->reason = stripes.reason;
  } else if (c.agreeing < needed || c.agreeing < (measured + 1) / 2) {
    std::snprintf(text, sizeof text, "the stripes disagree: only %d of %d agree within %.3f mm", c.agreeing, measured, limits.agree_mm);
    r->status = GapFlushStatus::kInconsistent;
    r->reason = text;
  } else if (c.gap_range_mm > limits.spread_mm || c.flush_range_mm > limits.spread_mm) {
    std::snprintf(text, sizeof text, "the stripes' values spread more than %.3f mm", limits.spread_mm);
    r->status = GapFlushStatus::kInconsistent;
    r->reason = text;
  }
}

}  // namespace

GapFlushGauge::GapFlushGauge(const Sensor& sensor, GapFlushOptions options) : sensor_(sensor), options_(std::move(options)) {
  options_.Check();
}

int GapFlushGauge::StripesNeeded() const { return std::min(options_.min_stripes, sensor_.plane_count()); }

GapFlushResult GapFlushGauge::Measure(const cv::Mat& image, const cv::Mat& background) const {
  const auto start = std::chrono::steady_clock::now();
  const stripe::StripeExtractor extractor(options_.stripes, &sensor_);
  GapFlushResult result = MeasureStripes(extractor.Extract(image, background), image);
  result.milliseconds = Milliseconds(start);
  return result;
}

GapFlushResult GapFlushGauge::MeasureStripes(const stripe::StripeResult& stripes, const cv::Mat& frame) const {
  GapFlushResult result;
  result.stripe_result = stripes;
  // Saturated stripes lose their profile: that is the reason for anything they spoil.
  const std::string saturation = SaturationReason(stripes, options_.saturation_limit);
  auto fail = [&](GapFlushStatus status, const std::string& reason) {
    result.status = saturation.empty() ? status : GapFlushStatus::kSaturated;
    result.reason = saturation.empty() ? reason : saturation;
    return result;
  };
  if (stripes.status == stripe::StripeStatus::kNoStripes) return fail(GapFlushStatus::kNoStripes, stripes.reason);
  const bool ambiguous = stripes.status == stripe::StripeStatus::kAmbiguous;

  std::string reason;
  std::vector<JointCrossing> crossings = FindJointCrossings(sensor_, stripes, options_, frame, &reason);
  if (crossings.empty()) {
    if (ambiguous) return fail(GapFlushStatus::kAmbiguous, stripes.reason);
    // No joint, but stripes beyond the working range: moving the sensor is what the user can do.
    const std::string beyond = options_.check_working_range ? BeyondRangeReason(sensor_, stripes) : "";
    return beyond.empty() ? fail(GapFlushStatus::kNoJoint, reason) : fail(GapFlushStatus::kOutOfRange, beyond);
  }
  // One joint has one gap: the stripes that disagree with the others must not
  // steer the joint's direction or the surfaces either, so the geometry is
  // fitted again without them.
  std::vector<StripeGapFlush> set_aside;
  JointGeometry geometry;
  Consensus c;
  Limits limits{};
  std::vector<double> gaps, flushes;
  for (int pass = 0; pass < 2; ++pass) {
    geometry = FitJointGeometry(sensor_, crossings, options_);
    if (!geometry.ok) return fail(GapFlushStatus::kNoJoint, geometry.reason);
    result.stripes = PerStripe(sensor_, crossings, geometry);
    gaps.clear();
    flushes.clear();
    std::vector<size_t> measured;
    for (size_t k = 0; k < result.stripes.size(); ++k) {
      if (!std::isfinite(result.stripes[k].gap_mm)) continue;
      gaps.push_back(result.stripes[k].gap_mm);
      flushes.push_back(result.stripes[k].flush_mm);
      measured.push_back(k);
    }
    if (gaps.empty()) return fail(GapFlushStatus::kNoJoint, "no stripe gives an edge on both panels");
    // The stripes that agree give the totals (thesis eq. 5-10, 5-11).
    limits = LimitsFor(sensor_, geometry, options_);
    c = Agree(gaps, flushes, limits.agree_mm);
    for (size_t i = 0; i < measured.size(); ++i) {
      StripeGapFlush& s = result.stripes[measured[i]];
      s.used = c.used[i] && c.agreeing > 0;
      if (!s.used) s.note = "differs from the other stripes";
    }
    const int agreeing = c.agreeing;
    const bool refit = pass == 0 && agreeing >= StripesNeeded() && agreeing >= (static_cast<int>(gaps.size()) + 1) / 2 &&
                       agreeing < static_cast<int>(result.stripes.size());
    if (!refit) break;
    std::vector<JointCrossing> kept;
    for (size_t k = 0; k < crossings.size(); ++k) {
      if (result.stripes[k].used) {
        kept.push_back(crossings[k]);
      } else {
        set_aside.push_back(result.stripes[k]);
      }
    }
    crossings = std::move(kept);
  }
  result.reference_surface = geometry.reference_surface;
  result.measured_surface = geometry.measured_surface;
  result.joint_direction = geometry.joint_direction;
  result.across_joint = geometry.across_joint;
  result.joint_direction_assumed = geometry.joint_direction_assumed;
  // The agreement is judged over every stripe that gave values.
  int measured_count = static_cast<int>(gaps.size());
  for (const StripeGapFlush& s : set_aside) measured_count += std::isfinite(s.gap_mm);
  result.stripes.insert(result.stripes.end(), set_aside.begin(), set_aside.end());
  std::sort(result.stripes.begin(), result.stripes.end(), [](const StripeGapFlush& a, const StripeGapFlush& b) { return a.plane < b.plane; });
  double edge_z = 0;
  for (const Eigen::Vector3d& e : geometry.reference_edge) edge_z += e.z();
  result.distance_mm = edge_z / geometry.reference_edge.size();
  if (c.agreeing > 0) {
    result.gap_mm = c.gap_mm;
    result.flush_mm = c.flush_mm;
    result.gap_spread_mm = c.gap_spread_mm;
    result.flush_spread_mm = c.flush_spread_mm;
  }
  Judge(sensor_, options_, limits, StripesNeeded(), stripes, c, measured_count, &result);
  // Beyond the working range is said first: saturation there is one more reason to move the sensor.
  if (!saturation.empty() && result.status != GapFlushStatus::kOutOfRange) {
    result.status = GapFlushStatus::kSaturated;
    result.reason = saturation;
  }
  if (result.status == GapFlushStatus::kOk) result.verdict = VerdictFor(result.gap_mm, result.flush_mm, options_);
  return result;
}

GapFlushResult GapFlushGauge::Measure(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& backgrounds) const {
  if (images.empty()) throw Error("gap & flush: no images to measure");
  if (!backgrounds.empty() && backgrounds.size() != images.size()) {
    throw Error("gap & flush: " + std::to_string(images.size()) + " images but " + std::to_string(backgrounds.size()) +
                " laser-off images; give one per image or none");
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<GapFlushResult> results;
  for (size_t i = 0; i < images.size(); ++i) results.push_back(Measure(images[i], backgrounds.empty() ? cv::Mat() : backgrounds[i]));
  GapFlushResult combined = Combine(results);
  combined.milliseconds = Milliseconds(start);
  return combined;
}

GapFlushResult GapFlushGauge::Combine(const std::vector<GapFlushResult>& results) const {
  if (results.empty()) throw Error("gap & flush: no measurements to combine");
  std::vector<double> gaps, flushes;
  std::vector<size_t> ok;
  for (size_t i = 0; i < results.size(); ++i) {
    if (results[i].status != GapFlushStatus::kOk) continue;
    gaps.push_back(results[i].gap_mm);
    flushes.push_back(results[i].flush_mm);
    ok.push_back(i);
  }
  GapFlushResult combined;
  const int total = static_cast<int>(results.size());
  if (ok.empty()) {
    // Nothing conforms: the most common reason speaks for all.
    std::map<GapFlushStatus, int> counts;
    for (const GapFlushResult& r : results) ++counts[r.status];
    const auto most = std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    combined = *std::find_if(results.begin(), results.end(), [&](const GapFlushResult& r) { return r.status == most->first; });
    combined.reason = "no image could be measured (" + std::to_string(most->second) + " of " + std::to_string(total) +
                      " for this reason): " + combined.reason;
    combined.images_total = total;
    combined.images_used = 0;
    return combined;
  }
  const Consensus c = Agree(gaps, flushes, options_.outlier_mm);
  const int agreeing = c.agreeing;
  if (agreeing == 0 || agreeing < (static_cast<int>(ok.size()) + 1) / 2) {
    combined = results[ok.front()];
    combined.status = GapFlushStatus::kInconsistent;
    char text[200];
    std::snprintf(text, sizeof text, "the images disagree: %d of %zu measured images agree within %.3f mm", agreeing, ok.size(),
                  options_.outlier_mm);
    combined.reason = text;
    combined.verdict = Verdict::kNone;
    combined.images_total = total;
    combined.images_used = agreeing;
    return combined;
  }
  size_t first = ok.size();
  for (size_t i = 0; i < ok.size() && first == ok.size(); ++i)
    if (c.used[i]) first = i;
  combined = results[ok[first]];
  combined.gap_mm = c.gap_mm;
  combined.flush_mm = c.flush_mm;
  combined.gap_spread_mm = c.gap_spread_mm;
  combined.flush_spread_mm = c.flush_spread_mm;
  combined.images_total = total;
  combined.images_used = agreeing;
  combined.verdict = VerdictFor(combined.gap_mm, combined.flush_mm, options_);
  return combined;
}

GaugesByBayer::GaugesByBayer(const Sensor& sensor, GapFlushOptions options) : sensor_(sensor), options_(std::move(options)) {
  For(BayerPattern::kNone);  // checks the options now, not at the first frame
}

const GapFlushGauge& GaugesByBayer::For(BayerPattern bayer) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<GapFlushGauge>& gauge = gauges_[bayer];
  if (!gauge) {
    GapFlushOptions options = options_;
    if (bayer != BayerPattern::kNone) options.stripes.bayer = bayer;
    gauge = std::make_unique<GapFlushGauge>(sensor_, options);
  }
  return *gauge;
}

}  // namespace monosl::gapflush
