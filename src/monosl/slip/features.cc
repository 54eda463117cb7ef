#include "monosl/slip/features.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "monosl/core/grey_image.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/slip/laser_line.h"
#include "monosl/slip/rectangle_outline.h"

namespace monosl::slip {
namespace {

constexpr int kMinEdgePoints = 10;
constexpr int kOutlinesTried = 3;     // the best outlines tried for sub-pixel edges, in order
constexpr int kFirstProfilePx = 6;    // the first edge search reaches this far across the outline's course
constexpr double kStepShare = 0.4;    // a fitted edge steps by at least this share of the label's contrast …
constexpr double kMinCoverage = 0.75; // … along at least this share of it

double Cross2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

const char* kEdgeNames[3] = {"end edge", "first side", "second side"};

void CheckFrame(const cv::Mat& image, const PinholeCamera& camera) {
  if (image.empty()) throw Error("slip: the image is empty");
  if (image.cols != camera.width() || image.rows != camera.height()) {
    throw Error("slip: the image is " + std::to_string(image.cols) + "×" + std::to_string(image.rows) +
                " but the sensor's camera is " + std::to_string(camera.width()) + "×" + std::to_string(camera.height()) +
                "; use the sensor file this camera was calibrated with");
  }
  if ((image.depth() != CV_8U && image.depth() != CV_16U) || (image.channels() != 1 && image.channels() != 3)) {
    throw Error("slip: images must be 8- or 16-bit, mono or colour (BGR)");
  }
}

// The sub-pixel edges of one outline: l1, l2, l4 (in outline order) and
// their points, or the reason the outline's edges cannot be measured.
struct EdgeFit {
  bool ok = false;
  std::string reason;
  std::array<ImageLine, 3> lines;
  std::array<std::vector<Eigen::Vector2d>, 3> points;
  Outline outline;  // its vertices moved onto the fitted edges
};

EdgeFit FitEdges(const cv::Mat& smooth, Outline outline, const ImageLine& laser, const PinholeCamera& camera, const FeatureOptions& options) {
  EdgeFit fit;
  auto to_image = [&](const Eigen::Vector2d& undistorted) {
    return camera.NormalisedToPixel(camera.Distort(camera.PixelToNormalised(undistorted)));
  };
  EdgeSampling sampling;
  const double clearance = options.laser_band_px + kFirstProfilePx;
  auto near_laser = [&](const Eigen::Vector2d& pixel) {
    const auto u = camera.UndistortPixel(pixel);
    return !u || std::abs(laser.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1))) < clearance;
  };
  // Edge points: l1 = v1 → v2, l2 = v1 → v0, l4 = v2 → v3 (corner first).
  // The outline's vertices are only good to a few pixels, so the edges are
  // sampled again along the first fit's lines, from its corners.
  const std::array<std::pair<int, int>, 3> spans = {{{1, 2}, {1, 0}, {2, 3}}};
  for (int round = 0; round < 2; ++round) {
    sampling.profile_half_px = round == 0 ? kFirstProfilePx : EdgeSampling().profile_half_px;
    const Eigen::Vector2d inside = 0.25 * (outline.v[0] + outline.v[1] + outline.v[2] + outline.v[3]);
    for (int k = 0; k < 3; ++k) {
      fit.points[k] = EdgePointsAlong(smooth, outline.v[spans[k].first], outline.v[spans[k].second], inside, outline.contrast[k], sampling,
                                      near_laser);
      const std::optional<ImageLine> line = FitImageLine(fit.points[k], camera, 3.0, kMinEdgePoints);
      if (!line) {
        char text[200];
        std::snprintf(text, sizeof text, "only %zu sharp points on the rectangle's %s, %d needed (blurred, covered or too short; its step %.1f grey levels)",
                      fit.points[k].size(), kEdgeNames[k], kMinEdgePoints, outline.contrast[k]);
        fit.reason = text;
        return fit;
      }
      fit.lines[k] = *line;
    }
    if (round == 1) break;
    const auto c1 = Intersect(fit.lines[0].homogeneous, fit.lines[1].homogeneous), c2 = Intersect(fit.lines[0].homogeneous, fit.lines[2].homogeneous);
    if (!c1 || !c2) break;
    // Far ends: the outline's ends moved onto the fitted sides.
    auto onto = [&](const ImageLine& line, const Eigen::Vector2d& pixel) {
      const Eigen::Vector2d u = camera.UndistortPixel(pixel).value_or(pixel);
      return to_image(line.centroid + (u - line.centroid).dot(line.direction) * line.direction);
    };
    outline.v[0] = onto(fit.lines[1], outline.v[0]);
    outline.v[3] = onto(fit.lines[2], outline.v[3]);
    outline.v[1] = to_image(*c1);
    outline.v[2] = to_image(*c2);
  }
  // Each fitted edge must be a step all along: a line that strays off the
  // label's edge (onto grain, into the face) steps only in part.
  const double typical = std::max({outline.contrast[0], outline.contrast[1], outline.contrast[2]});
  const Eigen::Vector2d inside = 0.25 * (outline.v[0] + outline.v[1] + outline.v[2] + outline.v[3]);
  for (int k = 0; k < 3; ++k) {
    const double coverage =
        StepCoverage(smooth, outline.v[spans[k].first], outline.v[spans[k].second], inside, kStepShare * typical);
    if (coverage < kMinCoverage) {
      char text[200];
      std::snprintf(text, sizeof text, "the rectangle's %s is not one straight edge: the image steps across it along only %.0f %% of it",
                    kEdgeNames[k], 100.0 * coverage);
      fit.reason = text;
      return fit;
    }
  }
  fit.outline = outline;
  fit.ok = true;
  return fit;
}

