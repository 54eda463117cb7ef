// Circle detection on the second image model: shaded balls, flat discs and
// slanted discs (ellipses, not circles) composited onto real photographs
// with coloured rectangles and bars as clutter (some reaching under the
// rims), occluders over up to 30 % of a rim, dimming to 35 %, colour casts,
// camera shake, blur, noise and JPEG (testing/photo_composite). CCDA
// against OpenCV's HoughCircles at its best threshold on the same images;
// then the real photograph stuff.jpg. Every method is told the radius
// range, 7–66 px (the objects' 8–60 px with a margin): the photographs hold
// small round things of their own (spots, eyes, windows) that no truth lists.
//   build/bench/bench_circles_photos [--images N=60] [--first SEED=1] [--photos DIR] [--cli PROGRAM] [--write DIR=build/circle_photos]
// --explain lists CCDA's misses and false detections image by image.
// --photos: the opencv-doc sample photographs (default: Debian's folder);
// --cli measures the same images with another monosl program's `circles --json`
// (the images are written to DIR for it; --write alone writes them and their truth).
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "monosl/circles/ccda.h"
#include "monosl/core/error.h"
#include "monosl/testing/circle_truth.h"
#include "monosl/testing/photo_composite.h"
#include "hough_baseline.h"
#include "photo_backgrounds.h"
#include "sweep_support.h"
#include "timing.h"

using namespace monosl;
using json = nlohmann::json;

namespace {

constexpr int kMinRadius = 7, kMaxRadius = 66;  // px, told to every method

struct Arguments {
  int images = 60;
  uint64_t first = 1;
  std::string photos = testing::OpenCvSamplePhotoFolder();
  std::string cli;
  std::string write;
  bool explain = false;
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&] { return bench::OptionValue(argc, argv, &i); };
    if (arg == "--images") {
      a.images = std::stoi(value());
    } else if (arg == "--first") {
      a.first = std::stoull(value());
    } else if (arg == "--photos") {
      a.photos = value();
    } else if (arg == "--cli") {
      a.cli = value();
    } else if (arg == "--write") {
      a.write = value();
    } else if (arg == "--explain") {
      a.explain = true;
    } else {
      throw Error("unknown argument " + arg + " (see the comment at the top of bench/bench_circles_photos.cc)");
    }
  }
  if (a.images < 1) throw Error("--images must be at least 1");
  if (!a.cli.empty() && a.write.empty()) a.write = "build/circle_photos";
  return a;
}

using Detector = std::function<std::vector<circles::Circle>(const cv::Mat& image, int index)>;

std::string ImagePath(const Arguments& a, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "/%03d.png", index);
  return a.write + name;
}

