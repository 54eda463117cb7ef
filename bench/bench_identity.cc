// Laser-line identity speed: seven lines of twenty pieces each, joined into
// chains and decided, next to the extraction of the frame they come from.
//   build/bench/bench_identity
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/sensor_design.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/stripe_truth.h"
#include "monosl/stripe/chains.h"
#include "monosl/stripe/extractor.h"
#include "monosl/stripe/line_identity.h"
#include "timing.h"

using namespace monosl;

namespace {

constexpr int kLines = 7;
constexpr int kPiecesPerLine = 20;
constexpr int kBreakPx = 6;          // columns left out between two pieces of a line
constexpr double kSigmaPx = 1.5;     // stripe profile σ
constexpr double kPeak = 150.0;      // stripe height above a dark background (8-bit)

struct Case {
  std::vector<stripe::StripePiece> pieces;
  std::vector<int> truth_plane;  // per piece
  cv::Mat signal;                // a work image holding the pieces' light
};

// The true centre row of a stripe at column x, or NaN off it.
double RowAt(const sim::TruthPiece& truth, double x) {
  for (size_t i = 1; i < truth.points.size(); ++i) {
    const Eigen::Vector2d a = truth.points[i - 1].pixel, b = truth.points[i].pixel;
    if (x >= std::min(a.x(), b.x()) && x <= std::max(a.x(), b.x()) && a.x() != b.x()) {
      return a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
    }
  }
  return NAN;
}

// Cuts every true stripe into kPiecesPerLine pieces. With `dim_breaks` the
// light goes on, dimmed, across the breaks (speckle dropouts: each line
// should become one chain); otherwise the breaks are dark (every piece is a
// chain of its own, the hardest case for the identity search).
Case MakeCase(const Sensor& sensor, const std::vector<sim::TruthPiece>& truth, bool dim_breaks) {
  Case c;
  c.signal = cv::Mat::zeros(sensor.camera().height(), sensor.camera().width(), CV_8U);
  for (const sim::TruthPiece& t : truth) {
    const double x0 = std::ceil(std::min(t.points.front().pixel.x(), t.points.back().pixel.x())) + 1;
    const double x1 = std::floor(std::max(t.points.front().pixel.x(), t.points.back().pixel.x())) - 1;
    const double length = (x1 - x0 - (kPiecesPerLine - 1) * kBreakPx) / kPiecesPerLine;
    for (double x = x0; x <= x1; ++x) {
      const int k = static_cast<int>((x - x0) / (length + kBreakPx));
      const bool in_break = x - x0 - k * (length + kBreakPx) >= length;
      const double row = RowAt(t, x), peak = in_break ? (dim_breaks ? 0.4 * kPeak : 0.0) : kPeak;
      if (std::isnan(row)) continue;
      for (int y = static_cast<int>(row) - 6; y <= static_cast<int>(row) + 6; ++y) {
        if (y < 0 || y >= c.signal.rows) continue;
        c.signal.at<uint8_t>(y, static_cast<int>(x)) =
            cv::saturate_cast<uint8_t>(peak * std::exp(-0.5 * std::pow((y - row) / kSigmaPx, 2)));
      }
    }
    for (int k = 0; k < kPiecesPerLine; ++k) {
      stripe::StripePiece piece;
      const double start = x0 + k * (length + kBreakPx);
      for (double x = std::ceil(start); x < start + length; ++x) {
        const double row = RowAt(t, x);
        if (std::isnan(row)) continue;
        stripe::StripePoint p;
        p.pixel = {x, row};
        p.intensity = static_cast<float>(kPeak);
        p.width = static_cast<float>(kSigmaPx);
        piece.points.push_back(p);
      }
      if (piece.points.size() < 2) continue;
      piece.ends[0] = piece.points.front().pixel;
      piece.ends[1] = piece.points.back().pixel;
      piece.mean_intensity = kPeak;
      piece.mean_width = kSigmaPx;
      c.pieces.push_back(std::move(piece));
      c.truth_plane.push_back(t.plane);
    }
  }
  return c;
}

void Row(const char* title, const Sensor& sensor, const Case& c, double extraction_ms) {
  stripe::StripeOptions options;
  options.direction = StripeDirection::kAcross;
  stripe::StripeResult result;
  auto join = [&] {
    result = {};
    result.direction = StripeDirection::kAcross;
    result.pieces = c.pieces;
    result.chains = stripe::JoinPiecesIntoChains({c.signal, kSigmaPx, 1.0}, options, &result.pieces);
  };
  const double join_ms = bench::MedianMs(join, 101);
  const stripe::StripeResult joined = result;
  const double copy_ms = bench::MedianMs([&] { result = joined; }, 101);
  const double decide_ms = bench::MedianMs(
      [&] {
        result = joined;
        stripe::DecideLaserLines(sensor, options, &result);
      },
      101);
  int right = 0, wrong = 0, open = 0;
  for (size_t i = 0; i < result.pieces.size(); ++i) {
    const int plane = result.pieces[i].plane;
    (plane < 0 ? open : plane == c.truth_plane[i] ? right : wrong) += 1;
  }
  const double ms = join_ms + std::max(0.0, decide_ms - copy_ms);
  std::printf("  %-28s %3zu pieces → %3zu chains, %zu group(s); pieces right %d, wrong %d, undecided %d\n", title,
              c.pieces.size(), joined.chains.size(), result.groups.size(), right, wrong, open);
  std::printf("  %-28s join %.3f ms + decide %.3f ms = %.3f ms  target < 1 ms (%.2f× the target); %.1f %% of the frame's extraction\n",
              "", join_ms, decide_ms - copy_ms, ms, ms / 1.0, 100.0 * ms / extraction_ms);
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  SensorDesign design;
  design.image_width = 1280;
  design.image_height = 960;
  design.pixel_pitch_um = 4.8;
  design.focal_length_mm = 12.0;
  design.line_count = kLines;
  design.working_distance_mm = 200.0;
  design.working_half_range_mm = 30.0;
  const Sensor sensor = DesignSensor(design);
  const sim::SimulationCase scene =
      sim::BuildBuiltinScene("plane", sensor, {{"angle", "20"}, {"distance", "205"}, {"laser_off", "off"}});
  const std::vector<sim::TruthPiece> truth = sim::TraceStripes(sensor, scene.views[0].scene);

  sim::RenderOptions render;
  render.camera.speckle_contrast = 0.3;
  const cv::Mat frame = sim::Renderer(sensor, scene.views[0].scene, render).Render(5).image;
  const stripe::StripeExtractor extractor({}, &sensor);
  const double extraction_ms = bench::MedianMs([&] { bench::KeepAlive(extractor.Extract(frame)); }, 21);

  std::printf("== Line identity: %d lines × %d pieces on a plane at 205 mm (sensor 1280×960, 200 ± 30 mm), one thread\n",
              kLines, kPiecesPerLine);
  std::printf("  extraction of the rendered frame (speckle 0.3), for scale: %.2f ms\n", extraction_ms);
  Row("breaks dimmed (speckle)", sensor, MakeCase(sensor, truth, true), extraction_ms);
  Row("breaks dark (every piece alone)", sensor, MakeCase(sensor, truth, false), extraction_ms);
  return 0;
}
