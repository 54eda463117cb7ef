#include "monosl/calib/rectangle_target.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/calib/target_residuals.h"
#include "monosl/core/dark_regions.h"
#include "monosl/core/edge_points.h"
#include "monosl/core/fitting.h"
#include "monosl/core/grey_image.h"
#include "monosl/core/statistics.h"

namespace monosl::calib {
namespace {

// A side's line in undistorted pixels from its edge points (total least squares).
bool FitSide(const std::vector<Eigen::Vector2d>& points, const PinholeCamera& camera, Eigen::Vector3d* line) {
  const std::optional<ImageLine> fit = FitImageLine(points, camera);
  if (!fit) return false;
  *line = fit->homogeneous;
  return true;
}

// The largest convex dark quadrilateral clear of the image border, in the
// image's order; empty when there is none (`touching`: one touched the border).
std::vector<cv::Point> LargestDarkQuad(const cv::Mat& f, bool* touching) {
  double best_area = 0;
  std::vector<cv::Point> best;
  for (const auto& contour : RegionContours(DarkMask(f, 1.0), 0.002 * f.total(), false)) {
    const double area = cv::contourArea(contour);
    std::vector<cv::Point> quad;
    cv::approxPolyDP(contour, quad, 0.02 * cv::arcLength(contour, true), true);
    if (quad.size() != 4 || !cv::isContourConvex(quad)) continue;
    const cv::Rect box = cv::boundingRect(contour);
    if (box.x <= 1 || box.y <= 1 || box.x + box.width >= f.cols - 1 || box.y + box.height >= f.rows - 1) {
      *touching = true;
      continue;
    }
    if (area > best_area) {
      best_area = area;
      best = quad;
    }
  }
  return best;
}

// The vertices clockwise in the image, from the one nearest the top-left.
std::array<Eigen::Vector2d, 4> OrderVertices(const std::vector<cv::Point>& quad) {
  std::array<Eigen::Vector2d, 4> v;
  int first = 0;
  for (int k = 1; k < 4; ++k) {
    if (quad[k].x + quad[k].y < quad[first].x + quad[first].y) first = k;
  }
  for (int k = 0; k < 4; ++k) v[k] = Eigen::Vector2d(quad[(first + k) % 4].x, quad[(first + k) % 4].y);
  if ((v[1] - v[0]).x() * (v[3] - v[0]).y() - (v[1] - v[0]).y() * (v[3] - v[0]).x() < 0) std::swap(v[1], v[3]);
  return v;
}

// The plane's level just outside the quadrilateral less the rectangle's just inside it.
double QuadContrast(const cv::Mat& f, const std::vector<cv::Point>& quad) {
  cv::Mat inside = cv::Mat::zeros(f.size(), CV_8U);
  cv::fillConvexPoly(inside, quad, cv::Scalar(255));
  cv::Mat ring, eroded;
  cv::dilate(inside, ring, cv::Mat(), cv::Point(-1, -1), 8);
  cv::erode(inside, eroded, cv::Mat(), cv::Point(-1, -1), 8);
  return cv::mean(f, ring - inside)[0] - cv::mean(f, eroded)[0];
}

void RefineVerticesHarris(const cv::Mat& f, std::array<Eigen::Vector2d, 4>* v) {
  double low, high;
  cv::minMaxLoc(f, &low, &high);
  std::vector<cv::Point2f> corners;
  for (const auto& p : *v) corners.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  cv::Mat grey8;
  f.convertTo(grey8, CV_8U, 255.0 / std::max(1.0, high));
  cv::cornerSubPix(grey8, corners, cv::Size(7, 7), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  for (int k = 0; k < 4; ++k) (*v)[k] = Eigen::Vector2d(corners[k].x, corners[k].y);
}

// Edge points along each side; with kEdges the vertices follow from the
// sides' lines (undistorted, intersected, distorted back), twice. False (with
// the reason set) when a side has too few edge points or two sides are parallel.
bool TraceSides(const cv::Mat& f, const PinholeCamera& camera, VertexMethod method, std::array<Eigen::Vector2d, 4>* v,
                RectangleDetection* out) {
  const Eigen::Vector2d centre = 0.25 * ((*v)[0] + (*v)[1] + (*v)[2] + (*v)[3]);
  for (int round = 0; round < 2; ++round) {
    std::array<Eigen::Vector3d, 4> lines;
    for (int k = 0; k < 4; ++k) {
      out->edges[k] = EdgePointsAlong(f, (*v)[k], (*v)[(k + 1) % 4], centre, out->contrast);
      if (method == VertexMethod::kEdges && !FitSide(out->edges[k], camera, &lines[k])) {
        out->reason = "too few sharp edge points on a side of the rectangle (blurred, or something covers it)";
        return false;
      }
    }
    if (method == VertexMethod::kHarris) return true;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d x = lines[(k + 3) % 4].cross(lines[k]);
      if (std::abs(x.z()) < 1e-12) {
        out->reason = "two sides of the rectangle are parallel in the image";
        return false;
      }
      const Eigen::Vector2d undistorted = x.head<2>() / x.z();
      (*v)[k] = camera.NormalisedToPixel(camera.Distort(camera.PixelToNormalised(undistorted)));
    }
  }
  return true;
}

}  // namespace

RectangleDetection DetectRectangle(const cv::Mat& image, const PinholeCamera& camera, VertexMethod method) {
  RectangleDetection out;
  const cv::Mat f = GreyFloat(image);
  bool touching = false;
  const std::vector<cv::Point> quad = LargestDarkQuad(f, &touching);
  if (quad.empty()) {
    out.reason = touching ? "the rectangle is not fully visible: it touches the image border; move the target into view"
                          : "no dark rectangle on a light plane found";
    return out;
  }
  std::array<Eigen::Vector2d, 4> v = OrderVertices(quad);
  out.contrast = QuadContrast(f, quad);
  if (out.contrast <= 0) {
    out.reason = "the rectangle is not darker than the plane around it";
    return out;
  }
  if (method == VertexMethod::kHarris) RefineVerticesHarris(f, &v);
  if (!TraceSides(f, camera, method, &v, &out)) return out;
  out.vertices = v;
  out.found = true;
  return out;
}

namespace {

// A first pose from the four vertices by IPPE, with the width along the first
// side or along the second, whichever fits better. False when neither fits.
bool InitialRectanglePose(const std::vector<cv::Point2d>& vertices, double width_mm, double height_mm, cv::Vec3d* r, cv::Vec3d* t,
                          bool* width_first) {
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  double best_error = 1e300;
  for (bool along_first : {true, false}) {
    const double a = along_first ? width_mm : height_mm, b = along_first ? height_mm : width_mm;
    const std::vector<cv::Point3d> object{{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}};
    cv::Vec3d rotation, translation;
    if (!cv::solvePnP(object, vertices, identity, cv::noArray(), rotation, translation, false, cv::SOLVEPNP_IPPE)) continue;
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, rotation, translation, identity, cv::noArray(), projected);
    double error = 0;
    for (int k = 0; k < 4; ++k) error += cv::norm(projected[k] - vertices[k]);
    if (error < best_error) {
      best_error = error;
      *r = rotation;
      *t = translation;
      *width_first = along_first;
    }
  }
  return best_error < 1e300;
}

// Every edge point against its side (least squares on the pose); returns
// the RMS in pixels, 0 when there are too few points to refine.
double RefineOnEdges(const RectangleDetection& detection, const PinholeCamera& camera, const std::array<Eigen::Vector3d, 4>& corners,
                     double rotation[3], double translation[3]) {
  ceres::Problem problem;
  int count = 0;
  for (int k = 0; k < 4; ++k) {
    for (const Eigen::Vector2d& p : detection.edges[k]) {
      const auto n = camera.Undistort(p);
      if (!n) continue;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeResidual, 1, 3, 3>(
                                   new EdgeResidual(*n, corners[k], corners[(k + 1) % 4], camera.fx())),
                               new ceres::HuberLoss(1.0), rotation, translation);
      ++count;
    }
  }
  if (count < 12) return 0.0;
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return std::sqrt(2.0 * summary.final_cost / count);
}

}  // namespace