Detector OtherProgram(const Arguments& a) {
  return [=](const cv::Mat&, int index) {
    const std::string text = bench::CommandOutput(a.cli + " circles --json --min-radius " + std::to_string(kMinRadius) + " --max-radius " +
                                                  std::to_string(kMaxRadius) + " '" + ImagePath(a, index) + "'");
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

struct Result {
  testing::CircleScore at1, at3;
  int ellipses = 0, taken = 0;
  int balls = 0, balls_found = 0, discs = 0, discs_found = 0, covered = 0, covered_found = 0;
  double ms = 0;
};

// A detection on an ellipse: its centre near the ellipse's, its radius between the half-axes.
bool Taken(const json& e, const std::vector<circles::Circle>& found) {
  const double a = e["a"].get<double>(), b = e["b"].get<double>();
  const Eigen::Vector2d centre(e["x"].get<double>(), e["y"].get<double>());
  return std::any_of(found.begin(), found.end(), [&](const circles::Circle& c) {
    return (c.centre - centre).norm() <= std::max(2.0, 0.15 * a) && c.radius >= b - 2.0 && c.radius <= a + 2.0;
  });
}

// Whether a truth circle has a detection within 3 px (and the radius tolerance).
bool Found(const json& t, const std::vector<circles::Circle>& found) {
  const Eigen::Vector2d centre(t["x"].get<double>(), t["y"].get<double>());
  const double r = t["r"].get<double>();
  return std::any_of(found.begin(), found.end(), [&](const circles::Circle& c) {
    return (c.centre - centre).norm() <= 3.0 && std::abs(c.radius - r) <= std::max(1.5, 0.05 * r);
  });
}

Result Evaluate(const Detector& detect, const std::vector<testing::CompositeImage>& images, bool time_it) {
  Result r;
  std::vector<double> times;
  for (size_t i = 0; i < images.size(); ++i) {
    std::vector<circles::Circle> found;
    if (time_it) {
      times.push_back(bench::MedianMs([&] { found = detect(images[i].image, static_cast<int>(i)); }, 3));
    } else {
      found = detect(images[i].image, static_cast<int>(i));
    }
    const json& truth = images[i].truth;
    testing::MatchCirclesToTruth(found, truth, 1.0, &r.at1);
    testing::MatchCirclesToTruth(found, truth, 3.0, &r.at3);
    for (const json& e : truth["ellipses"]) {
      ++r.ellipses;
      r.taken += Taken(e, found);
    }
    for (const json& t : truth["circles"]) {
      if (!t["expected"].get<bool>()) continue;
      const bool hit = Found(t, found);
      (t["kind"] == "ball" ? r.balls : r.discs)++;
      (t["kind"] == "ball" ? r.balls_found : r.discs_found) += hit;
      if (t["visible"].get<double>() < 0.999) {
        ++r.covered;
        r.covered_found += hit;
      }
    }
  }
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    r.ms = times[times.size() / 2];
  }
  return r;
}

// Each miss (with the nearest detection) and each detection matching no truth circle or ellipse.
void Explain(const std::vector<testing::CompositeImage>& images, const circles::CircleDetector& ccda) {
  for (size_t i = 0; i < images.size(); ++i) {
    const std::vector<circles::Circle> found = ccda.Detect(images[i].image);
    const json& truth = images[i].truth;
    for (const json& t : truth["circles"]) {
      if (!t["expected"].get<bool>() || Found(t, found)) continue;
      const Eigen::Vector2d centre(t["x"].get<double>(), t["y"].get<double>());
      const auto nearest = std::min_element(found.begin(), found.end(), [&](const auto& a, const auto& b) {
        return (a.centre - centre).norm() < (b.centre - centre).norm();
      });
      std::printf("image %03zu  missed %s (%.1f, %.1f) r %.1f visible %.2f", i, t["kind"].get<std::string>().c_str(), centre.x(), centre.y(),
                  t["r"].get<double>(), t["visible"].get<double>());
      if (nearest != found.end() && (nearest->centre - centre).norm() < t["r"].get<double>()) {
        std::printf("; nearest (%.1f, %.1f) r %.1f score %.2f axis %.3f", nearest->centre.x(), nearest->centre.y(), nearest->radius,
                    nearest->score, nearest->axis_ratio);
      }
      std::printf("\n");
    }
    for (const circles::Circle& c : found) {
      bool matches = false;
      for (const json& t : truth["circles"]) {
        matches = matches || (c.centre - Eigen::Vector2d(t["x"].get<double>(), t["y"].get<double>())).norm() <= 3.0;
      }
      if (matches) continue;
      const bool on_ellipse = std::any_of(truth["ellipses"].begin(), truth["ellipses"].end(),
                                          [&](const json& e) { return Taken(e, std::vector<circles::Circle>{c}); });
      std::printf("image %03zu  false (%.1f, %.1f) r %.1f score %.2f arc %.2f axis %.3f%s%s\n", i, c.centre.x(), c.centre.y(), c.radius,
                  c.score, c.longest_arc, c.axis_ratio, c.complete ? " complete" : "", on_ellipse ? " ON AN ELLIPSE" : "");
    }
  }
}

double Share(int part, int whole) { return whole ? 100.0 * part / whole : NAN; }

void Print(const std::string& name, const Result& r) {
  std::printf("%-40s | F %.3f (P %.3f R %.3f) | F %.3f (P %.3f R %.3f) | %5.1f %% %5.1f %% %5.1f %% | %5.1f %% | ", name.c_str(), r.at1.F(),
              r.at1.Precision(), r.at1.Recall(), r.at3.F(), r.at3.Precision(), r.at3.Recall(), Share(r.balls_found, r.balls),
              Share(r.discs_found, r.discs), Share(r.covered_found, r.covered), Share(r.taken, r.ellipses));
  if (r.ms > 0) {
    std::printf("%6.2f ms\n", r.ms);
  } else {
    std::printf("     –\n");
  }
  std::fflush(stdout);
}

// OpenCV's ellipse-detector test expects round objects at these centres in stuff.jpg.
void RealPhotograph(const std::string& folder) {
  const std::string path = folder + "/stuff.jpg";
  const cv::Mat stuff = cv::imread(path, cv::IMREAD_COLOR);
  if (stuff.empty()) {
    std::printf("%s: not found (install opencv-doc)\n", path.c_str());
    return;
  }
  const circles::CircleDetector ccda;
  std::vector<circles::Circle> found;
  const double ms = bench::MedianMs([&] { found = ccda.Detect(stuff); }, 11);
  std::printf("\nstuff.jpg (%d×%d), default options: %zu circles in %.2f ms\n", stuff.cols, stuff.rows, found.size(), ms);
  const Eigen::Vector2d expected[3] = {{226.9, 57.2}, {393.1, 187.0}, {208.5, 307.5}};
  for (const Eigen::Vector2d& e : expected) {
    const auto nearest = std::min_element(found.begin(), found.end(), [&](const circles::Circle& a, const circles::Circle& b) {
      return (a.centre - e).norm() < (b.centre - e).norm();
    });
    if (nearest == found.end()) {
      std::printf("  expected (%.1f, %.1f): nothing found  MISSED\n", e.x(), e.y());
      continue;
    }
    const double d = (nearest->centre - e).norm();
    std::printf("  expected (%.1f, %.1f): found (%.2f, %.2f) r %.2f score %.2f axis ratio %.3f, %.2f px away %s\n", e.x(), e.y(),
                nearest->centre.x(), nearest->centre.y(), nearest->radius, nearest->score, nearest->axis_ratio, d,
                d <= 3.0 ? "ok" : "MISSED");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments a = Parse(argc, argv);
    cv::setNumThreads(1);
    const std::vector<cv::Mat> photos = bench::LoadBackgroundPhotos(a.photos);
    std::vector<testing::CompositeImage> images;
    const testing::CompositeStillOptions options;
    for (int k = 0; k < a.images; ++k) {
      const uint64_t seed = a.first + k;
      images.push_back(testing::ComposeStill(photos[seed % photos.size()], options, seed));
    }
    if (!a.write.empty()) {
      std::filesystem::create_directories(a.write);
      for (int k = 0; k < a.images; ++k) {
        cv::imwrite(ImagePath(a, k), images[k].image);
        std::ofstream(ImagePath(a, k) + ".json") << images[k].truth.dump(1) << "\n";
      }
    }
    int expected = 0, ellipses = 0;
    for (const auto& image : images) {
      for (const json& c : image.truth["circles"]) expected += c["expected"].get<bool>();
      ellipses += static_cast<int>(image.truth["ellipses"].size());
    }
    std::printf("%d 640×480 composites on %zu real photographs (seeds %llu–%llu): %d round objects to find (r 8–60 px; shaded balls and "
                "flat discs, a third partly covered over up to 30 %% of the rim), %d slanted discs (axis ratio 0.5–0.85) to reject; "
                "clutter, dimming, casts, shake, noise, JPEG; one thread\n",
                a.images, photos.size(), static_cast<unsigned long long>(a.first), static_cast<unsigned long long>(a.first + a.images - 1),
                expected, ellipses);
    std::printf("%-40s | match within 1 px         | 3 px                      | found (3 px): balls discs covered | ellipses taken | median\n", "");
    circles::CircleOptions ranged;
    ranged.min_radius_px = kMinRadius;
    ranged.max_radius_px = kMaxRadius;
    const circles::CircleDetector ccda(ranged);
    if (a.explain) Explain(images, ccda);
    Print("monosl CCDA", Evaluate([&](const cv::Mat& image, int) { return ccda.Detect(image); }, images, true));
    if (!a.cli.empty()) Print(a.cli, Evaluate(OtherProgram(a), images, false));
    Result best;
    double best_param = 0;
    for (double param2 : {25.0, 30.0, 35.0, 40.0, 50.0}) {
      const bench::HoughSettings hough{cv::HOUGH_GRADIENT, 100, param2, kMinRadius, kMaxRadius};
      const Result r = Evaluate([&](const cv::Mat& image, int) { return bench::HoughCirclesOf(image, hough); }, images, true);
      if (r.at3.F() > best.at3.F()) {
        best = r;
        best_param = param2;
      }
    }
    Print("HoughCircles GRADIENT, param2 " + bench::Number(best_param) + " (best)", best);
    std::printf("target: F ≥ 0.95\n");
    RealPhotograph(a.photos);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_circles_photos: %s\n", e.what());
    return 2;
  }
  return 0;
}
