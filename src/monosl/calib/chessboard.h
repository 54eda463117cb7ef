#pragma once

#include <opencv2/core.hpp>
#include <optional>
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

// "9×6".
std::string ToString(BoardSize board);

struct ChessboardDetection {
  bool found = false;
  std::vector<cv::Point2f> corners;  // sub-pixel, row by row as OpenCV orders them
  std::string detector;              // which detector found it
  std::string reason;                // why not
  // Where no board of the size asked for is found: the chessboard in view, if
  // there is one, in the order of the size asked for (columns ≥ rows as there).
  std::optional<BoardSize> board_in_view;
  // True when board_in_view is larger than the size asked for: the size given
  // is wrong, since no view of the board asked for shows more corners.
  bool larger_board_in_view = false;
};

// Finds a chessboard's inner corners. OpenCV's two detectors fail on
// different images (room light, a laser stripe across the board), so the
// classic detector (adaptive threshold, normalised image) is tried first and
// refined by cornerSubPix, then findChessboardCornersSB. A board of another
// size is reported as such (board_in_view) and never taken for part of it.
ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board);

// The board's corners in its own frame (mm): (i·square, j·square, 0).
std::vector<cv::Point3f> BoardPoints(BoardSize board, double square_mm);

}  // namespace monosl::calib
