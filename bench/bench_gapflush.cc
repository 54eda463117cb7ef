// Gap & flush accuracy and speed on the simulator, after the thesis's Table
// 5-2 protocol: positions S1–S3 of the sample pattern measured repeatedly
// with fresh noise and small pose changes, the working-distance sweep of
// Fig. 5-18, black paint at high gain, rounded edges, a rotated joint and
// tilted panels; then the time per 5-megapixel frame against a plain baseline.
//   build/bench/bench_gapflush [repeats=30]
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/triangulate/triangulate.h"
#include "timing.h"

using namespace monosl;

namespace {

struct Stats {
  std::vector<double> gap_errors, flush_errors, gaps, flushes, times;
  int not_ok = 0;
  void Add(const gapflush::GapFlushResult& r, double gap, double flush) {
    if (r.status != gapflush::GapFlushStatus::kOk) {
      ++not_ok;
      return;
    }
    gaps.push_back(r.gap_mm);
    flushes.push_back(r.flush_mm);
    gap_errors.push_back(std::abs(r.gap_mm - gap) * 1000.0);
    flush_errors.push_back(std::abs(r.flush_mm - flush) * 1000.0);
    times.push_back(r.milliseconds);
  }
  static double Mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  }
  static double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }
  static double Range(const std::vector<double>& v) {
    return v.empty() ? NAN : 1000.0 * (*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()));
  }
  void Print(const char* name) const {
    std::printf("%-28s %3zu ok %2d not | gap mean %5.1f max %5.1f rep %5.1f | flush mean %5.1f max %5.1f rep %5.1f µm\n", name,
                gaps.size(), not_ok, Mean(gap_errors), Max(gap_errors), Range(gaps), Mean(flush_errors), Max(flush_errors),
                Range(flushes));
    std::fflush(stdout);
  }
};

sim::RenderOptions Rendering() {
  sim::RenderOptions o;
  o.camera.supersampling = 3;  // jittered: a pixel integrates its area, edges are not quantised
  o.camera.jitter = true;
  o.camera.speckle_contrast = 0.2;
  return o;
}

// Repeats a scene with fresh noise and small pose changes, measuring each frame.
Stats Run(const Sensor& sensor, const std::string& scene, std::map<std::string, std::string> parameters,
          const gapflush::GapFlushOptions& options, int repeats, const sim::RenderOptions& rendering, uint64_t seed,
          bool jitter_pose = true) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> small(-1.0, 1.0);
  const gapflush::GapFlushGauge gauge(sensor, options);
  Stats stats;
  const double base_distance = parameters.count("distance") ? std::stod(parameters["distance"]) : 220.0;
  const double base_spin = parameters.count("spin") ? std::stod(parameters["spin"]) : 0.0;
  const double base_tilt_x = parameters.count("tilt_x") ? std::stod(parameters["tilt_x"]) : 0.0;
  const double base_tilt_y = parameters.count("tilt_y") ? std::stod(parameters["tilt_y"]) : 0.0;
  for (int i = 0; i < repeats; ++i) {
    if (jitter_pose) {
      parameters["distance"] = std::to_string(base_distance + 2.0 * small(random));
      parameters["spin"] = std::to_string(base_spin + 1.0 * small(random));
      parameters["tilt_x"] = std::to_string(base_tilt_x + 1.0 * small(random));
      parameters["tilt_y"] = std::to_string(base_tilt_y + 1.0 * small(random));
      parameters["offset_x"] = std::to_string(1.0 * small(random));
    }
    const sim::SimulationCase simulation = sim::BuildBuiltinScene(scene, sensor, parameters);
    cv::setNumThreads(2);
    const sim::RenderedFrame frame = sim::Renderer(sensor, simulation.views[0].scene, rendering).Render(seed * 1000 + i);
    cv::setNumThreads(1);
    stats.Add(gauge.Measure(frame.image), simulation.truth["gap_mm"], simulation.truth["flush_mm"]);
  }
  return stats;
}

