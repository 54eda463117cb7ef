#include "monosl/slip/features.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/core/dark_regions.h"
#include "monosl/core/error.h"
#include "monosl/slip/laser_line.h"

namespace monosl::slip {
namespace {

constexpr int kMinEdgePoints = 10;

double Cross2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Eigen::Vector2d ToEigen(const cv::Point& p) { return Eigen::Vector2d(p.x, p.y); }

// The outline of a dark region as the thesis's three visible edges:
// v[0] → v[1] a side (from where it leaves the view or the far vertex to
// the corner), v[1] → v[2] the end edge, v[2] → v[3] the other side.
struct Outline {
  std::array<Eigen::Vector2d, 4> v;
  bool whole = false;
  double area = 0;
};

bool AtBorder(const cv::Point& p, const cv::Size& size) {
  return p.x <= 1 || p.y <= 1 || p.x >= size.width - 2 || p.y >= size.height - 2;
}

// The polyline of the contour's one stretch inside the view, simplified to
// three segments; false when the region is not a partly visible rectangle.
bool PartialOutline(const std::vector<cv::Point>& contour, const cv::Size& size, Outline* out) {
  const int n = static_cast<int>(contour.size());
  int start = -1;  // first point inside the view after a border point
  int runs = 0;
  for (int i = 0; i < n; ++i) {
    const bool here = AtBorder(contour[i], size), before = AtBorder(contour[(i + n - 1) % n], size);
    if (!here && before) {
      start = i;
      ++runs;
    }
  }
  if (runs != 1) return false;
  std::vector<cv::Point> chain;
  for (int k = 0; k < n && !AtBorder(contour[(start + k) % n], size); ++k) chain.push_back(contour[(start + k) % n]);
  if (chain.size() < 4) return false;
  const double length = cv::arcLength(chain, false);
  for (double share : {0.01, 0.02, 0.035}) {
    std::vector<cv::Point> poly;
    cv::approxPolyDP(chain, poly, std::max(2.0, share * length), false);
    if (poly.size() != 4) continue;
    for (int k = 0; k < 4; ++k) out->v[k] = ToEigen(poly[k]);
    out->whole = false;
    return true;
  }
  return false;
}

enum class WholeFit { kOk, kNotARectangle, kNotCrossed };

// A rectangle wholly in view: its sides are the opposite pair the laser
// crosses, l1 the end nearer the laser.
WholeFit WholeOutline(const std::vector<cv::Point>& contour, const ImageLine& laser_undistorted, const PinholeCamera& camera,
                  Outline* out) {
  std::vector<cv::Point> quad;
  cv::approxPolyDP(contour, quad, 0.02 * cv::arcLength(contour, true), true);
  if (quad.size() != 4 || !cv::isContourConvex(quad)) return WholeFit::kNotARectangle;
  auto side_of_laser = [&](const cv::Point& p) {
    const auto u = camera.UndistortPixel(ToEigen(p));
    return u ? laser_undistorted.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1)) : 0.0;
  };
  std::array<double, 4> s;
  for (int k = 0; k < 4; ++k) s[k] = side_of_laser(quad[k]);
  // The laser crosses edge k when its two vertices lie on opposite sides of it.
  auto crosses = [&](int k) { return s[k] * s[(k + 1) % 4] < 0; };
  int first_side = -1;
  if (crosses(0) && crosses(2)) first_side = 0;
  if (crosses(1) && crosses(3)) first_side = 1;
  if (first_side < 0) return WholeFit::kNotCrossed;
  // Ends: edges first_side+1 and first_side+3; l1 is the one nearer the laser.
  const int end_a = (first_side + 1) % 4, end_b = (first_side + 3) % 4;
  auto end_distance = [&](int k) { return std::abs(s[k]) + std::abs(s[(k + 1) % 4]); };
  const int end = end_distance(end_a) <= end_distance(end_b) ? end_a : end_b;
  out->v[1] = ToEigen(quad[end]);
  out->v[2] = ToEigen(quad[(end + 1) % 4]);
  out->v[3] = ToEigen(quad[(end + 2) % 4]);
  out->v[0] = ToEigen(quad[(end + 3) % 4]);
  out->whole = true;
  return WholeFit::kOk;
}

}  // namespace

