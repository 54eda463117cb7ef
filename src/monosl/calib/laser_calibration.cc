#include "monosl/calib/laser_calibration.h"

#include <opencv2/calib3d.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "monosl/calib/laser_refinement.h"
#include "monosl/core/error.h"
#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"
#include "monosl/stripe/extractor.h"

namespace monosl::calib {
namespace {

constexpr double kAssignPx = 5.0;  // a line joins the plane whose predicted stripe it lies within this of

// A stripe pixel's point on the target plane (camera frame), or NaN.
Eigen::Vector3d OnTarget(const PinholeCamera& camera, const Eigen::Vector2d& pixel, const Plane& target) {
  return PixelOnPlane(camera, pixel, target).value_or(Eigen::Vector3d::Constant(NAN));
}

Plane TargetPlane(const TargetView& v) {
  return Plane::ThroughPoint(v.camera_from_target.linear().col(2), v.camera_from_target.translation());
}

// Median image distance of a line's points from where `plane` puts the stripe on the view's target.
double DistanceToPredicted(const PinholeCamera& camera, const LineGroup& line, const Plane& plane, const TargetView& view) {
  const Plane target = TargetPlane(view);
  const Eigen::Vector3d direction = plane.normal.cross(target.normal);
  if (direction.norm() < 1e-9) return 1e300;
  const Eigen::Vector3d m = target.normal.cross(direction).normalized();
  std::vector<double> distances;
  for (size_t i = 0; i < line.pixels.size(); i += std::max<size_t>(1, line.pixels.size() / 30)) {
    const Eigen::Vector3d q = OnTarget(camera, line.pixels[i], target);
    if (!q.allFinite()) continue;
    const std::optional<Eigen::Vector3d> moved = LinePlaneIntersection(q, m, plane);
    if (moved) distances.push_back((camera.Project(*moved) - line.pixels[i]).norm());
  }
  if (distances.empty()) return 1e300;
  return Median(std::move(distances));
}

// The points of the lines numbered `plane`, on their views' targets.
std::vector<Eigen::Vector3d> LinePoints(const PinholeCamera& camera, const std::vector<TargetView>& views, int plane) {
  std::vector<Eigen::Vector3d> points;
  for (const TargetView& v : views) {
    if (!v.used) continue;
    const Plane target = TargetPlane(v);
    for (size_t g = 0; g < v.lines.size(); ++g) {
      if (v.line_plane[g] != plane) continue;
      for (const auto& p : v.lines[g].pixels) {
        const Eigen::Vector3d q = OnTarget(camera, p, target);
        if (q.allFinite()) points.push_back(q);
      }
    }
  }
  return points;
}

// Robust planes, one per laser line, from the lines' points on their targets.
std::vector<Plane> InitialPlanes(const PinholeCamera& camera, const std::vector<TargetView>& views, int lines,
                                 std::vector<int>* counts, std::vector<double>* rms_mm) {
  std::vector<Plane> planes(lines);
  counts->assign(lines, 0);
  rms_mm->assign(lines, 0.0);
  for (int plane = 0; plane < lines; ++plane) {
    const std::vector<Eigen::Vector3d> points = LinePoints(camera, views, plane);
    if (points.size() < 20) throw Error("laser calibration: laser line " + std::to_string(plane) + " was seen on too few targets to fit its plane");
    RobustPlaneOptions fitting;
    fitting.iterations = 300;
    fitting.seed = 3 + plane;
    const RobustPlaneFit fit = FitPlaneWithRefit(points, fitting);
    if (fit.status == RobustPlaneStatus::kOnOneLine) {
      throw Error("laser calibration: the points of laser line " + std::to_string(plane) +
                  " lie on one line: it was seen on one target pose only, or on poses that are not tilted to each other");
    }
    if (fit.status != RobustPlaneStatus::kOk) throw Error("laser calibration: no plane fits laser line " + std::to_string(plane));
    planes[plane] = fit.fit.plane;
    (*counts)[plane] = static_cast<int>(fit.fit.inliers.size());
    (*rms_mm)[plane] = fit.fit.rms_mm;
  }
  return planes;
}

// The stripe points that lie on the target itself: the line runs on over
// the wall, the floor and whatever holds the target, and only points on the
// target's plane belong to the fit. Without a laser-off image the target's
// own marks bend a stripe's profile where it runs beside them, so points
// within the profile's reach of a square edge or a circle's rim are left out too.
void KeepPointsOnTarget(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_target, const CalibrationTarget& target,
                        bool near_marks_too, double stripe_sigma_px, std::vector<LineGroup>* lines) {
  const Plane plane = Plane::ThroughPoint(camera_from_target.linear().col(2), camera_from_target.translation());
  const Eigen::Isometry3d target_from_camera = camera_from_target.inverse();
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const cv::Point3f& p : target.Points()) {
    x0 = std::min<double>(x0, p.x);
    x1 = std::max<double>(x1, p.x);
    y0 = std::min<double>(y0, p.y);
    y1 = std::max<double>(y1, p.y);
  }
  const double margin = target.Extent();
  const double reach_px = 3.0 * std::max(1.0, stripe_sigma_px) + 1.0;
  const double pitch = target.pitch_mm, radius = 0.5 * target.CircleDiameter();
  for (LineGroup& line : *lines) {
    std::vector<Eigen::Vector2d> kept;
    for (const Eigen::Vector2d& pixel : line.pixels) {
      const Eigen::Vector3d q = OnTarget(camera, pixel, plane);
      if (!q.allFinite()) continue;
      const Eigen::Vector3d b = target_from_camera * q;
      if (b.x() < x0 - margin || b.x() > x1 + margin || b.y() < y0 - margin || b.y() > y1 + margin) continue;
      if (near_marks_too) {
        const double mm_per_px = q.z() / camera.fx();
        if (target.kind == CalibrationTarget::Kind::kChessboard) {
          const double du = std::abs(b.x() / pitch - std::round(b.x() / pitch)) * pitch;
          const double dv = std::abs(b.y() / pitch - std::round(b.y() / pitch)) * pitch;
          const double clearance = std::min(du, dv);
          if (clearance / mm_per_px <= reach_px) continue;
        } else {
          // A stripe crosses a circle's rim squarely, so only its points on the disc, or on its
          // blurred rim, are spoilt: a stripe runs beside a rim for no more than a pixel or two.
          double from_rim = 1e300;
          for (const cv::Point3f& c : target.Points()) from_rim = std::min(from_rim, std::hypot(b.x() - c.x, b.y() - c.y) - radius);
          if (from_rim / mm_per_px <= std::max(1.5, stripe_sigma_px)) continue;
        }
      }
      kept.push_back(pixel);
    }
    line.pixels = std::move(kept);
  }
  lines->erase(std::remove_if(lines->begin(), lines->end(), [](const LineGroup& l) { return l.pixels.size() < 20; }), lines->end());
}

}  // namespace

