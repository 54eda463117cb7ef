// Circle detection accuracy and speed: CCDA against OpenCV's HoughCircles
// on the same simulated 640×480 images (known circles among clutter,
// ellipses that are not circles, partial occlusion, noise), then the real
// image stuff.jpg shipped by Debian's opencv-doc.
//   build/bench/bench_circles [images=60]
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "monosl/circles/ccda.h"
#include "monosl/testing/circle_truth.h"
#include "monosl/sim/flat_scenes.h"
#include "hough_baseline.h"
#include "timing.h"

using namespace monosl;

namespace {

using Detector = std::function<std::vector<circles::Circle>(const cv::Mat& grey_or_colour)>;

Detector Hough(int method, double param1, double param2) {
  return [=](const cv::Mat& image) { return bench::HoughCirclesOf(image, {method, param1, param2, 6, 70}); };
}

struct Result {
  testing::CircleScore at1, at3;
  double ms = 0;
};

Result Evaluate(const Detector& detect, const std::vector<sim::FlatSimulation>& images) {
  Result r;
  std::vector<double> times;
  for (const auto& s : images) {
    std::vector<circles::Circle> found;
    times.push_back(bench::MedianMs([&] { found = detect(s.images[0]); }, 3));
    testing::MatchCirclesToTruth(found, s.truth, 1.0, &r.at1);
    testing::MatchCirclesToTruth(found, s.truth, 3.0, &r.at3);
  }
  std::sort(times.begin(), times.end());
  r.ms = times[times.size() / 2];
  return r;
}

void Print(const char* name, const Result& r) {
  std::printf("%-44s | F %.3f (P %.3f R %.3f) | F %.3f | centre mean %.3f max %.3f px, radius mean %.3f px | %6.2f ms\n", name,
              r.at1.F(), r.at1.Precision(), r.at1.Recall(), r.at3.F(),
              r.at1.true_positives ? r.at1.centre_error_sum / r.at1.true_positives : NAN, r.at1.centre_error_max,
              r.at1.true_positives ? r.at1.radius_error_sum / r.at1.true_positives : NAN, r.ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 60;
  cv::setNumThreads(1);
  std::vector<sim::FlatSimulation> images;
  for (int k = 0; k < count; ++k) images.push_back(sim::BuildFlatScene("circles", {}, 1000 + k));
  std::printf("%d simulated 640×480 images (8 circles r 8–60 px, 3 ellipses, 12 clutter rectangles, 30 %% occluded, noise σ 2), one thread\n", count);
  std::printf("%-44s | match within 1 px            | 3 px    | accuracy of the matches (1 px)                    | median\n", "");

  const circles::CircleDetector ccda;
  const Result mine = Evaluate([&](const cv::Mat& image) { return ccda.Detect(image); }, images);
  Print("monosl CCDA", mine);
  circles::CircleOptions half;
  half.half_size_candidates = true;
  const circles::CircleDetector faster(half);
  Print("monosl CCDA, candidates at half size", Evaluate([&](const cv::Mat& image) { return faster.Detect(image); }, images));
  circles::CircleOptions plain;
  plain.refine = false;
  plain.half_size_candidates = true;
  const circles::CircleDetector unrefined(plain);
  Print("monosl CCDA without sub-pixel refinement", Evaluate([&](const cv::Mat& image) { return unrefined.Detect(image); }, images));

  // HoughCircles at its best accumulator threshold on these images.
  Result best_hough;
  double best_param = 0;
  for (double param2 : {20.0, 25.0, 30.0, 35.0, 40.0, 50.0}) {
    const Result r = Evaluate(Hough(cv::HOUGH_GRADIENT, 100, param2), images);
    char name[64];
    std::snprintf(name, sizeof name, "HoughCircles GRADIENT param2 %.0f", param2);
    Print(name, r);
    if (r.at3.F() > best_hough.at3.F()) {
      best_hough = r;
      best_param = param2;
    }
  }
  for (double param2 : {0.8, 0.9}) {
    char name[64];
    std::snprintf(name, sizeof name, "HoughCircles GRADIENT_ALT param2 %.1f", param2);
    Print(name, Evaluate(Hough(cv::HOUGH_GRADIENT_ALT, 300, param2), images));
  }
  std::printf("speed: monosl %.2f ms vs the best HoughCircles GRADIENT (param2 %.0f, F at 3 px %.3f) %.2f ms: %.1f× faster\n\n", mine.ms,
              best_param, best_hough.at3.F(), best_hough.ms, best_hough.ms / mine.ms);

  // The real image: OpenCV's ellipse-detector test expects these centres.
  const std::string path = "/usr/share/doc/opencv-doc/examples/data/stuff.jpg";
  const cv::Mat stuff = cv::imread(path, cv::IMREAD_COLOR);
  if (stuff.empty()) {
    std::printf("%s: not found (install opencv-doc)\n", path.c_str());
    return 1;
  }
  // Round objects seen a little from the side (axis ratios 0.91–0.98), with the default options.
  const circles::CircleDetector detector;
  std::vector<circles::Circle> found;
  const double ms = bench::MedianMs([&] { found = detector.Detect(stuff); }, 11);
  std::printf("stuff.jpg (%d×%d), default options: %zu circles in %.2f ms\n", stuff.cols, stuff.rows, found.size(), ms);
  const Eigen::Vector2d expected[3] = {{226.9, 57.2}, {393.1, 187.0}, {208.5, 307.5}};
  for (const Eigen::Vector2d& e : expected) {
    double nearest = 1e9;
    const circles::Circle* best = nullptr;
    for (const auto& c : found) {
      if ((c.centre - e).norm() < nearest) {
        nearest = (c.centre - e).norm();
        best = &c;
      }
    }
    if (best) {
      std::printf("  expected (%.1f, %.1f): found (%.2f, %.2f) r %.2f score %.2f axis ratio %.3f, %.2f px away %s\n", e.x(), e.y(),
                  best->centre.x(), best->centre.y(), best->radius, best->score, best->axis_ratio, nearest, nearest <= 3.0 ? "ok" : "MISSED");
    }
  }
  return 0;
}
