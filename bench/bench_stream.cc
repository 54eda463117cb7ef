// The frame rate of a stream of 5-megapixel gap & flush frames measured on
// one and on two threads (core/ordered_pipeline.h, as `monosl gapflush
// --each --threads N` runs it): frames already decoded, and PNG files
// decoded beside their measurement. The baseline is the plain loop on one
// thread in the same run.
//   build/bench/bench_stream [frames=48]
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "monosl/core/image_file.h"
#include "monosl/core/ordered_pipeline.h"
#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"

using namespace monosl;

namespace {

// Frames per second of `run`, which measures `frames` frames.
double FramesPerSecond(int frames, const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return frames / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(8, std::atoi(argv[1])) : 48;
  const Sensor sensor = BuiltinSensor("thesis");
  sim::RenderOptions rendering;
  rendering.camera.supersampling = 1;
  rendering.camera.speckle_contrast = 0.2;
  std::vector<cv::Mat> images;
  std::vector<std::vector<uint8_t>> files;
  std::vector<double> gaps;
  cv::setNumThreads(2);
  for (int i = 0; i < 8; ++i) {
    gaps.push_back(3.0 + 0.25 * i);
    const sim::SimulationCase c = sim::BuildBuiltinScene("gapflush", sensor, {{"gap", std::to_string(gaps.back())}});
    images.push_back(sim::Renderer(sensor, c.views[0].scene, rendering).Render(i + 1).image);
    std::vector<uint8_t> png;
    cv::imencode(".png", images.back(), png);
    files.push_back(std::move(png));
  }
  cv::setNumThreads(1);
  const gapflush::GapFlushGauge gauge(sensor, {});
  int wrong = 0;
  auto measure = [&](const cv::Mat& image, int i) {
    const gapflush::GapFlushResult r = gauge.Measure(image);
    if (r.status != gapflush::GapFlushStatus::kOk || std::abs(r.gap_mm - gaps[i % 8]) > 0.02) ++wrong;
    return r.gap_mm;
  };
  auto stream = [&](int threads, bool decode) {
    int next = 0;
    RunOrdered<int, double>(
        threads, [&](int* i) { return next < frames ? (*i = next++, true) : false; },
        [&](const int& i) { return measure(decode ? DecodeImage(files[i % 8], "frame") : images[i % 8], i); },
        [](double&&) {});
  };

  std::printf("== A stream of %d gap & flush frames, 2590×1942, one and two threads\n", frames);
  for (bool decode : {false, true}) {
    const double plain = FramesPerSecond(frames, [&] {
      for (int i = 0; i < frames; ++i) measure(decode ? DecodeImage(files[i % 8], "frame") : images[i % 8], i);
    });
    const double one = FramesPerSecond(frames, [&] { stream(1, decode); });
    const double two = FramesPerSecond(frames, [&] { stream(2, decode); });
    std::printf("  %s\n", decode ? "PNG files, decoded on the measuring threads" : "frames decoded already");
    std::printf("    plain loop, one thread   %6.1f frames/s\n", plain);
    std::printf("    pipeline, 1 thread       %6.1f frames/s  (%.2f× the plain loop)\n", one, one / plain);
    std::printf("    pipeline, 2 threads      %6.1f frames/s  (%.2f× the plain loop)  target ≥ 1.8×\n", two, two / plain);
  }
  std::printf("  frames measured wrong or not ok: %d (of %d)\n", wrong, 6 * frames);
  return 0;
}
