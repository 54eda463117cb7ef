// Circle detection beyond the default scene: radii 6–80 px, ellipses of
// axis ratio 0.7–0.90 that must not be taken for circles (and of 0.90–0.95,
// round objects seen a little from the side, counted neither way), occluders hiding
// up to half a rim, blur 0.5–1.5 px, noise and JPEG compression, drawn at
// random per image. CCDA against OpenCV's HoughCircles at its best
// threshold on the same images, and how often each takes an ellipse of
// each axis ratio for a circle.
//   build/bench/bench_circles_sweep [--images N=80] [--cli PROGRAM] [--frames DIR=build/circle_sweep]
// --cli measures the same images with another monosl program's `circles --json`
// (the images are written to DIR for it).
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "monosl/circles/ccda.h"
#include "monosl/core/error.h"
#include "monosl/sim/flat_scenes.h"
#include "monosl/testing/circle_truth.h"
#include "hough_baseline.h"
#include "sweep_support.h"
#include "timing.h"

using namespace monosl;
using json = nlohmann::json;

namespace {

using Detector = std::function<std::vector<circles::Circle>(const cv::Mat& image, int index)>;

struct Arguments {
  int images = 80;
  std::string cli;
  std::string frames = "build/circle_sweep";
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&] { return bench::OptionValue(argc, argv, &i); };
    if (arg == "--images") {
      a.images = std::stoi(value());
    } else if (arg == "--cli") {
      a.cli = value();
    } else if (arg == "--frames") {
      a.frames = value();
    } else {
      throw Error("unknown argument " + arg + " (see the comment at the top of bench/bench_circles_sweep.cc)");
    }
  }
  if (a.images < 1) throw Error("--images must be at least 1");
  return a;
}

struct DrawnImage {
  sim::FlatSimulation simulation;
  std::string conditions;
};

DrawnImage DrawImage(int index) {
  bench::Draw d(2026, 300 + index);
  std::map<std::string, std::string> p;
  p["radius"] = "6,80";
  p["count"] = "8";
  p["ellipses"] = "5";
  p["ellipse_ratio"] = "0.7,0.95";
  p["occluded"] = "0.5";
  p["cover"] = "0,1";  // up to half the rim hidden
  const double blur = d.Uniform(0.5, 1.5), noise = d.Uniform(1.0, 8.0);
  const int jpeg = d.Chance(0.5) ? d.Integer(50, 95) : 0;
  p["blur"] = bench::Number(blur);
  p["noise"] = bench::Number(noise);
  p["jpeg"] = std::to_string(jpeg);
  p["texture"] = bench::Number(d.Uniform(0.0, 0.25));
  p["background"] = bench::Number(d.Uniform(0.25, 0.7));
  DrawnImage out;
  out.simulation = sim::BuildFlatScene("circles", p, 5000 + index);
  char text[120];
  std::snprintf(text, sizeof text, "blur %.2f, noise %.1f%s", blur, noise, jpeg ? (", JPEG " + std::to_string(jpeg)).c_str() : "");
  out.conditions = text;
  return out;
}

Detector Hough(double param2) {
  return [=](const cv::Mat& image, int) { return bench::HoughCirclesOf(image, {cv::HOUGH_GRADIENT, 100, param2, 5, 85}); };
}

std::string ImagePath(const Arguments& a, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "/%03d.png", index);
  return a.frames + name;
}

Detector OtherProgram(const Arguments& a) {
  return [=](const cv::Mat&, int index) {
    const std::string text = bench::CommandOutput(a.cli + " circles --json --max-radius 90 '" + ImagePath(a, index) + "'");
    std::vector<circles::Circle> out;
    const json j = json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("circles")) return out;
    for (const json& c : j["circles"]) {
      circles::Circle circle;
      circle.centre = Eigen::Vector2d(c["x"].get<double>(), c["y"].get<double>());
      circle.radius = c["r"].get<double>();
      out.push_back(circle);
    }
    return out;
  };
}

// Axis-ratio bins for the ellipses.
constexpr std::array<double, 5> kRatioEdges = {0.70, 0.80, 0.85, 0.90, 0.95};
constexpr double kRoundRatio = 0.90;  // an ellipse this round or rounder may be reported as a round object

struct Result {
  testing::CircleScore at1, at3;
  std::array<int, 4> ellipses{}, taken{};
  double ms = 0;
  int TakenUpTo90() const { return taken[0] + taken[1] + taken[2]; }
  int EllipsesUpTo90() const { return ellipses[0] + ellipses[1] + ellipses[2]; }
};

// An ellipse is taken for a circle when a detection sits on it: its centre
// near the ellipse's and its radius between the two half-axes.
bool Taken(const json& e, const std::vector<circles::Circle>& found) {
  const double a = e["a"].get<double>(), b = e["b"].get<double>();
  const Eigen::Vector2d centre(e["x"].get<double>(), e["y"].get<double>());
  for (const circles::Circle& c : found) {
    if ((c.centre - centre).norm() <= std::max(2.0, 0.15 * a) && c.radius >= b - 2.0 && c.radius <= a + 2.0) return true;
  }
  return false;
}