// Orders the edges (P1 → P2 so that the end edge and the sides make a
// right-handed pair in the image), finds the corners and the laser's
// crossings with the sides; false with a status when the laser does not
// cross both sides beyond their corners.
bool PlaceCorners(const EdgeFit& fit, const PinholeCamera& camera, SlipFeatures* out) {
  auto to_image = [&](const Eigen::Vector2d& undistorted) {
    return camera.NormalisedToPixel(camera.Distort(camera.PixelToNormalised(undistorted)));
  };
  const Outline& o = fit.outline;
  const bool swap = Cross2d(o.v[2] - o.v[1], o.v[0] - o.v[1]) < 0;
  out->end_edge = fit.lines[0];
  out->sides = swap ? std::array<ImageLine, 2>{fit.lines[2], fit.lines[1]} : std::array<ImageLine, 2>{fit.lines[1], fit.lines[2]};
  out->edge_points = fit.points;
  if (swap) std::swap(out->edge_points[1], out->edge_points[2]);
  for (int k = 0; k < 2; ++k) {
    const auto corner = Intersect(out->end_edge.homogeneous, out->sides[k].homogeneous);
    const auto crossing = Intersect(out->laser.homogeneous, out->sides[k].homogeneous);
    if (!corner || !crossing) {
      out->status = SlipStatus::kNoRectangle;
      out->reason = "the rectangle's end edge and a side are parallel in the image";
      return false;
    }
    const Eigen::Vector2d side_far = swap == (k == 0) ? o.v[3] : o.v[0];
    const Eigen::Vector2d side_corner = swap == (k == 0) ? o.v[2] : o.v[1];
    const Eigen::Vector2d direction = (side_far - side_corner).normalized();
    const double reach = (side_far - side_corner).norm();
    const double at = (to_image(*crossing) - side_corner).dot(direction);
    if (at < 0.02 * reach || at > reach + 3.0) {
      out->status = SlipStatus::kLaserMissesRectangle;
      out->reason = std::string("the laser line does not cross the rectangle's ") + (k == 0 ? "first" : "second") +
                    " side beyond its corner; move the object or the sensor";
      return false;
    }
    out->corners[k] = to_image(*corner);
    out->crossings[k] = to_image(*crossing);
  }
  return true;
}

}  // namespace

void FeatureOptions::Check() const {
  const OptionCheck check("slip feature options");
  check.Range("blur_sigma_px", blur_sigma_px, 0, 10, "px");
  check.Rule(min_area_fraction > 0 && min_area_fraction < 0.9, "min_area_fraction", min_area_fraction, "in (0, 0.9)");
  check.Range("laser_band_px", laser_band_px, 0, 100, "px");
}

SlipFeatures DetectSlipFeatures(const cv::Mat& image, const Sensor& sensor, const FeatureOptions& options) {
  options.Check();
  const PinholeCamera& camera = sensor.camera();
  CheckFrame(image, camera);
  SlipFeatures out;

  // The laser line first: the edges are sampled clear of it.
  std::optional<LaserLine> laser = FindLaserLine(image, sensor);
  if (!laser) {
    out.status = SlipStatus::kNoLaser;
    out.reason = "no laser line in the frame (laser off, or the object out of the working range)";
    return out;
  }
  out.laser = laser->line;
  out.laser_points = std::move(laser->pixels);

  cv::Mat smooth = GreyFloat(image);
  if (options.blur_sigma_px > 0) cv::GaussianBlur(smooth, smooth, cv::Size(0, 0), options.blur_sigma_px);
  // The search passes in turn, cheapest first, and in each the best outlines:
  // the first whose edges are all sharp is the rectangle.
  const OutlineSearch search{options.min_area_fraction, options.laser_band_px, sensor.stripe_direction() == StripeDirection::kAcross};
  bool uncrossed = false;
  std::string first_reason;
  SlipStatus first_status = SlipStatus::kNoRectangle;
  for (int pass = 0; pass < OutlinePasses(); ++pass) {
    std::vector<Outline> outlines = FindRectangleOutlines(smooth, out.laser, camera, search, pass, &uncrossed);
    for (size_t i = 0; i < outlines.size() && i < kOutlinesTried; ++i) {
      AlignOutline(smooth, &outlines[i]);
      const EdgeFit fit = FitEdges(smooth, outlines[i], out.laser, camera, options);
      if (!fit.ok) {
        if (first_reason.empty()) first_reason = fit.reason;
        continue;
      }
      out.whole_rectangle = fit.outline.whole;
      if (PlaceCorners(fit, camera, &out)) {
        out.status = SlipStatus::kOk;
        out.reason.clear();
        return out;
      }
      if (first_reason.empty()) {
        first_reason = out.reason;
        first_status = out.status;
      }
    }
  }
  if (!first_reason.empty()) {
    out.status = first_status;
    out.reason = first_reason;
  } else {
    out.status = uncrossed ? SlipStatus::kLaserMissesRectangle : SlipStatus::kNoRectangle;
    out.reason = uncrossed ? "the laser line does not cross the rectangle's sides; move the object or the sensor"
                           : "no dark region with three straight visible edges found (a rectangle partly out of view, or wholly in it)";
  }
  return out;
}

}  // namespace monosl::slip
