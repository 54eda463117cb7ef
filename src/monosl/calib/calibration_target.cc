#include "monosl/calib/calibration_target.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/dark_regions.h"
#include "monosl/core/error.h"
#include "monosl/core/grey_image.h"
#include "monosl/core/option_check.h"

namespace monosl::calib {
namespace {

}  // namespace

CalibrationTarget CalibrationTarget::Chessboard(BoardSize size, double square_mm) {
  CalibrationTarget t;
  t.kind = Kind::kChessboard;
  t.size = size;
  t.pitch_mm = square_mm;
  return t;
}

CalibrationTarget CalibrationTarget::Circles(BoardSize size, double pitch_mm, bool asymmetric) {
  CalibrationTarget t;
  t.kind = asymmetric ? Kind::kAsymmetricCircles : Kind::kCircles;
  t.size = size;
  t.pitch_mm = pitch_mm;
  return t;
}

void CalibrationTarget::Check() const {
  const OptionCheck check(std::string("calibration target (") + (circles() ? "circles" : "inner corners") + ")");
  check.Range("size.columns", size.columns, 2, 200);
  check.Range("size.rows", size.rows, 2, 200);
  check.Rule(pitch_mm > 0.01 && pitch_mm < 10000.0, "pitch_mm (the square size)", pitch_mm, "0.01…10000 mm");
  check.Rule(extent_mm >= 0.0 && extent_mm < 1e5, "extent_mm", extent_mm, "0 (two pitches) … 100000 mm");
  check.Rule(circle_diameter_mm >= 0.0 && circle_diameter_mm < pitch_mm, "circle_diameter_mm", circle_diameter_mm,
             "0 (half the pitch) or below the pitch");
}

std::vector<cv::Point3f> CalibrationTarget::Points() const {
  if (kind == Kind::kChessboard) return BoardPoints(size, pitch_mm);
  std::vector<cv::Point3f> points;
  for (int j = 0; j < size.rows; ++j) {
    for (int i = 0; i < size.columns; ++i) {
      // OpenCV's asymmetric grid: rows half a pitch apart, every other row shifted by half the column spacing.
      const double x = kind == Kind::kAsymmetricCircles ? (2 * i + j % 2) * pitch_mm : i * pitch_mm;
      const double y = kind == Kind::kAsymmetricCircles ? j * pitch_mm : j * pitch_mm;
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
    }
  }
  return points;
}

std::string CalibrationTarget::Describe() const {
  char text[120];
  if (kind == Kind::kChessboard) {
    std::snprintf(text, sizeof text, "%d×%d chessboard of %g mm squares", size.columns, size.rows, pitch_mm);
  } else {
    std::snprintf(text, sizeof text, "%d×%d %scircle grid, %g mm pitch", size.columns, size.rows,
                  kind == Kind::kAsymmetricCircles ? "asymmetric " : "", pitch_mm);
  }
  return text;
}

TargetDetection DetectTarget(const cv::Mat& image, const CalibrationTarget& target) {
  TargetDetection out;
  if (target.kind == CalibrationTarget::Kind::kChessboard) {
    const ChessboardDetection d = DetectChessboard(image, target.size);
    out.found = d.found;
    out.points = d.corners;
    out.detector = d.detector;
    out.reason = d.reason;
    out.larger_target_in_view = d.larger_board_in_view;
    return out;
  }
  const cv::Mat grey = Grey8(image);
  const cv::Size pattern(target.size.columns, target.size.rows);
  const int flags = target.kind == CalibrationTarget::Kind::kAsymmetricCircles ? cv::CALIB_CB_ASYMMETRIC_GRID : cv::CALIB_CB_SYMMETRIC_GRID;
  std::vector<cv::Point2f> centres;
  if (cv::findCirclesGrid(grey, pattern, centres, flags)) {
    out.found = true;
    out.points = centres;
    out.detector = "findCirclesGrid";
    return out;
  }
  // A plate close up: circles larger than the default blob detector keeps.
  cv::SimpleBlobDetector::Params params;
  params.minArea = 16;
  params.maxArea = static_cast<float>(0.25 * grey.total() / (target.size.columns * target.size.rows));
  params.filterByConvexity = false;
  if (params.maxArea > params.minArea &&
      cv::findCirclesGrid(grey, pattern, centres, flags, cv::SimpleBlobDetector::create(params))) {
    out.found = true;
    out.points = centres;
    out.detector = "findCirclesGrid (large circles)";
    return out;
  }
  out.reason = "no " + target.Describe() + " found (partly out of view, occluded, blurred, or another grid size)";
  return out;
}

}  // namespace monosl::calib