void LaserCalibrationOptions::Check() const {
  const OptionCheck check("laser calibration options");
  check.Range("lines", lines, 0, 99, "(0: count them)");
  if (line_spacing_deg) {
    check.Rule(*line_spacing_deg > 0 && *line_spacing_deg < 45, "line_spacing_deg", *line_spacing_deg, "in (0, 45)°");
  }
  check.Range("min_poses", min_poses, 2, 1e6);
  check.Range("min_tilt_spread_deg", min_tilt_spread_deg, 0, 90, "°");
  check.Range("stripe_step", stripe_step, 1, 1e6, "px");
  stripes.Check();
}

namespace {

// The number of laser lines: as given, or the count most poses show (a
// reflection adds a line here and there, a missed line takes one away).
int LineCount(const std::vector<TargetView>& views, const LaserCalibrationOptions& options) {
  std::map<int, int> seen;
  for (const TargetView& v : views) {
    if (v.used) ++seen[static_cast<int>(v.lines.size())];
  }
  int most = 0, most_seen = 0;
  for (const auto& [count, poses] : seen) {
    if (poses >= most) {
      most = poses;
      most_seen = count;
    }
  }
  // More lines than asked for in most poses is another laser, not a reflection:
  // keeping the longest would number the planes wrongly.
  if (options.lines > 0 && most_seen > options.lines && 2 * most > static_cast<int>(views.size())) {
    throw Error("laser calibration: " + std::to_string(most) + " of " + std::to_string(views.size()) + " poses show " +
                std::to_string(most_seen) + " laser lines, but " + std::to_string(options.lines) +
                " were asked for; give the laser's line count (or 0 to count them)");
  }
  return options.lines > 0 ? options.lines : most_seen;
}

// Numbers the lines by order where a view shows them all (thesis: sorted by
// y); too many lines in a view (a reflection): the longest are kept. Returns
// how many views show every line.
int NumberCompleteViews(int lines, std::vector<TargetView>* views) {
  int complete = 0;
  for (TargetView& v : *views) {
    if (!v.used) continue;
    if (static_cast<int>(v.lines.size()) > lines) {
      std::sort(v.lines.begin(), v.lines.end(), [](const LineGroup& a, const LineGroup& b) { return a.pixels.size() > b.pixels.size(); });
      v.lines.resize(lines);
      std::sort(v.lines.begin(), v.lines.end(), [](const LineGroup& a, const LineGroup& b) { return a.across < b.across; });
    }
    v.line_plane.assign(v.lines.size(), -1);
    if (static_cast<int>(v.lines.size()) == lines) {
      for (int g = 0; g < lines; ++g) v.line_plane[g] = g;
      ++complete;
    }
  }
  return complete;
}

// Throws, naming every view and what it showed, unless enough views can be used.
void RequireUsableViews(const std::vector<TargetView>& views, int lines, int complete, const LaserCalibrationOptions& options) {
  int usable = 0;
  for (const TargetView& v : views) usable += v.used;
  auto explain = [&]() {
    std::string why;
    for (const TargetView& v : views) {
      why += (why.empty() ? " " : "; ") + v.name + ": " +
             (v.used ? std::to_string(v.lines.size()) + " of " + std::to_string(lines) + " laser lines" : v.reason);
    }
    return why.empty() ? std::string(" no views were given") : why;
  };
  if (usable > 0 && lines == 0) throw Error("laser calibration: no laser line found on any target; check the laser, the exposure and the pairs");
  if (usable < options.min_poses) {
    throw Error("laser calibration: " + std::to_string(usable) + " usable poses, at least " + std::to_string(options.min_poses) +
                " needed:" + explain());
  }
  if (complete < 2) throw Error("laser calibration: fewer than two poses show every laser line, so the lines cannot be numbered:" + explain());
}

// The largest angle between two used views' target planes; throws when it is
// too small, as the laser planes are then ill-conditioned.
double RequireTiltSpread(const std::vector<TargetView>& views, const LaserCalibrationOptions& options) {
  std::vector<Eigen::Vector3d> normals;
  for (const TargetView& v : views) {
    if (v.used) normals.push_back(v.camera_from_target.linear().col(2));
  }
  double spread = 0;
  for (size_t a = 0; a < normals.size(); ++a)
    for (size_t b = a + 1; b < normals.size(); ++b) spread = std::max(spread, AngleBetweenAxes(normals[a], normals[b]) * kDegPerRad);
  if (spread < options.min_tilt_spread_deg) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "laser calibration: the target planes differ by only %.1f° between poses, so the laser planes are poorly "
                  "determined; tilt the target at least %.1f° more between poses",
                  spread, options.min_tilt_spread_deg - spread);
    throw Error(text);
  }
  return spread;
}

