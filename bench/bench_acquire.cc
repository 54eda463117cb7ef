// A live 5-megapixel gap & flush stream through Aravis's fake camera
// (playing simulated joints), measured on two threads as `monosl gapflush
// --source aravis:Fake_1?… --threads 2` does (acquire/stream_runner.h).
// The baseline, in the same run, is one frame measured on one thread:
//   - free-running (the camera faster than monosl): the measured frame rate
//     against the 2 / (one-frame time) the baseline predicts;
//   - at 20 frames/s: frames dropped (target none) and the latency from a
//     frame's arrival to its result against the one-frame time (target ≤ 2×).
//   build/bench/bench_acquire [frames=100]
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "monosl/acquire/frame_source.h"
#include "monosl/acquire/stream_runner.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/statistics.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"

using namespace monosl;

namespace {

struct Run {
  acquire::StreamStats stats;
  acquire::SourceCounts camera;
  int wrong = 0;
};

Run Stream(const std::string& uri, long frames, const gapflush::GapFlushGauge* gauge, const std::vector<double>& gaps) {
  std::unique_ptr<acquire::FrameSource> camera = acquire::OpenSource(uri);
  Run run;
  const std::function<void(acquire::Frame*, size_t)> prepare = [](acquire::Frame*, size_t) {};
  // Without a gauge the frames are only received: what the camera itself costs.
  const std::function<double(const acquire::Frame&)> work = [&](const acquire::Frame& f) { return gauge ? gauge->Measure(f.image).gap_mm : gaps[0]; };
  const std::function<void(double&&, double)> deliver = [&](double&& gap, double) {
    bool known = false;
    for (double g : gaps) known = known || std::abs(gap - g) < 0.02;
    run.wrong += !known;
  };
  const std::function<void(const acquire::StreamStats&)> progress = [](const acquire::StreamStats&) {};
  acquire::MeasureFrames<acquire::Frame, double>(*camera, 2, {frames, 0, nullptr}, prepare, work, deliver, progress, &run.stats);
  run.camera = camera->counts();
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  const long frames = argc > 1 ? std::max(20, std::atoi(argv[1])) : 100;
  const Sensor sensor = BuiltinSensor("thesis");
  sim::RenderOptions rendering;
  rendering.camera.supersampling = 1;
  rendering.camera.speckle_contrast = 0.2;
  const std::filesystem::path fill = std::filesystem::temp_directory_path() / ("monosl_bench_acquire_" + std::to_string(::getpid()));
  std::filesystem::create_directories(fill);
  std::vector<double> gaps{3.0, 4.0, 5.0};
  std::vector<cv::Mat> images;
  cv::setNumThreads(2);
  for (size_t i = 0; i < gaps.size(); ++i) {
    const sim::SimulationCase c = sim::BuildBuiltinScene("gapflush", sensor, {{"gap", std::to_string(gaps[i])}});
    images.push_back(sim::Renderer(sensor, c.views[0].scene, rendering).Render(i + 1).image);
    cv::imwrite((fill / ("joint_" + std::to_string(i) + ".png")).string(), images.back());
  }
  cv::setNumThreads(1);
  const gapflush::GapFlushGauge gauge(sensor, {});

  std::vector<double> times;
  for (int k = 0; k < 15; ++k) {
    const auto start = std::chrono::steady_clock::now();
    gauge.Measure(images[k % 3]);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  const double one_frame_ms = Median(times);
  const double predicted_fps = 2 * 1000.0 / one_frame_ms;
  std::printf("== Aravis fake camera, 2590×1942 Mono8 gap & flush frames, measured on 2 threads\n");
  std::printf("  baseline: one frame on one thread %.1f ms (median of 15): 2 threads predict %.1f frames/s\n", one_frame_ms, predicted_fps);

  const std::string base = "aravis:Fake_1?fill=" + fill.string() + "&buffers=16&fps=";
  // The fake camera copies every 5-megapixel frame on a thread of its own, on
  // the same two cores: with c its time per frame, two threads can measure
  // at most 2 / (t + c) frames a second.
  const Run camera_only = Stream(base + "1000", 2 * frames, nullptr, gaps);
  const double camera_ms = 1000.0 * camera_only.stats.seconds / camera_only.stats.read;
  const double shared_fps = 2 * 1000.0 / (one_frame_ms + camera_ms);
  std::printf("  the fake camera alone: %zu frames in %.2f s, %.2f ms a frame: with it on the same cores 2 threads predict %.1f frames/s\n",
              camera_only.stats.read, camera_only.stats.seconds, camera_ms, shared_fps);
  int wrong = 0;
  size_t measured = 0;
  for (const char* rate : {"250", "1000"}) {
    const Run free_run = Stream(base + rate, 2 * frames, &gauge, gaps);
    const double measured_fps = free_run.stats.measured / free_run.stats.seconds;
    std::printf("  free-running at %s frames/s: %zu of %zu frames measured in %.2f s = %.1f frames/s: %.2f× the one-frame prediction, "
                "%.2f× the prediction with the camera's share (target 0.9…1.1×)\n",
                rate, free_run.stats.measured, free_run.stats.read, free_run.stats.seconds, measured_fps, measured_fps / predicted_fps,
                measured_fps / shared_fps);
    wrong += free_run.wrong;
    measured += free_run.stats.measured;
  }
  const Run at20 = Stream(base + "20", frames, &gauge, gaps);
  const double median = Median(at20.stats.latencies_ms), p99 = Percentile(at20.stats.latencies_ms, 0.99);
  std::printf("  at 20 frames/s: received %llu, measured %zu, dropped by the camera %llu, dropped by monosl %llu (target 0)\n",
              static_cast<unsigned long long>(at20.camera.received), at20.stats.measured,
              static_cast<unsigned long long>(at20.camera.dropped_by_camera),
              static_cast<unsigned long long>(at20.stats.dropped_by_monosl));
  std::printf("  latency from arrival to result: median %.1f ms (%.2f× one frame), p99 %.1f ms (%.2f×), target ≤ 2×\n", median,
              median / one_frame_ms, p99, p99 / one_frame_ms);
  std::printf("  measured frames whose gap is not one of the joints' (±0.02 mm): %d of %zu\n", wrong + at20.wrong,
              measured + at20.stats.measured);
  std::filesystem::remove_all(fill);
  return 0;
}
