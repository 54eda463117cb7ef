#include "monosl/calib/chessboard.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>

#include "monosl/core/error.h"
#include "monosl/core/grey_image.h"

namespace monosl::calib {

BoardSize ParseBoardSize(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    if (x != std::string::npos) {
      size_t a = 0, b = 0;
      const int columns = std::stoi(text.substr(0, x), &a), rows = std::stoi(text.substr(x + 1), &b);
      if (a == x && b == text.size() - x - 1 && columns >= 2 && rows >= 2) return {columns, rows};
    }
  } catch (const std::exception&) {
  }
  throw Error("board size must be the inner corners as COLSxROWS (e.g. 9x6), got '" + text + "'");
}

std::string ToString(BoardSize board) { return std::to_string(board.columns) + "×" + std::to_string(board.rows); }

std::vector<cv::Point3f> BoardPoints(BoardSize board, double square_mm) {
  std::vector<cv::Point3f> points;
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i < board.columns; ++i) points.emplace_back(static_cast<float>(i * square_mm), static_cast<float>(j * square_mm), 0.0f);
  return points;
}

namespace {

ChessboardDetection NotFound(BoardSize board) {
  ChessboardDetection out;
  out.reason = "no " + ToString(board) + " chessboard found (partly out of view, occluded, blurred, or another board size)";
  return out;
}

// The chessboard in view, whatever its size: the sector-based detector grows
// the smallest pattern to the whole board (CALIB_CB_LARGER) and reports its
// size. Written in the order of `asked` (the longer side first if it is so).
std::optional<BoardSize> BoardInView(const cv::Mat& grey, BoardSize asked) {
  std::vector<cv::Point2f> corners;
  cv::Mat meta;
  if (!cv::findChessboardCornersSB(grey, cv::Size(3, 3), corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_LARGER, meta)) {
    return std::nullopt;
  }
  const int longer = std::max(meta.cols, meta.rows), shorter = std::min(meta.cols, meta.rows);
  return asked.columns >= asked.rows ? BoardSize{longer, shorter} : BoardSize{shorter, longer};
}

bool Contains(BoardSize outer, BoardSize inner) { return outer.columns >= inner.columns && outer.rows >= inner.rows; }

}  // namespace

ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board) {
  ChessboardDetection out;
  const cv::Mat grey = Grey8(image);
  const cv::Size pattern(board.columns, board.rows);
  std::vector<cv::Point2f> corners;
  // On a large frame the board is looked for in a copy of at most 1600 px a
  // side first: on a frame without a board (noise, the wrong scene) both
  // detectors and OpenCV's quick check take minutes at full size. Where the
  // copy shows the board, the detectors run at full size as on a small frame.
  cv::Mat small = grey;
  int scale = 1;
  while (std::max(small.cols, small.rows) > 1600) {
    cv::pyrDown(small, small);
    scale *= 2;
  }
  const int sb_flags = cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY;
  std::vector<cv::Point2f> in_copy;
  // The quick check misses some boards the detectors find, so the
  // sector-based detector (a fraction of a second on a frame without a
  // board, where the classic one takes seconds) has the last word.
  // Once a board is known to be there the classic detector runs first all
  // the same: with its corner refinement it is the more accurate.
  //
  // Where the quick check sees no board, the board in view is measured
  // first: a larger board holds the pattern asked for many times over, and
  // the detectors would take one of its parts for the board (or search it for
  // minutes) instead of saying that the size given is wrong.
  if (!cv::checkChessboard(small, pattern)) {
    const std::optional<BoardSize> in_view = BoardInView(small, board);
    const bool other_size = in_view && !(in_view->columns == board.columns && in_view->rows == board.rows);
    // A smaller board may be the one asked for, partly seen by the quick
    // search: the exhaustive one has the last word.
    if (other_size && (Contains(*in_view, board) || !cv::findChessboardCornersSB(small, pattern, in_copy, sb_flags))) {
      ChessboardDetection other;
      other.board_in_view = in_view;
      other.larger_board_in_view = Contains(*in_view, board);
      other.reason = "a " + ToString(*in_view) + " chessboard is in view, not " + ToString(board) +
                     (other.larger_board_in_view ? " (give its size with --board)" : " (another board, or partly out of view)");
      return other;
    }
    if (!in_view && !cv::findChessboardCornersSB(small, pattern, in_copy, sb_flags)) return NotFound(board);
  }
  if (cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    // The refinement window follows the squares' size in the image, from 5×5 (as OpenCV's own test) up.
    double square_px = 1e9;
    for (int j = 0; j < board.rows; ++j) {
      for (int i = 0; i + 1 < board.columns; ++i) {
        square_px = std::min(square_px, cv::norm(corners[j * board.columns + i + 1] - corners[j * board.columns + i]));
      }
    }
    const int half = std::clamp(static_cast<int>(square_px / 4.0), 5, 15);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    out.found = true;
    out.corners = corners;
    out.detector = "findChessboardCorners";
    return out;
  }
  if (cv::findChessboardCornersSB(grey, pattern, corners, sb_flags)) {
    out.found = true;
    out.corners = corners;
    out.detector = "findChessboardCornersSB";
    return out;
  }
  return NotFound(board);
}

}  // namespace monosl::calib