RectanglePose EstimateRectanglePose(const RectangleDetection& detection, const PinholeCamera& camera, double width_mm,
                                    double height_mm) {
  RectanglePose out;
  if (!detection.found) {
    out.reason = detection.reason;
    return out;
  }
  std::vector<cv::Point2d> vertices;
  for (const auto& p : detection.vertices) {
    const auto n = camera.Undistort(p);
    if (!n) {
      out.reason = "a vertex lies where the lens model cannot be inverted";
      return out;
    }
    vertices.emplace_back(n->x(), n->y());
  }
  cv::Vec3d best_r, best_t;
  bool width_first = true;
  if (!InitialRectanglePose(vertices, width_mm, height_mm, &best_r, &best_t, &width_first)) {
    out.reason = "no pose fits the rectangle's vertices";
    return out;
  }
  const double a = width_first ? width_mm : height_mm, b = width_first ? height_mm : width_mm;
  const std::array<Eigen::Vector3d, 4> corners{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(a, 0, 0), Eigen::Vector3d(a, b, 0),
                                               Eigen::Vector3d(0, b, 0)};
  double rotation[3] = {best_r[0], best_r[1], best_r[2]}, translation[3] = {best_t[0], best_t[1], best_t[2]};
  out.rms_px = RefineOnEdges(detection, camera, corners, rotation, translation);
  double matrix[9];
  ceres::AngleAxisToRotationMatrix(rotation, matrix);  // column-major
  Eigen::Matrix3d r;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) r(row, c) = matrix[c * 3 + row];
  out.camera_from_target.linear() = r;
  out.camera_from_target.translation() = Eigen::Vector3d(translation[0], translation[1], translation[2]);
  if (!width_first) {
    // Keep X along the width: turn the frame a quarter about its Z.
    Eigen::Isometry3d swap = Eigen::Isometry3d::Identity();
    swap.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    out.camera_from_target = out.camera_from_target * swap;
  }
  const Eigen::Vector3d normal = out.camera_from_target.linear().col(2);
  out.plane = Plane::ThroughPoint(normal, out.camera_from_target.translation());
  out.ok = true;
  return out;
}

bool SameTargetPosition(const cv::Mat& laser_on, const cv::Mat& laser_off, const RectangleDetection& detection) {
  if (laser_on.size() != laser_off.size() || laser_on.type() != laser_off.type() || !detection.found) return false;
  const cv::Mat on = GreyFloat(laser_on), off = GreyFloat(laser_off);
  // Where the target sits still the images agree at the edges (the laser
  // adds light only on its stripes); moved, every edge shows the shift.
  std::vector<double> differences;
  for (const auto& side : detection.edges) {
    for (const Eigen::Vector2d& p : side) {
      const double d = SampleBilinear(on, p.x(), p.y()) - SampleBilinear(off, p.x(), p.y());
      if (std::isfinite(d)) differences.push_back(std::abs(d));
    }
  }
  if (differences.empty()) return false;
  return Median(std::move(differences)) < 0.15 * detection.contrast;
}

}  // namespace monosl::calib