Result Evaluate(const Detector& detect, const std::vector<DrawnImage>& images, bool time_it) {
  Result r;
  std::vector<double> times;
  for (size_t i = 0; i < images.size(); ++i) {
    const sim::FlatSimulation& s = images[i].simulation;
    std::vector<circles::Circle> found;
    if (time_it) {
      times.push_back(bench::MedianMs([&] { found = detect(s.images[0], static_cast<int>(i)); }, 3));
    } else {
      found = detect(s.images[0], static_cast<int>(i));
    }
    // An ellipse of axis ratio 0.90–0.95 is a round object seen a little
    // from the side, as the detector's default takes it: reported or not,
    // it counts neither way in F (its bin below says how often it is taken).
    std::vector<circles::Circle> scored;
    for (const circles::Circle& c : found) {
      const bool on_slanted_round = std::any_of(s.truth["ellipses"].begin(), s.truth["ellipses"].end(), [&](const json& e) {
        return e["b"].get<double>() >= kRoundRatio * e["a"].get<double>() && Taken(e, {c});
      });
      if (!on_slanted_round) scored.push_back(c);
    }
    testing::MatchCirclesToTruth(scored, s.truth, 1.0, &r.at1);
    testing::MatchCirclesToTruth(scored, s.truth, 3.0, &r.at3);
    for (const json& e : s.truth["ellipses"]) {
      const double ratio = e["b"].get<double>() / e["a"].get<double>();
      for (size_t bin = 0; bin + 1 < kRatioEdges.size(); ++bin) {
        if (ratio < kRatioEdges[bin] || ratio >= kRatioEdges[bin + 1]) continue;
        ++r.ellipses[bin];
        r.taken[bin] += Taken(e, found);
      }
    }
  }
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    r.ms = times[times.size() / 2];
  }
  return r;
}

void Print(const std::string& name, const Result& r) {
  std::printf("%-40s | F %.3f (P %.3f R %.3f) | F %.3f |", name.c_str(), r.at1.F(), r.at1.Precision(), r.at1.Recall(), r.at3.F());
  for (size_t bin = 0; bin < r.taken.size(); ++bin) {
    std::printf(" %7.1f %%", r.ellipses[bin] ? 100.0 * r.taken[bin] / r.ellipses[bin] : NAN);
  }
  std::printf(" | %5.1f %% | ", r.EllipsesUpTo90() ? 100.0 * r.TakenUpTo90() / r.EllipsesUpTo90() : NAN);
  if (r.ms > 0) {
    std::printf("%6.2f ms\n", r.ms);
  } else {
    std::printf("     –\n");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments a = Parse(argc, argv);
    cv::setNumThreads(1);
    std::vector<DrawnImage> images;
    for (int k = 0; k < a.images; ++k) images.push_back(DrawImage(k));
    if (!a.cli.empty()) {
      std::filesystem::create_directories(a.frames);
      for (int k = 0; k < a.images; ++k) cv::imwrite(ImagePath(a, k), images[k].simulation.images[0]);
    }
    int circles_expected = 0, ellipse_count = 0;
    for (const DrawnImage& d : images) {
      for (const json& c : d.simulation.truth["circles"]) circles_expected += c["expected"].get<bool>();
      ellipse_count += static_cast<int>(d.simulation.truth["ellipses"].size());
    }
    std::printf("%d drawn 640×480 images: %d circles to find (r 6–80 px, half of them partly covered, up to half the rim), "
                "%d ellipses of axis ratio 0.70–0.95 (those under 0.90 to reject); blur 0.5–1.5 px, noise σ 1–8, half of them JPEG 50–95; one thread\n",
                a.images, circles_expected, ellipse_count);
    std::printf("%-40s | match within 1 px         | 3 px    | ellipses taken, by axis ratio           | ≤ 0.90  | median\n", "");
    std::printf("%-40s |                           |         | 0.70–0.80 0.80–0.85 0.85–0.90 0.90–0.95 |         |\n", "");
    const circles::CircleDetector ccda;
    Print("monosl CCDA", Evaluate([&](const cv::Mat& image, int) { return ccda.Detect(image); }, images, true));
    circles::CircleOptions half;
    half.half_size_candidates = true;
    const circles::CircleDetector faster(half);
    Print("monosl CCDA, candidates at half size", Evaluate([&](const cv::Mat& image, int) { return faster.Detect(image); }, images, true));
    if (!a.cli.empty()) Print(a.cli, Evaluate(OtherProgram(a), images, false));
    Result best;
    double best_param = 0;
    for (double param2 : {25.0, 30.0, 35.0, 40.0, 50.0}) {
      const Result r = Evaluate(Hough(param2), images, true);
      if (r.at1.F() > best.at1.F()) {
        best = r;
        best_param = param2;
      }
    }
    Print("HoughCircles GRADIENT, param2 " + bench::Number(best_param) + " (best)", best);
    std::printf("targets: F ≥ 0.95 at 1 px; ellipses of axis ratio ≤ 0.90 taken in under 2 %% of cases\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_circles_sweep: %s\n", e.what());
    return 2;
  }
  return 0;
}
