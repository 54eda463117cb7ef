#include "monosl/gapflush/gauge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include "monosl/core/error.h"
#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/statistics.h"
#include "monosl/gapflush/joint_crossings.h"
#include "monosl/gapflush/rounded_edge.h"
#include "monosl/stripe/extractor.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::gapflush {
namespace {

constexpr int kRefinements = 3;           // rounds of surface window → edge points
constexpr double kInlierFloorMm = 0.02;   // surface fit inlier band, at least
constexpr double kInlierNoiseFactor = 4.0;

// The point where a pixel's ray meets a plane (laser frame), or NaN.
Eigen::Vector3d RayOnPlane(const Sensor& sensor, const Eigen::Vector2d& pixel, const Plane& plane_laser) {
  const std::optional<Eigen::Vector3d> point =
      PixelOnPlane(sensor.camera(), pixel, plane_laser.TransformedBy(sensor.camera_from_laser()));
  return point ? sensor.laser_from_camera() * *point : Eigen::Vector3d::Constant(NAN);
}

// pass or fail against the tolerances given, none without any.
Verdict VerdictFor(double gap, double flush, const GapFlushOptions& o) {
  if (!o.gap_tolerance && !o.flush_tolerance) return Verdict::kNone;
  bool pass = true;
  if (o.gap_tolerance) pass = pass && std::abs(gap - o.gap_tolerance->nominal_mm) <= o.gap_tolerance->tolerance_mm;
  if (o.flush_tolerance) pass = pass && std::abs(flush - o.flush_tolerance->nominal_mm) <= o.flush_tolerance->tolerance_mm;
  return pass ? Verdict::kPass : Verdict::kFail;
}

// A plane with its normal towards the sensor (the laser origin).
Plane FacingSensor(Plane p) { return p.offset < 0 ? p.Flipped() : p; }

struct PanelFit {
  bool ok = false;
  Plane plane;
  double rms = 0;
};

// Robust plane through the panel's surface windows: profile points between
// `exclusion` and `exclusion + window` behind each stripe's edge point.
PanelFit FitPanel(const std::vector<const PanelProfile*>& profiles, const std::vector<Eigen::Vector3d>& edges,
                  const Eigen::Vector3d& gapward, double exclusion, double window) {
  std::vector<Eigen::Vector3d> points;
  for (size_t k = 0; k < profiles.size(); ++k) {
    for (const ProfilePoint& p : profiles[k]->points) {
      const double behind = (edges[k] - p.laser).dot(gapward);
      if (behind >= exclusion && behind <= exclusion + window) points.push_back(p.laser);
    }
  }
  PanelFit out;
  if (points.size() < 6) return out;
  // The inlier band follows the points' own scatter about a first fit.
  const PlaneFit first = FitPlane(points);  // fails if every point lies on one stripe
  if (!first.ok) return out;
  std::vector<double> residuals;
  for (const Eigen::Vector3d& p : points) residuals.push_back(std::abs(first.plane.SignedDistance(p)));
  const double sigma = 1.4826 * Median(residuals);
  const double band = std::max(kInlierFloorMm, kInlierNoiseFactor * sigma);
  const PlaneFit fit = FitPlaneRobust(points, band, 100, 7);
  if (!fit.ok) return out;
  out.ok = true;
  out.plane = FacingSensor(fit.plane);
  out.rms = fit.rms_mm;
  return out;
}

// Single-stripe surface: the plane through the profile line, square to the laser plane.
PanelFit FitPanelOnOneStripe(const PanelProfile& profile, const Eigen::Vector3d& edge, const Eigen::Vector3d& gapward,
                             double exclusion, double window, const Plane& laser_plane) {
  std::vector<Eigen::Vector3d> points;
  for (const ProfilePoint& p : profile.points) {
    const double behind = (edge - p.laser).dot(gapward);
    if (behind >= exclusion && behind <= exclusion + window) points.push_back(p.laser);
  }
  PanelFit out;
  const LineFit line = FitLine(points);
  if (points.size() < 4 || !line.ok) return out;
  const Eigen::Vector3d normal = line.direction.cross(laser_plane.normal);
  if (normal.norm() < 1e-9) return out;
  out.plane = FacingSensor(Plane::ThroughPoint(normal, line.point));
  out.rms = line.rms_mm;
  out.ok = true;
  return out;
}

}  // namespace

GapFlushGauge::GapFlushGauge(const Sensor& sensor, GapFlushOptions options) : sensor_(sensor), options_(std::move(options)) {
  options_.Check();
}