// Views that miss a line: their lines numbered by where the planes put them.
void NumberIncompleteViews(const PinholeCamera& camera, const std::vector<Plane>& planes, std::vector<TargetView>* views) {
  const int lines = static_cast<int>(planes.size());
  for (TargetView& v : *views) {
    if (!v.used || static_cast<int>(v.lines.size()) == lines) continue;
    for (size_t g = 0; g < v.lines.size(); ++g) {
      int best = -1;
      double best_distance = kAssignPx;
      for (int p = 0; p < lines; ++p) {
        const double d = DistanceToPredicted(camera, v.lines[g], planes[p], v);
        if (d < best_distance) {
          best_distance = d;
          best = p;
        }
      }
      v.line_plane[g] = best;
    }
  }
}

// Each plane's point residuals in mm against the final planes and targets.
std::vector<PlaneReport> PlaneReports(const PinholeCamera& camera, const std::vector<TargetView>& views, const std::vector<Plane>& planes,
                                      const std::vector<double>& rms_px) {
  std::vector<PlaneReport> reports;
  const int lines = static_cast<int>(planes.size());
  for (int p = 0; p < lines; ++p) {
    double sum2 = 0;
    const std::vector<Eigen::Vector3d> points = LinePoints(camera, views, p);
    for (const Eigen::Vector3d& q : points) sum2 += std::pow(planes[p].SignedDistance(q), 2);
    const int n = static_cast<int>(points.size());
    PlaneReport report;
    report.plane = p;
    report.points = n;
    report.rms_mm = n ? std::sqrt(sum2 / n) : 0.0;
    report.rms_px = rms_px[p];
    if (p + 1 < lines) report.angle_to_next_deg = AngleBetweenAxes(planes[p].normal, planes[p + 1].normal) * kDegPerRad;
    reports.push_back(report);
  }
  return reports;
}

}  // namespace