// A plain gap & flush: OpenCV threshold and contours, the contours' ends
// as the edge points, triangulated on the laser plane nearest their row.
double PlainGapFlush(const Sensor& sensor, const cv::Mat& image, double threshold, double* flush) {
  cv::Mat binary;
  cv::threshold(image, binary, threshold, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const Triangulator triangulator(sensor);
  double gap_sum = 0, flush_sum = 0;
  int n = 0;
  std::vector<cv::Rect> boxes;
  for (const auto& c : contours) {
    if (cv::contourArea(c) >= 100) boxes.push_back(cv::boundingRect(c));
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = 0; j < boxes.size(); ++j) {
      const cv::Rect &a = boxes[i], &b = boxes[j];
      if (a.x + a.width >= b.x || std::abs((a.y + a.height / 2) - (b.y + b.height / 2)) > 30 || b.x - (a.x + a.width) > 800) continue;
      int plane = 0;
      double best = 1e9;
      for (int p = 0; p < sensor.plane_count(); ++p) {
        const double d = std::abs(sensor.StripePixelAt(p, sensor.nominal_distance_mm()).y() - (a.y + a.height / 2.0));
        if (d < best) {
          best = d;
          plane = p;
        }
      }
      const auto pa = triangulator.Triangulate({a.x + a.width - 0.5, a.y + a.height / 2.0}, plane);
      const auto pb = triangulator.Triangulate({b.x - 0.5, b.y + b.height / 2.0}, plane);
      if (!pa.ok || !pb.ok) continue;
      gap_sum += pb.laser.x() - pa.laser.x();
      flush_sum += pa.laser.z() - pb.laser.z();
      ++n;
    }
  }
  *flush = n ? flush_sum / n : NAN;
  return n ? gap_sum / n : NAN;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 30;
  const int fewer = std::max(3, repeats / 3);
  const Sensor sensor = BuiltinSensor("thesis");
  gapflush::GapFlushOptions sharp;
  std::printf("gap & flush on the simulated thesis module (%d×%d, 16 mm, 5 lines), 3×3 jittered supersampling,\n"
              "speckle 0.2, blur 0.5 px, shot and read noise, 8 bit; each measurement one frame.\n"
              "mean/max: |error| against the truth; rep: largest difference of two measurements.\n\n",
              sensor.camera().width(), sensor.camera().height());
  const char* positions[] = {"S1", "S2", "S3"};
  for (int k = 0; k < 3; ++k) {
    const std::string name = std::string("Table 5-2 ") + positions[k];
    Run(sensor, "sample_pattern", {{"position", positions[k]}}, sharp, repeats, Rendering(), 10 + k).Print(name.c_str());
  }
  // The sweep of Fig. 5-18 over 220 ± 48 mm, its ends kept 3 mm inside the
  // range so the ±2 mm pose changes do not carry a frame out of it.
  for (double distance = 175; distance <= 265.1; distance += 15) {
    char name[64];
    std::snprintf(name, sizeof name, "distance %.0f mm", distance);
    Run(sensor, "gapflush", {{"gap", "10.166"}, {"flush", "0.86"}, {"distance", std::to_string(distance)}}, sharp, fewer,
        Rendering(), 20 + static_cast<int>(distance))
        .Print(name);
  }
  sim::RenderOptions black = Rendering();
  black.camera.gain = 6.0;
  Run(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"albedo", "0.06"}}, sharp, repeats, black, 40)
      .Print("black paint, gain 6");
  for (const std::string radius : {"1", "2", "3"}) {
    gapflush::GapFlushOptions rounded;
    rounded.edge = gapflush::EdgeModel::kRadius;
    rounded.edge_radius_mm = std::stod(radius);
    Run(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"radius", radius}, {"thickness", "4"}}, rounded, fewer,
        Rendering(), 50 + std::stoi(radius))
        .Print(("radius " + radius + " mm").c_str());
  }
  Run(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"spin", "5"}}, sharp, fewer, Rendering(), 60)
      .Print("joint rotated 5°");
  Run(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"tilt_x", "10"}}, sharp, fewer, Rendering(), 61)
      .Print("panels tilted 10° about X");
  Run(sensor, "gapflush", {{"gap", "4"}, {"flush", "0.5"}, {"tilt_y", "10"}}, sharp, fewer, Rendering(), 62)
      .Print("panels tilted 10° about Y");

  // Speed: one 5-megapixel frame end to end on one thread, and a plain baseline.
  const sim::SimulationCase s1 = sim::BuildBuiltinScene("sample_pattern", sensor, {{"position", "S1"}});
  cv::setNumThreads(2);
  const sim::RenderedFrame frame = sim::Renderer(sensor, s1.views[0].scene, Rendering()).Render(7);
  cv::setNumThreads(1);
  const gapflush::GapFlushGauge gauge(sensor, sharp);
  gapflush::GapFlushResult result;
  const double ours = bench::MedianMs([&] { result = gauge.Measure(frame.image); }, 21);
  double plain_flush = 0, plain_gap = 0;
  const double plain = bench::MedianMs([&] { plain_gap = PlainGapFlush(sensor, frame.image, result.stripe_result.threshold, &plain_flush); }, 21);
  std::printf("\nspeed, 5-megapixel frame, one thread (median of 21):\n");
  std::printf("  monosl gap & flush   %6.2f ms  (stripes %.2f ms)  gap %.4f flush %.4f  (truth 10.164, 0.940)  target ≤ 15 ms\n",
              ours, result.stripe_result.milliseconds, result.gap_mm, result.flush_mm);
  std::printf("  plain baseline       %6.2f ms  gap %.4f flush %.4f  → monosl takes %.2f× its time\n", plain, plain_gap,
              plain_flush, ours / plain);
  return 0;
}
