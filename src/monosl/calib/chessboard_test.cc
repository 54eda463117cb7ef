#include "monosl/calib/chessboard.h"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cstdlib>
#include <ctime>

namespace monosl::calib {
namespace {

// CPU time of this thread (s): what the search costs, however loaded the
// machine. OpenCV runs on this thread alone (cv::setNumThreads(1)) for it.
double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Time limits scale with MONOSL_TEST_TIME_SCALE (about 4 under the sanitizers).
double TimeScale() {
  const char* scale = std::getenv("MONOSL_TEST_TIME_SCALE");
  return scale ? std::max(1.0, std::atof(scale)) : 1.0;
}

// A 9×6 board whose squares run to its edge (no white margin), seen at a
// slant on a mid-grey background at 1280×960: the board's picture mapped by
// a homography, blurred and noisy. Its inner corners' true positions out.
cv::Mat BorderlessBoard(std::vector<cv::Point2f>* truth) {
  constexpr int kSquare = 40, kColumns = 10, kRows = 7;  // squares: one more than inner corners
  cv::Mat flat(kRows * kSquare, kColumns * kSquare, CV_8U);
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) flat(cv::Rect(i * kSquare, j * kSquare, kSquare, kSquare)) = (i + j) % 2 ? 215 : 25;
  const std::vector<cv::Point2f> from{{0, 0}, {kColumns * kSquare, 0}, {kColumns * kSquare, kRows * kSquare}, {0, kRows * kSquare}};
  const std::vector<cv::Point2f> to{{330, 210}, {1010, 270}, {960, 760}, {290, 690}};  // tilted about two axes
  const cv::Mat h = cv::getPerspectiveTransform(from, to);
  cv::Mat image(960, 1280, CV_8U, cv::Scalar(115));
  cv::warpPerspective(flat, image, h, image.size(), cv::INTER_AREA, cv::BORDER_TRANSPARENT);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.0);
  cv::Mat noise(image.size(), CV_8S);
  cv::randn(noise, 0, 3);
  cv::add(image, noise, image, cv::noArray(), CV_8U);
  std::vector<cv::Point2f> corners;
  for (int j = 1; j < kRows; ++j)
    for (int i = 1; i < kColumns; ++i) corners.emplace_back(i * kSquare - 0.5f, j * kSquare - 0.5f);  // pixel centres at integers
  cv::perspectiveTransform(corners, *truth, h);
  return image;
}

TEST(Chessboard, FindsABoardWithoutAMarginInUnderTwoSeconds) {
  cv::setNumThreads(1);
  std::vector<cv::Point2f> truth;
  const cv::Mat image = BorderlessBoard(&truth);
  const double start = ThreadSeconds();
  const ChessboardDetection d = DetectChessboard(image, {9, 6});
  const double seconds = ThreadSeconds() - start;
  ASSERT_TRUE(d.found) << d.reason;
  EXPECT_EQ(d.detector, "findChessboardCornersSB");
  EXPECT_LT(seconds, 2.0 * TimeScale());
  ASSERT_EQ(d.corners.size(), truth.size());
  // Either corner ordering (OpenCV may start from the opposite corner).
  const bool reversed = cv::norm(d.corners.front() - truth.back()) < cv::norm(d.corners.front() - truth.front());
  double worst = 0;
  for (size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, static_cast<double>(cv::norm(d.corners[i] - truth[reversed ? truth.size() - 1 - i : i])));
  EXPECT_LT(worst, 0.25);
}

TEST(Chessboard, RejectsAViewWithoutABoardInUnderASecond) {
  cv::setNumThreads(1);
  cv::Mat image(960, 1280, CV_8U, cv::Scalar(110));
  cv::RNG rng(5);
  for (int i = 0; i < 60; ++i) {
    const cv::Point a(rng.uniform(0, 1280), rng.uniform(0, 960));
    cv::rectangle(image, a, a + cv::Point(rng.uniform(20, 200), rng.uniform(20, 200)), cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
  }
  const double start = ThreadSeconds();
  const ChessboardDetection d = DetectChessboard(image, {9, 6});
  EXPECT_LT(ThreadSeconds() - start, 1.0 * TimeScale());
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.reason.find("no 9×6 chessboard found"), std::string::npos);
}

}  // namespace
}  // namespace monosl::calib