LaserCalibrationResult CalibrateLaserFromViews(const PinholeCamera& camera, std::vector<TargetView> views,
                                               const LaserCalibrationOptions& options) {
  options.Check();
  LaserCalibrationResult result;
  const int lines = LineCount(views, options);
  const int complete = NumberCompleteViews(lines, &views);
  RequireUsableViews(views, lines, complete, options);
  result.tilt_spread_deg = RequireTiltSpread(views, options);

  // Planes from the complete views, then again with the others' lines numbered by them.
  std::vector<int> counts;
  std::vector<double> rms_mm;
  std::vector<Plane> planes = InitialPlanes(camera, views, lines, &counts, &rms_mm);
  NumberIncompleteViews(camera, planes, &views);
  planes = InitialPlanes(camera, views, lines, &counts, &rms_mm);

  std::vector<double> rms_px(lines, 0.0);
  if (options.refine) planes = RefineLaser(camera, planes, &views, options, &rms_px);
  result.planes = PlaneReports(camera, views, planes, rms_px);

  SensorParts parts;
  parts.camera = camera;
  parts.laser_planes = planes;
  parts.working_range = options.working_range;
  if (options.line_spacing_deg) parts.line_spacing_deg = options.line_spacing_deg;
  // Planes are numbered by the lines' order in the images, as the sensor file wants.
  std::vector<std::string> warnings;
  result.sensor = Sensor::FromParts(parts, &warnings, "laser calibration");
  result.warnings = warnings;
  result.views = std::move(views);
  return result;
}

LaserCalibrationResult CalibrateLaserWithRectangle(const PinholeCamera& camera,
                                                   const std::vector<std::pair<cv::Mat, cv::Mat>>& pairs,
                                                   const std::vector<std::string>& names, double width_mm,
                                                   double height_mm, const LaserCalibrationOptions& options) {
  options.Check();
  if (!(width_mm > 0 && height_mm > 0)) throw Error("laser calibration: the rectangle's size must be positive (--rectangle WxH in mm)");
  std::vector<TargetView> views;
  const stripe::StripeExtractor extractor(options.stripes);
  for (size_t k = 0; k < pairs.size(); ++k) {
    TargetView v;
    v.name = k < names.size() ? names[k] : "pair " + std::to_string(k);
    const cv::Mat& on = pairs[k].first;
    const cv::Mat& off = pairs[k].second;
    if (on.size() != off.size() || on.type() != off.type()) {
      v.reason = "the laser-on and laser-off images differ in size or type";
    } else if (on.cols != camera.width() || on.rows != camera.height()) {
      v.reason = "the images are not the camera's size";
    } else {
      const RectangleDetection d = DetectRectangle(off, camera);
      if (!d.found) {
        v.reason = d.reason;
      } else if (!SameTargetPosition(on, off, d)) {
        v.reason = "the target moved between the laser-on and the laser-off image (inconsistent pair)";
      } else {
        const RectanglePose pose = EstimateRectanglePose(d, camera, width_mm, height_mm);
        if (!pose.ok) {
          v.reason = pose.reason;
        } else {
          v.camera_from_target = pose.camera_from_target;
          // The sides' ends in the target frame, matched to the detected sides.
          const Eigen::Isometry3d target_from_camera = pose.camera_from_target.inverse();
          const std::array<Eigen::Vector3d, 4> corners{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(width_mm, 0, 0),
                                                       Eigen::Vector3d(width_mm, height_mm, 0), Eigen::Vector3d(0, height_mm, 0)};
          for (int side = 0; side < 4; ++side) {
            // Each detected vertex's nearest rectangle corner.
            auto nearest = [&](const Eigen::Vector2d& pixel) {
              const Eigen::Vector3d q = target_from_camera * OnTarget(camera, pixel, Plane::ThroughPoint(pose.camera_from_target.linear().col(2), pose.camera_from_target.translation()));
              int best = 0;
              for (int c = 1; c < 4; ++c) {
                if ((corners[c] - q).norm() < (corners[best] - q).norm()) best = c;
              }
              return corners[best];
            };
            v.edge_sides.push_back({nearest(d.vertices[side]), nearest(d.vertices[(side + 1) % 4])});
            v.edge_points.push_back(d.edges[side]);
          }
          const stripe::StripeResult stripes = extractor.Extract(on, off);
          v.lines = GroupLaserLines(stripes, camera);
          if (v.lines.empty()) {
            v.reason = "no laser line found on the target";
          } else {
            v.used = true;
          }
        }
      }
    }
    views.push_back(std::move(v));
  }
  return CalibrateLaserFromViews(camera, std::move(views), options);
}

