// Laser stripe extraction: accuracy against the Cramér–Rao bound, end
// points, and speed on a 5-megapixel frame next to a plain OpenCV baseline.
//   build/bench/bench_stripes
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/sensor_design.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/stripe_truth.h"
#include "monosl/stripe/extractor.h"
#include "monosl/testing/synthetic_stripes.h"
#include "timing.h"

using namespace monosl;

namespace {

// RMS centre error of an estimator on synthetic stripes of σ `w` and peak-to-noise `snr`.
struct Accuracy {
  double rms = 0;
  double end_mean = 0, end_max = 0;
  int columns = 0;
};

Accuracy Measure(stripe::Estimator estimator, double w, double snr, int trials) {
  Accuracy a;
  double sum2 = 0, end_sum = 0;
  int ends = 0;
  const double amplitude = 8000.0, noise = amplitude / snr;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<testing::SyntheticLine> lines;
    for (int k = 0; k < 4; ++k) {
      testing::SyntheticLine line;
      line.y0 = 40.0 + 50.0 * k + 0.173 * trial + 0.31 * k;
      line.slope = 0.004 * (k - 1.5);
      line.x_start = 30.3 + 7.77 * k + 0.37 * trial;
      line.x_end = 450.6 - 5.13 * k - 0.29 * trial;
      line.amplitude = amplitude;
      line.sigma = w;
      lines.push_back(line);
    }
    const cv::Mat image = testing::MakeSyntheticStripes(512, 240, lines, 2000.0, noise, 1000 + trial);
    stripe::StripeOptions options;
    options.estimator = estimator;
    options.direction = StripeDirection::kAcross;
    options.stripe_sigma_px = w;
    const stripe::StripeResult result = stripe::StripeExtractor(options).Extract(image);
    for (const stripe::StripePiece& piece : result.pieces) {
      // The synthetic line this piece is.
      const testing::SyntheticLine* truth = nullptr;
      for (const auto& line : lines) {
        if (std::abs(line.CentreAt(piece.points.front().pixel.x()) - piece.points.front().pixel.y()) < 3.0) truth = &line;
      }
      if (!truth) continue;
      for (const stripe::StripePoint& p : piece.points) {
        if (p.pixel.x() < truth->x_start + 8 || p.pixel.x() > truth->x_end - 8) continue;
        const double e = p.pixel.y() - truth->CentreAt(p.pixel.x());
        sum2 += e * e;
        ++a.columns;
      }
      for (int side = 0; side < 2; ++side) {
        const double e = std::abs(piece.ends[side].x() - (side == 0 ? truth->x_start : truth->x_end));
        end_sum += e;
        a.end_max = std::max(a.end_max, e);
        ++ends;
      }
    }
  }
  a.rms = a.columns ? std::sqrt(sum2 / a.columns) : NAN;
  a.end_mean = ends ? end_sum / ends : NAN;
  return a;
}

// The plain OpenCV way: global threshold, contours, centre of mass per column of each region.
size_t OpenCvBaseline(const cv::Mat& image, double threshold, std::vector<cv::Point2f>* centres) {
  cv::Mat binary;
  cv::threshold(image, binary, threshold, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  centres->clear();
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < 12) continue;
    const cv::Rect box = cv::boundingRect(contour);
    for (int x = box.x; x < box.x + box.width; ++x) {
      const cv::Moments m = cv::moments(image(cv::Rect(x, box.y, 1, box.height)));
      if (m.m00 > 0) centres->emplace_back(static_cast<float>(x), static_cast<float>(box.y + m.m01 / m.m00));
    }
  }
  return centres->size();
}

