#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/calib/chessboard.h"

namespace monosl::calib {

// A planar calibration target of known geometry: a chessboard (its inner
// corners), or a grid of dark circles on a light plate, symmetric or
// asymmetric (OpenCV's layouts; Halcon's plates are circle patterns).
struct CalibrationTarget {
  enum class Kind { kChessboard, kCircles, kAsymmetricCircles };
  Kind kind = Kind::kChessboard;
  BoardSize size;            // inner corners, or circles, COLSxROWS
  double pitch_mm = 25.0;    // square size, or the distance between neighbouring circle centres
  double circle_diameter_mm = 0.0;  // circles: their diameter; 0 = half the pitch
  double extent_mm = 0.0;           // how far the target's flat face reaches beyond its outermost points; 0 = two pitches

  static CalibrationTarget Chessboard(BoardSize size, double square_mm);
  static CalibrationTarget Circles(BoardSize size, double pitch_mm, bool asymmetric = false);

  // The points detected, in the target frame (mm, z = 0), in OpenCV's order.
  std::vector<cv::Point3f> Points() const;
  // "9×6 chessboard of 25 mm squares", "7×7 circle grid, 37.5 mm pitch".
  std::string Describe() const;
  bool circles() const { return kind != Kind::kChessboard; }
  double CircleDiameter() const { return circle_diameter_mm > 0 ? circle_diameter_mm : 0.5 * pitch_mm; }
  double Extent() const { return extent_mm > 0 ? extent_mm : 2.0 * pitch_mm; }
  void Check() const;  // throws monosl::Error naming the field and its range
};

struct TargetDetection {
  bool found = false;
  std::vector<cv::Point2f> points;  // sub-pixel, in the order of CalibrationTarget::Points
  std::string detector;             // which detector found it
  std::string reason;               // why not
  bool larger_target_in_view = false;  // a larger board is in view (ChessboardDetection::larger_board_in_view)
};

// Finds the target in an image (8- or 16-bit, mono or colour). Chessboards:
// DetectChessboard. Circle grids: OpenCV's findCirclesGrid, with a blob
// detector that also takes the large circles of a plate filling the view.
TargetDetection DetectTarget(const cv::Mat& image, const CalibrationTarget& target);

}  // namespace monosl::calib