LaserCalibrationResult CalibrateLaserWithTarget(const PinholeCamera& camera, const std::vector<cv::Mat>& images,
                                                const std::vector<cv::Mat>& laser_off, const std::vector<std::string>& names,
                                                const CalibrationTarget& target, const LaserCalibrationOptions& options) {
  options.Check();
  target.Check();
  if (!laser_off.empty() && laser_off.size() != images.size()) throw Error("laser calibration: give one laser-off image per image, or none");
  // Without laser-off images the target's light parts are bright too: only light well above them is the laser.
  stripe::StripeOptions stripe_options = options.stripes;
  if (laser_off.empty()) stripe_options.contrast_fraction = std::max(stripe_options.contrast_fraction, 0.45);
  const stripe::StripeExtractor extractor(stripe_options);
  const std::vector<cv::Point3f> target_points = target.Points();
  std::vector<TargetView> views;
  for (size_t k = 0; k < images.size(); ++k) {
    TargetView v;
    v.name = k < names.size() ? names[k] : "image " + std::to_string(k);
    if (images[k].cols != camera.width() || images[k].rows != camera.height()) {
      v.reason = "the image is not the camera's size";
      views.push_back(std::move(v));
      continue;
    }
    // The target is found on the laser-off image where there is one: the line crosses it in the other.
    const TargetDetection d = DetectTarget(laser_off.empty() ? images[k] : laser_off[k], target);
    if (!d.found) {
      v.reason = d.reason;
      views.push_back(std::move(v));
      continue;
    }
    cv::Vec3d r, t;
    cv::solvePnP(target_points, d.points, camera.CameraMatrixMat(), camera.DistortionMat(), r, t);
    cv::Mat rotation;
    cv::Rodrigues(r, rotation);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) v.camera_from_target.linear()(i, j) = rotation.at<double>(i, j);
      v.camera_from_target.translation()[i] = t[i];
    }
    for (size_t c = 0; c < d.points.size(); ++c) {
      v.corners.emplace_back(d.points[c].x, d.points[c].y);
      v.corner_points.emplace_back(target_points[c].x, target_points[c].y, target_points[c].z);
    }
    const stripe::StripeResult stripes = extractor.Extract(images[k], laser_off.empty() ? cv::Mat() : laser_off[k]);
    v.lines = GroupLaserLines(stripes, camera);
    // The marks' edges bend a stripe's brightness, not its colour: only a brightness signal
    // without a laser-off image loses the points beside them.
    const bool by_brightness = laser_off.empty() && stripes.laser_colour == LaserColour::kWhite;
    KeepPointsOnTarget(camera, v.camera_from_target, target, by_brightness, stripes.stripe_sigma_px, &v.lines);
    if (v.lines.empty()) {
      v.reason = "no laser line found on the " + std::string(target.circles() ? "plate" : "board");
    } else {
      v.used = true;
    }
    views.push_back(std::move(v));
  }
  return CalibrateLaserFromViews(camera, std::move(views), options);
}

}  // namespace monosl::calib