void SpeedRow(const Sensor& sensor, const cv::Mat& image, const std::vector<sim::TruthPiece>& truth, double speckle) {
  const stripe::StripeExtractor extractor({}, &sensor);
  stripe::StripeResult result;
  const double ours = bench::MedianMs([&] { result = extractor.Extract(image); }, 41);
  std::vector<cv::Point2f> centres;
  const double baseline = bench::MedianMs([&] { OpenCvBaseline(image, result.threshold, &centres); }, 41);
  cv::Mat copy;
  const double floor = bench::MedianMs([&] { copy = image.clone(); }, 21);
  size_t points = 0;
  for (const auto& p : result.pieces) points += p.points.size();
  auto truth_row = [&](double x, double y) -> double {
    for (const auto& piece : truth) {
      if (x < piece.points.front().pixel.x() + 3 || x > piece.points.back().pixel.x() - 3) continue;
      for (size_t i = 1; i < piece.points.size(); ++i) {
        const auto a = piece.points[i - 1].pixel, b = piece.points[i].pixel;
        if (x < std::min(a.x(), b.x()) || x > std::max(a.x(), b.x()) || a.x() == b.x()) continue;
        const double row = a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
        if (std::abs(row - y) < 2.0) return row;
      }
    }
    return NAN;
  };
  auto rms_of = [&](const std::vector<cv::Point2f>& c) {
    double sum2 = 0;
    int n = 0;
    for (const auto& p : c) {
      const double row = truth_row(p.x, p.y);
      if (std::isnan(row)) continue;
      sum2 += (p.y - row) * (p.y - row);
      ++n;
    }
    return std::sqrt(sum2 / std::max(1, n));
  };
  std::vector<cv::Point2f> ours_points;
  for (const auto& p : result.pieces) {
    for (const auto& q : p.points) ours_points.emplace_back(static_cast<float>(q.pixel.x()), static_cast<float>(q.pixel.y()));
  }
  cv::Mat wide;
  image.convertTo(wide, CV_16U, 257.0);
  const double ours16 = bench::MedianMs([&] { bench::KeepAlive(extractor.Extract(wide)); }, 41);
  std::printf("  speckle %.1f\n", speckle);
  std::printf("  monosl extraction   %7.2f ms  (%zu pieces, %zu centres, lines assigned; RMS %.3f px)  target ≤ 10 ms\n",
              ours, result.pieces.size(), points, rms_of(ours_points));
  std::printf("  same, 16-bit frame  %7.2f ms\n", ours16);
  std::printf("  OpenCV baseline     %7.2f ms  (%zu centres; RMS %.3f px) → monosl takes %.2f× its time\n", baseline,
              centres.size(), rms_of(centres), ours / baseline);
  std::printf("  one frame copy      %7.2f ms  (memory floor; extraction = %.1f copies)\n", floor, ours / floor);
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  std::printf("== Centre accuracy on synthetic stripes (RMS px over columns; 16-bit, i.i.d. noise)\n");
  std::printf("   CRB: per column; Steger smooths along the stripe over ≈ 2√π·σ columns, so its per-column\n");
  std::printf("   error is also compared with the bound for that many columns averaged.\n");
  std::printf("%5s %6s | %8s %8s %8s | %8s %8s %8s | %8s %8s\n", "w px", "A/σ", "CRB", "CoM", "Gauss3", "Steger", "St/CRB",
              "St/CRBL", "end mean", "end max");
  bool ok = true;
  for (double w : {1.0, 1.5, 2.0, 3.0}) {
    for (double snr : {10.0, 20.0, 50.0, 100.0}) {
      const double crb = testing::CentreCramerRaoBound(w, snr);
      const Accuracy com = Measure(stripe::Estimator::kCentreOfMass, w, snr, 6);
      const Accuracy gauss = Measure(stripe::Estimator::kGaussian3, w, snr, 6);
      const Accuracy steger = Measure(stripe::Estimator::kSteger, w, snr, 6);
      const double columns = 2.0 * std::sqrt(M_PI) * std::max(w, 1.3);  // Steger's smoothing σ is at least 1.3 px
      std::printf("%5.1f %6.0f | %8.4f %8.4f %8.4f | %8.4f %8.2f %8.2f | %8.3f %8.3f\n", w, snr, crb, com.rms, gauss.rms,
                  steger.rms, steger.rms / crb, steger.rms / (crb / std::sqrt(columns)), steger.end_mean, steger.end_max);
      ok = ok && steger.rms <= 1.5 * crb;
    }
  }

  std::printf("\n== Speed on a 5-megapixel frame with five stripes (one thread), and accuracy against the simulator's truth\n");
  const Sensor sensor = BuiltinSensor("thesis");
  const sim::SimulationCase scene = sim::BuildBuiltinScene("gapflush", sensor, {{"gap", "4"}, {"flush", "0.5"}});
  const auto truth = sim::TraceStripes(sensor, scene.views[0].scene);
  for (double speckle : {0.0, 0.3}) {
    sim::RenderOptions render;
    render.camera.speckle_contrast = speckle;
    cv::setNumThreads(2);
    const sim::RenderedFrame frame = sim::Renderer(sensor, scene.views[0].scene, render).Render(3);
    cv::setNumThreads(1);
    SpeedRow(sensor, frame.image, truth, speckle);
  }
  return ok ? 0 : 1;
}
