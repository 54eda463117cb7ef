#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace monosl::calib {

struct BoardSize {
  int columns = 9;  // inner corners along the board's width
  int rows = 6;     // inner corners along its height
  int corners() const { return columns * rows; }
};

// Parses "9x6" (inner corners); throws monosl::Error.
BoardSize ParseBoardSize(const std::string& text);

struct ChessboardDetection {
  bool found = false;
  std::vector<cv::Point2f> corners;  // sub-pixel, row by row as OpenCV orders them
  std::string detector;              // which detector found it
  std::string reason;                // why not
};

// Finds a chessboard's inner corners. OpenCV's two detectors fail on
// different images (room light, a laser stripe across the board), so the
// classic detector (adaptive threshold, normalised image) is tried first and
// refined by cornerSubPix, then findChessboardCornersSB.
ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board);

// The board's corners in its own frame (mm): (i·square, j·square, 0).
std::vector<cv::Point3f> BoardPoints(BoardSize board, double square_mm);

}  // namespace monosl::calib