GapFlushResult GapFlushGauge::Measure(const cv::Mat& image, const cv::Mat& background) const {
  const auto start = std::chrono::steady_clock::now();
  const stripe::StripeExtractor extractor(options_.stripes, &sensor_);
  GapFlushResult result = MeasureStripes(extractor.Extract(image, background));
  result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

GapFlushResult GapFlushGauge::MeasureStripes(const stripe::StripeResult& stripes) const {
  GapFlushResult result;
  result.stripe_result = stripes;
  std::string saturation_reason;  // set below; takes precedence over what saturation spoils
  auto fail = [&](GapFlushStatus status, const std::string& reason) {
    result.status = saturation_reason.empty() ? status : GapFlushStatus::kSaturated;
    result.reason = saturation_reason.empty() ? reason : saturation_reason;
    return result;
  };
  if (stripes.status == stripe::StripeStatus::kNoStripes) return fail(GapFlushStatus::kNoStripes, stripes.reason);
  // Saturated stripes lose their profile: say so before anything they spoil.
  double saturated = 0, points = 0;
  for (const stripe::StripePiece& p : stripes.pieces) {
    if (p.plane < 0) continue;
    saturated += p.saturated_fraction * p.points.size();
    points += p.points.size();
  }
  const double saturated_share = points > 0 ? saturated / points : 0.0;
  if (saturated_share > options_.saturation_limit) {
    char text[160];
    std::snprintf(text, sizeof text, "%.0f%% of the stripe points are saturated; lower the gain or the exposure",
                  100.0 * saturated_share);
    saturation_reason = text;
  }

  std::string reason;
  const std::vector<JointCrossing> crossings = FindJointCrossings(sensor_, stripes, options_, &reason);
  if (crossings.empty()) {
    return fail(stripes.status == stripe::StripeStatus::kAmbiguous ? GapFlushStatus::kAmbiguous : GapFlushStatus::kNoJoint, stripes.status == stripe::StripeStatus::kAmbiguous ? stripes.reason : reason);
  }
  const size_t n = crossings.size();
  const bool radius = options_.edge == EdgeModel::kRadius;
  const double r = radius ? options_.edge_radius_mm : 0.0;
  const double exclusion = options_.edge_exclusion_mm + r;

  std::vector<Plane> laser_planes;
  for (const JointCrossing& c : crossings) laser_planes.push_back(sensor_.PlaneInLaser(c.plane));

  // First edge guesses: the stripes' image ends on their laser planes.
  std::vector<Eigen::Vector3d> ref_edge(n), meas_edge(n);
  for (size_t k = 0; k < n; ++k) {
    ref_edge[k] = RayOnPlane(sensor_, crossings[k].reference.joint_end_px, laser_planes[k]);
    meas_edge[k] = RayOnPlane(sensor_, crossings[k].measured.joint_end_px, laser_planes[k]);
    if (!ref_edge[k].allFinite() || !meas_edge[k].allFinite()) return fail(GapFlushStatus::kNoJoint, "a stripe end at the joint cannot be triangulated");
  }
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) across += meas_edge[k] - ref_edge[k];
  across.normalize();

  std::vector<const PanelProfile*> ref_profiles, meas_profiles;
  for (const JointCrossing& c : crossings) {
    ref_profiles.push_back(&c.reference);
    meas_profiles.push_back(&c.measured);
  }
  PanelFit ref_fit, meas_fit;
  Eigen::Vector3d joint = Eigen::Vector3d::UnitY();
  std::vector<bool> edge_ok(n, true);
  for (int round = 0; round < kRefinements; ++round) {
    if (n >= 2) {
      ref_fit = FitPanel(ref_profiles, ref_edge, across, exclusion, options_.surface_window_mm);
      meas_fit = FitPanel(meas_profiles, meas_edge, -across, exclusion, options_.surface_window_mm);
    } else {
      ref_fit = FitPanelOnOneStripe(crossings[0].reference, ref_edge[0], across, exclusion, options_.surface_window_mm, laser_planes[0]);
      meas_fit = FitPanelOnOneStripe(crossings[0].measured, meas_edge[0], -across, exclusion, options_.surface_window_mm, laser_planes[0]);
    }
    if (!ref_fit.ok || !meas_fit.ok) {
      return fail(GapFlushStatus::kNoJoint, std::string("too few points on the ") + (!ref_fit.ok ? "reference" : "measured") +
                                  " panel's surface window to fit its surface");
    }
    const Eigen::Vector3d n_ref = ref_fit.plane.normal;
    // The joint's direction: through the edge points of both panels, in the reference surface.
    if (n >= 2) {
      const LineFit ref_line = FitLine(ref_edge), meas_line = FitLine(meas_edge);
      Eigen::Vector3d d = ref_line.direction;
      if (meas_line.ok) d += (meas_line.direction.dot(d) < 0 ? -1.0 : 1.0) * meas_line.direction;
      joint = d - d.dot(n_ref) * n_ref;
    } else {
      joint = laser_planes[0].normal - laser_planes[0].normal.dot(n_ref) * n_ref;
    }
    joint.normalize();
    across = joint.cross(n_ref).normalized();
    double sense = 0;
    for (size_t k = 0; k < n; ++k) sense += (meas_edge[k] - ref_edge[k]).dot(across);
    if (sense < 0) across = -across;

    // Edge points on this round's surfaces.
    if (!radius) {
      for (size_t k = 0; k < n; ++k) {
        ref_edge[k] = RayOnPlane(sensor_, crossings[k].reference.joint_end_px, ref_fit.plane);
        meas_edge[k] = RayOnPlane(sensor_, crossings[k].measured.joint_end_px, meas_fit.plane);
      }
    } else {
      std::vector<const std::vector<ProfilePoint>*> ref_points, meas_points;
      for (const JointCrossing& c : crossings) {
        ref_points.push_back(&c.reference.points);
        meas_points.push_back(&c.measured.points);
      }
      const RoundedEdgeFit a = FitRoundedEdges(ref_points, ref_fit.plane, across, joint, r, ref_edge, laser_planes, ref_fit.rms);
      const RoundedEdgeFit b = FitRoundedEdges(meas_points, meas_fit.plane, -across, joint, r, meas_edge, laser_planes, meas_fit.rms);
      if (!a.ok || !b.ok) {
        return fail(GapFlushStatus::kNoJoint, std::string("no rounded edge of radius ") + std::to_string(r).substr(0, 4) + " mm fits the " +
                                    (!a.ok ? "reference" : "measured") + " panel's profiles; check --edge");
      }
      for (size_t k = 0; k < n; ++k) {
        edge_ok[k] = a.used[k] && b.used[k] && a.outermost[k].allFinite() && b.outermost[k].allFinite();
        if (a.outermost[k].allFinite()) ref_edge[k] = a.outermost[k];
        if (b.outermost[k].allFinite()) meas_edge[k] = b.outermost[k];
      }
    }
  }
  result.reference_surface = ref_fit.plane;
  result.measured_surface = meas_fit.plane;
  result.joint_direction = joint;
  result.across_joint = across;

  // Gap and flush per stripe.
  const Plane& reference = ref_fit.plane;
  const Plane& measured = meas_fit.plane;
  std::vector<double> gaps, flushes;
  for (size_t k = 0; k < n; ++k) {
    StripeGapFlush s;
    s.plane = crossings[k].plane;
    s.reference_edge = ref_edge[k];
    s.measured_edge = meas_edge[k];
    const Eigen::Isometry3d camera_from_laser = sensor_.camera_from_laser();
    s.reference_edge_px = sensor_.camera().Project(camera_from_laser * ref_edge[k]);
    s.measured_edge_px = sensor_.camera().Project(camera_from_laser * meas_edge[k]);
    if (!edge_ok[k]) {
      s.note = "its profile does not follow the rounded edge the other stripes show";
    } else {
      s.gap_mm = (meas_edge[k] - ref_edge[k]).dot(across);
      // The measured surface at its edge, straight above or below it along the reference normal.
      const double along = measured.normal.dot(reference.normal);
      const Eigen::Vector3d on_measured = meas_edge[k] - measured.SignedDistance(meas_edge[k]) / along * reference.normal;
      s.flush_mm = reference.SignedDistance(on_measured);
      gaps.push_back(s.gap_mm);
      flushes.push_back(s.flush_mm);
    }
    result.stripes.push_back(s);
  }
  if (gaps.empty()) return fail(GapFlushStatus::kNoJoint, "no stripe gives an edge on both panels");

  // Outlier test against the median, then the totals (thesis eq. 5-10, 5-11).
  const double gap_median = Median(gaps), flush_median = Median(flushes);
  std::vector<double> used_gaps, used_flushes;
  for (StripeGapFlush& s : result.stripes) {
    if (!std::isfinite(s.gap_mm)) continue;
    s.used = std::abs(s.gap_mm - gap_median) <= options_.outlier_mm && std::abs(s.flush_mm - flush_median) <= options_.outlier_mm;
    if (!s.used) {
      s.note = "differs from the other stripes";
      continue;
    }
    used_gaps.push_back(s.gap_mm);
    used_flushes.push_back(s.flush_mm);
  }
  double edge_z = 0;
  for (const Eigen::Vector3d& e : ref_edge) edge_z += e.z();
  result.distance_mm = edge_z / n;
  if (!used_gaps.empty()) {
    result.gap_mm = std::accumulate(used_gaps.begin(), used_gaps.end(), 0.0) / used_gaps.size();
    result.flush_mm = std::accumulate(used_flushes.begin(), used_flushes.end(), 0.0) / used_flushes.size();
    result.gap_spread_mm = StandardDeviation(used_gaps);
    result.flush_spread_mm = StandardDeviation(used_flushes);
  }

  // Trust.
  char text[256];
  const int used = static_cast<int>(used_gaps.size());
  if (!saturation_reason.empty()) {
    result.status = GapFlushStatus::kSaturated;
    result.reason = saturation_reason;
  } else if (options_.check_working_range && sensor_.working_range() && !sensor_.working_range()->Contains(result.distance_mm)) {
    std::snprintf(text, sizeof text, "the joint is %.1f mm from the sensor, outside its working range %.0f–%.0f mm",
                  result.distance_mm, sensor_.working_range()->min_mm, sensor_.working_range()->max_mm);
    result.status = GapFlushStatus::kOutOfRange;
    result.reason = text;
  } else if (used < options_.min_stripes) {
    std::snprintf(text, sizeof text, "only %d stripe(s) agree on the joint, %d needed (%zu crossed it)", used,
                  options_.min_stripes, n);
    result.status = stripes.status == stripe::StripeStatus::kAmbiguous ? GapFlushStatus::kAmbiguous : GapFlushStatus::kTooFewStripes;
    result.reason = stripes.status == stripe::StripeStatus::kAmbiguous ? stripes.reason : text;
  } else if (used < static_cast<int>((gaps.size() + 1) / 2)) {
    std::snprintf(text, sizeof text, "the stripes disagree: only %d of %zu agree within %.3f mm", used, gaps.size(),
                  options_.outlier_mm);
    result.status = GapFlushStatus::kInconsistent;
    result.reason = text;
  } else if (*std::max_element(used_gaps.begin(), used_gaps.end()) - *std::min_element(used_gaps.begin(), used_gaps.end()) >
                 options_.max_spread_mm ||
             *std::max_element(used_flushes.begin(), used_flushes.end()) -
                     *std::min_element(used_flushes.begin(), used_flushes.end()) > options_.max_spread_mm) {
    std::snprintf(text, sizeof text, "the stripes' values spread more than %.3f mm", options_.max_spread_mm);
    result.status = GapFlushStatus::kInconsistent;
    result.reason = text;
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
  std::vector<double> gaps, flushes;
  for (const GapFlushResult& r : results) {
    if (r.status != GapFlushStatus::kOk) continue;
    gaps.push_back(r.gap_mm);
    flushes.push_back(r.flush_mm);
  }
  GapFlushResult combined;
  if (gaps.empty()) {
    // Nothing conforms: report the most common reason.
    std::map<GapFlushStatus, int> counts;
    for (const GapFlushResult& r : results) ++counts[r.status];
    const auto most = std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const GapFlushResult& r : results) {
      if (r.status == most->first) {
        combined = r;
        break;
      }
    }
    combined.reason = "no image could be measured (" + std::to_string(most->second) + " of " + std::to_string(results.size()) +
                      " for this reason): " + combined.reason;
  } else {
    const double gap_median = Median(gaps), flush_median = Median(flushes);
    std::vector<double> kept_gaps, kept_flushes;
    const GapFlushResult* first_kept = nullptr;
    for (const GapFlushResult& r : results) {
      if (r.status != GapFlushStatus::kOk || std::abs(r.gap_mm - gap_median) > options_.outlier_mm ||
          std::abs(r.flush_mm - flush_median) > options_.outlier_mm) {
        continue;
      }
      if (!first_kept) first_kept = &r;
      kept_gaps.push_back(r.gap_mm);
      kept_flushes.push_back(r.flush_mm);
    }
    combined = *first_kept;
    combined.gap_mm = std::accumulate(kept_gaps.begin(), kept_gaps.end(), 0.0) / kept_gaps.size();
    combined.flush_mm = std::accumulate(kept_flushes.begin(), kept_flushes.end(), 0.0) / kept_flushes.size();
    combined.gap_spread_mm = StandardDeviation(kept_gaps);
    combined.flush_spread_mm = StandardDeviation(kept_flushes);
    combined.images_used = static_cast<int>(kept_gaps.size());
    combined.verdict = VerdictFor(combined.gap_mm, combined.flush_mm, options_);
  }
  combined.images_total = static_cast<int>(images.size());
  if (gaps.empty()) combined.images_used = 0;
  combined.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return combined;
}

}  // namespace monosl::gapflush
