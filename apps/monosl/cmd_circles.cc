// monosl circles — circular objects in an image (thesis 3.2.2.2, CCDA).
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "monosl/circles/ccda.h"
#include "monosl/core/image_file.h"
#include "monosl/io/circles_output.h"
#include "monosl/testing/circle_truth.h"
#include "monosl/io/overlay.h"

namespace monosl::cli {
namespace {

struct CirclesCliOptions {
  std::string image;
  std::string overlay, truth;
  bool json = false;
  circles::CircleOptions detector;
};

// Prints the detections' score against a simulator truth file to stderr.
void ReportAgainstTruth(const std::vector<circles::Circle>& found, const std::string& path) {
  const nlohmann::json truth = ReadTruthFile(path);
  if (!truth.contains("circles") || !truth["circles"].is_array()) throw Error(path + ": the truth has no circles (make it with `monosl simulate circles`)");
  for (size_t i = 0; i < truth["circles"].size(); ++i) {
    const std::string where = path + " circles[" + std::to_string(i) + "]";
    for (const char* key : {"x", "y", "r"}) TruthNumber(truth["circles"][i], key, where);
    TruthFlag(truth["circles"][i], "expected", where);
  }
  testing::CircleScore score;
  testing::MatchCirclesToTruth(found, truth, 1.0, &score);
  std::fprintf(stderr, "against the truth (centre within 1 px): %d of %d expected circles found, %d false; mean centre error %.3f px\n",
               score.true_positives, score.expected, score.false_positives,
               score.true_positives ? score.centre_error_sum / score.true_positives : 0.0);
}

void Run(const CirclesCliOptions& o) {
  if (!o.overlay.empty()) RequireOutputPath(o.overlay, {o.image}, "--overlay");
  const circles::CircleDetector detector(o.detector);
  const cv::Mat image = ReadImage(o.image);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<circles::Circle> found = detector.Detect(image);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!o.overlay.empty()) {
    cv::Mat canvas = io::OverlayCanvas(image);
    io::DrawCircles(&canvas, found);
    WriteImage(o.overlay, canvas);
  }
  if (!o.truth.empty()) ReportAgainstTruth(found, o.truth);
  if (o.json) {
    nlohmann::json j = io::CirclesToJson(found);
    j["milliseconds"] = std::round(ms * 1000.0) / 1000.0;
    PrintJson(j);
    return;
  }
  std::printf("%zu circle%s in %.2f ms\n", found.size(), found.size() == 1 ? "" : "s", ms);
  for (size_t i = 0; i < found.size(); ++i) {
    const circles::Circle& c = found[i];
    std::printf("  %2zu  centre (%8.2f, %8.2f)  radius %7.2f px  score %.2f%s\n", i + 1, c.centre.x(), c.centre.y(), c.radius, c.score,
                c.complete ? "  (whole contour)" : "");
  }
}

}  // namespace

void AddCirclesCommand(CLI::App& app) {
  auto o = std::make_shared<CirclesCliOptions>();
  CLI::App* command = app.add_subcommand("circles", "Find circular objects in an image");
  command->add_option("image", o->image, "the image (8- or 16-bit, mono or colour)")->required();
  command->add_option("--min-radius", o->detector.min_radius_px, "smallest radius, 2…100000 px")->capture_default_str();
  command->add_option("--max-radius", o->detector.max_radius_px, "largest radius (px); 0 = half the shorter image side")->capture_default_str();
  command->add_option("--min-score", o->detector.min_score, "share of the rim that must show an edge (0…1)")->capture_default_str();
  command->add_option("--min-axis-ratio", o->detector.min_axis_ratio,
                      "flatter rims are ellipses, not circles (minor/major axis, 0…1; lower it for round objects seen at a slant)")
      ->capture_default_str();
  command->add_option("--canny", o->detector.canny_high, "Canny's upper threshold, positive; the lower is 0.4× it")->capture_default_str()
      ->each([o](const std::string&) { o->detector.canny_low = 0.4 * o->detector.canny_high; });
  command->add_option("--overlay", o->overlay, "write a PNG with the circles drawn");
  command->add_flag("--json", o->json, "print one JSON object");
  command->add_option("--truth", o->truth, "a simulator truth.json (`monosl simulate circles`): print the score against it");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
