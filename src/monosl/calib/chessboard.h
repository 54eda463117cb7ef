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
  // Where the board in view is not of the size asked for: its size, in the
  // order of the size asked for (a smaller one where none is found).
  std::optional<BoardSize> board_in_view;
  // The board in view is larger than the size asked for. The pattern may
  // still be found in it (found): in one view a border row may have been
  // counted; in every view, the size given is wrong.
  bool larger_board_in_view = false;
};

// Finds a chessboard's inner corners: OpenCV's sector-based detector
// (findChessboardCornersSB) first, quick on any board and on a frame without
// one; where it fails and OpenCV's quick check sees a board, the classic
// detector (adaptive threshold, normalised image) refined by cornerSubPix.
// A board of another size is reported as such (board_in_view), never taken
// for the board asked for.
ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board);

// cornerSubPix on a board's corners (8-bit grey image), its window a quarter of the squares' size in the image.
void RefineCorners(const cv::Mat& grey, BoardSize board, std::vector<cv::Point2f>* corners);

// The board's corners in its own frame (mm): (i·square, j·square, 0).
std::vector<cv::Point3f> BoardPoints(BoardSize board, double square_mm);

}  // namespace monosl::calib