SlipFeatures DetectSlipFeatures(const cv::Mat& image, const Sensor& sensor, const FeatureOptions& options) {
  const PinholeCamera& camera = sensor.camera();
  if (image.empty()) throw Error("slip: the image is empty");
  if (image.cols != camera.width() || image.rows != camera.height()) {
    throw Error("slip: the image is " + std::to_string(image.cols) + "×" + std::to_string(image.rows) +
                " but the sensor's camera is " + std::to_string(camera.width()) + "×" + std::to_string(camera.height()) +
                "; use the sensor file this camera was calibrated with");
  }
  if ((image.depth() != CV_8U && image.depth() != CV_16U) || (image.channels() != 1 && image.channels() != 3)) {
    throw Error("slip: images must be 8- or 16-bit, mono or colour (BGR)");
  }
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

  // Dark regions: blur, Otsu threshold, the laser's light across a dark
  // region closed over, small regions dropped.
  const cv::Mat f = GreyFloat(image);
  cv::Mat dark = DarkMask(f, options.blur_sigma_px);
  const bool across = sensor.stripe_direction() == StripeDirection::kAcross;
  const int band = 2 * options.laser_band_px + 1;
  cv::morphologyEx(dark, dark, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, across ? cv::Size(1, band) : cv::Size(band, 1)));

  const std::vector<std::vector<cv::Point>> contours = RegionContours(dark, options.min_area_fraction * image.total(), true);
  Outline best;
  int best_index = -1;
  bool uncrossed = false;  // a rectangle in view that the laser does not cross
  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    const double area = cv::contourArea(contours[i]);
    if (area <= best.area) continue;
    Outline candidate;
    const bool touches = std::any_of(contours[i].begin(), contours[i].end(), [&](const cv::Point& p) { return AtBorder(p, image.size()); });
    bool ok = false;
    if (touches) {
      ok = PartialOutline(contours[i], image.size(), &candidate);
    } else {
      const WholeFit fit = WholeOutline(contours[i], out.laser, camera, &candidate);
      ok = fit == WholeFit::kOk;
      uncrossed = uncrossed || fit == WholeFit::kNotCrossed;
    }
    if (!ok) continue;
    candidate.area = area;
    best = candidate;
    best_index = i;
  }
  if (best_index < 0) {
    out.status = uncrossed ? SlipStatus::kLaserMissesRectangle : SlipStatus::kNoRectangle;
    out.reason = uncrossed ? "the laser line does not cross the rectangle's sides; move the object or the sensor"
                           : "no dark rectangle with three straight visible edges found";
    return out;
  }
  out.whole_rectangle = best.whole;

  // Levels for the edge contrast test.
  cv::Mat region = cv::Mat::zeros(image.size(), CV_8U);
  cv::drawContours(region, contours, best_index, cv::Scalar(255), cv::FILLED);
  const double dark_level = cv::mean(f, region)[0], light_level = cv::mean(f, ~region)[0];
  const double contrast = light_level - dark_level;
  if (contrast <= 0) {
    out.status = SlipStatus::kNoRectangle;
    out.reason = "the rectangle is not darker than the face around it";
    return out;
  }

  auto to_image = [&](const Eigen::Vector2d& undistorted) {
    return camera.NormalisedToPixel(camera.Distort(camera.PixelToNormalised(undistorted)));
  };
  // Sub-pixel edge points, clear of the laser band, and a line per edge.
  const Eigen::Vector2d inside = 0.25 * (best.v[0] + best.v[1] + best.v[2] + best.v[3]);
  EdgeSampling sampling;
  const double clearance = options.laser_band_px + sampling.profile_half_px;
  auto near_laser = [&](const Eigen::Vector2d& pixel) {
    const auto u = camera.UndistortPixel(pixel);
    return !u || std::abs(out.laser.homogeneous.dot(Eigen::Vector3d(u->x(), u->y(), 1))) < clearance;
  };
  // Edge points: l1 = v1 → v2, l2 = v1 → v0, l4 = v2 → v3 (corner first).
  // The outline's vertices are only good to a few pixels, so the edges are
  // sampled again along the first fit's lines, from its corners.
  const std::array<std::pair<int, int>, 3> spans = {{{1, 2}, {1, 0}, {2, 3}}};
  std::array<ImageLine, 3> lines;
  const char* names[3] = {"end edge", "first side", "second side"};
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < 3; ++k) {
      out.edge_points[k] = EdgePointsAlong(f, best.v[spans[k].first], best.v[spans[k].second], inside, contrast, sampling, near_laser);
      const std::optional<ImageLine> line = FitImageLine(out.edge_points[k], camera, 3.0, kMinEdgePoints);
      if (!line) {
        out.status = SlipStatus::kNoRectangle;
        out.reason = std::string("too few sharp points on the rectangle's ") + names[k] + " (blurred, covered or too short)";
        return out;
      }
      lines[k] = *line;
    }
    if (round == 1) break;
    const auto c1 = Intersect(lines[0].homogeneous, lines[1].homogeneous), c2 = Intersect(lines[0].homogeneous, lines[2].homogeneous);
    if (!c1 || !c2) break;
    // Far ends: the outline's ends moved onto the fitted sides.
    auto onto = [&](const ImageLine& line, const Eigen::Vector2d& pixel) {
      const Eigen::Vector2d u = camera.UndistortPixel(pixel).value_or(pixel);
      return to_image(line.centroid + (u - line.centroid).dot(line.direction) * line.direction);
    };
    best.v[0] = onto(lines[1], best.v[0]);
    best.v[3] = onto(lines[2], best.v[3]);
    best.v[1] = to_image(*c1);
    best.v[2] = to_image(*c2);
  }
  // Order P1 → P2 so that (P1P2, side direction) is right-handed in the image.
  const Eigen::Vector2d along_end = best.v[2] - best.v[1], along_side = best.v[0] - best.v[1];
  const bool swap = Cross2d(along_end, along_side) < 0;
  out.end_edge = lines[0];
  out.sides = swap ? std::array<ImageLine, 2>{lines[2], lines[1]} : std::array<ImageLine, 2>{lines[1], lines[2]};
  if (swap) std::swap(out.edge_points[1], out.edge_points[2]);

  // Corners and the laser's crossings with the sides; the laser must cross
  // each side beyond its corner.
  for (int k = 0; k < 2; ++k) {
    const auto corner = Intersect(out.end_edge.homogeneous, out.sides[k].homogeneous);
    const auto crossing = Intersect(out.laser.homogeneous, out.sides[k].homogeneous);
    if (!corner || !crossing) {
      out.status = SlipStatus::kNoRectangle;
      out.reason = "the rectangle's edges are parallel in the image";
      return out;
    }
    const Eigen::Vector2d side_far = swap == (k == 0) ? best.v[3] : best.v[0];
    const Eigen::Vector2d side_corner = swap == (k == 0) ? best.v[2] : best.v[1];
    const Eigen::Vector2d direction = (side_far - side_corner).normalized();
    const double reach = (side_far - side_corner).norm();
    const double at = (to_image(*crossing) - side_corner).dot(direction);
    if (at < 0.02 * reach || at > reach + 3.0) {
      out.status = SlipStatus::kLaserMissesRectangle;
      out.reason = "the laser line does not cross both sides of the rectangle; move the object or the sensor";
      return out;
    }
    out.corners[k] = to_image(*corner);
    out.crossings[k] = to_image(*crossing);
  }
  out.found = true;
  return out;
}

}  // namespace monosl::slip
