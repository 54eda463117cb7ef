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

constexpr int kSearchSide = 1000;  // px: a 1280×960 frame is searched at 640×480

ChessboardDetection NotFound(BoardSize board) {
  ChessboardDetection out;
  out.reason = "no " + ToString(board) + " chessboard found (partly out of view, occluded, blurred, or another board size)";
  return out;
}

// The size the sector-based detector's board map (`meta`, a cell per square
// corner) shows, in the order of `asked` (the longer side first if it is so).
BoardSize SizeSeen(const cv::Mat& meta, BoardSize asked) {
  const int longer = std::max(meta.cols, meta.rows), shorter = std::min(meta.cols, meta.rows);
  return asked.columns >= asked.rows ? BoardSize{longer, shorter} : BoardSize{shorter, longer};
}

bool SameSize(BoardSize a, BoardSize b) { return a.columns == b.columns && a.rows == b.rows; }

bool Contains(BoardSize outer, BoardSize inner) { return outer.columns >= inner.columns && outer.rows >= inner.rows; }

// A board other than the one asked for, named with its size.
ChessboardDetection OtherBoard(BoardSize seen, BoardSize asked, bool larger) {
  ChessboardDetection out;
  out.board_in_view = seen;
  out.larger_board_in_view = larger;
  out.reason = "a " + ToString(seen) + " chessboard is in view, not " + ToString(asked) +
               (larger ? " (give its size with --board)" : " (another board, or partly out of view)");
  return out;
}

// The half-size of cornerSubPix's window: a quarter of the squares' size in
// the image, from 5×5 (as OpenCV's own test) up.
int RefinementHalfWindow(const std::vector<cv::Point2f>& corners, BoardSize board) {
  double square_px = 1e9;
  for (int j = 0; j < board.rows; ++j) {
    for (int i = 0; i + 1 < board.columns; ++i) {
      square_px = std::min(square_px, static_cast<double>(cv::norm(corners[j * board.columns + i + 1] - corners[j * board.columns + i])));
    }
  }
  return std::clamp(static_cast<int>(square_px / 4.0), 5, 15);
}

}  // namespace

void RefineCorners(const cv::Mat& grey, BoardSize board, std::vector<cv::Point2f>* corners) {
  const int half = RefinementHalfWindow(*corners, board);
  cv::cornerSubPix(grey, *corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
}

ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board) {
  ChessboardDetection out;
  const cv::Mat grey = Grey8(image);
  const cv::Size pattern(board.columns, board.rows);
  // The board is looked for in a copy of at most kSearchSide px a side: the
  // search's time grows with the pixels, and on a frame without a board it
  // is all spent. The corners found there are refined at full size.
  cv::Mat small = grey;
  int scale = 1;
  while (std::max(small.cols, small.rows) > kSearchSide) {
    cv::pyrDown(small, small);
    scale *= 2;
  }
  std::vector<cv::Point2f> corners;
  // The sector-based detector first: it finds a board with or without a
  // white margin around its squares, at any tilt, in a tenth of a second at
  // 640×480, and gives up as quickly on a frame without one. Its own
  // sub-pixel step (CALIB_CB_ACCURACY) would take ten times as long;
  // cornerSubPix at full size is quicker and more accurate
  // (docs/benchmarks.md, "Calibration boards").
  //
  // It grows the pattern to the whole board in view (CALIB_CB_LARGER): a
  // larger board holds the pattern asked for several times over, and one of
  // its parts must not pass for the board; its size is the answer instead.
  const int sb_flags = cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE;
  cv::Mat meta;
  if (cv::findChessboardCornersSB(small, pattern, corners, sb_flags | cv::CALIB_CB_LARGER, meta)) {
    const BoardSize seen = SizeSeen(meta, board);
    if (!SameSize(seen, board)) {
      // The search may also grow by a row of the board's own border or of
      // the scene: the pattern is still looked for, and a caller weighs the
      // views (intrinsics: a size given wrong shows in every view).
      out = OtherBoard(seen, board, true);
      corners.clear();
      if (!cv::findChessboardCornersSB(small, pattern, corners, sb_flags)) return out;
    }
    for (cv::Point2f& c : corners) c = (c + cv::Point2f(0.5f, 0.5f)) * static_cast<float>(scale) - cv::Point2f(0.5f, 0.5f);
    RefineCorners(grey, board, &corners);
    out.found = true;
    out.corners = corners;
    out.detector = "findChessboardCornersSB";
    return out;
  }
  // The classic detector finds some boards the other misses (a laser stripe
  // across the squares, uneven room light), but only boards with a white
  // margin, and it takes tens of seconds to give up on one without. OpenCV's
  // quick check (a fraction of a second) lets it run only where the frame
  // shows a board with a margin.
  if (!cv::checkChessboard(small, pattern)) {
    // Another board, or part of one, is named with the size seen.
    if (cv::findChessboardCornersSB(small, cv::Size(3, 3), corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_LARGER, meta)) {
      const BoardSize seen = SizeSeen(meta, board);
      if (!SameSize(seen, board)) return OtherBoard(seen, board, Contains(seen, board));
    }
    return NotFound(board);
  }
  if (cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    RefineCorners(grey, board, &corners);
    out.found = true;
    out.corners = corners;
    out.detector = "findChessboardCorners";
    return out;
  }
  return NotFound(board);
}

}  // namespace monosl::calib
