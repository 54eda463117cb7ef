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

std::vector<cv::Point3f> BoardPoints(BoardSize board, double square_mm) {
  std::vector<cv::Point3f> points;
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i < board.columns; ++i) points.emplace_back(static_cast<float>(i * square_mm), static_cast<float>(j * square_mm), 0.0f);
  return points;
}

ChessboardDetection DetectChessboard(const cv::Mat& image, BoardSize board) {
  ChessboardDetection out;
  const cv::Mat grey = Grey8(image);
  const cv::Size pattern(board.columns, board.rows);
  std::vector<cv::Point2f> corners;
  // Both detectors see a copy of at most 1600 px a side first: on a large
  // frame without a board (noise, the wrong scene) the classic detector and
  // OpenCV's quick check (CALIB_CB_FAST_CHECK) take minutes at full size.
  cv::Mat small = grey;
  int scale = 1;
  while (std::max(small.cols, small.rows) > 1600) {
    cv::pyrDown(small, small);
    scale *= 2;
  }
  // On a large frame the classic detector runs where the quick check sees the
  // board's squares; the sector-based one, which finds boards the check
  // misses, runs in any case. (The check misses some boards that the
  // classic detector finds: small frames skip it, they are quick anyway.)
  if ((scale == 1 || cv::checkChessboard(small, pattern)) &&
      cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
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
  // Corners the sector-based detector finds in the copy are refined at full size.
  if (cv::findChessboardCornersSB(small, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    if (scale > 1) {
      for (cv::Point2f& c : corners) c = (c + cv::Point2f(0.5f, 0.5f)) * static_cast<float>(scale) - cv::Point2f(0.5f, 0.5f);
      cv::cornerSubPix(grey, corners, cv::Size(2 * scale + 3, 2 * scale + 3), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    }
    out.found = true;
    out.corners = corners;
    out.detector = "findChessboardCornersSB";
    return out;
  }
  out.reason = "no " + std::to_string(board.columns) + "×" + std::to_string(board.rows) +
               " chessboard found (partly out of view, occluded, blurred, or another board size)";
  return out;
}

}  // namespace monosl::calib
