#include "frame_stream.h"

#include <opencv2/core/utility.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <thread>

#include "cli_util.h"
#include "monosl/acquire/frame_source.h"
#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/ordered_pipeline.h"
#include "monosl/core/statistics.h"

namespace monosl::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> interrupted{false};
void OnInterrupt(int) { interrupted = true; }

// A result on its way to the output, with where it came from.
struct Measured {
  StreamResult result;
  std::string name;
  uint64_t id = 0;
  double latency_ms = 0;  // from the frame's arrival to its result
};

// Ctrl-C ends the stream cleanly while it runs; the previous handler comes back after.
class InterruptScope {
 public:
  InterruptScope() {
    interrupted = false;
    previous_ = std::signal(SIGINT, OnInterrupt);
  }
  ~InterruptScope() { std::signal(SIGINT, previous_); }

 private:
  void (*previous_)(int);
};

std::unique_ptr<acquire::FrameSource> OpenStream(const StreamOptions& o) {
  if (!o.source.empty()) {
    if (!o.inputs.empty()) throw Error("give the frames either as files or with --source, not both");
    return acquire::OpenSource(o.source);
  }
  return acquire::OpenFiles(o.inputs, true);
}

}  // namespace

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "threads that measure a stream of frames (default: every core)")
      ->check(CLI::Range(1, 256));
}

void AddSourceOptions(CLI::App* command, StreamOptions* o) {
  command->add_option("--source", o->source, "measure a stream: dir:FOLDER, a video, or aravis:CAMERA (docs/formats.md \"Frame sources\")");
  command->add_option("--max-frames", o->max_frames, "end the stream after this many frames")->check(CLI::Range(1L, 1000000000L));
  command->add_option("--duration", o->duration_s, "end the stream after this many seconds")->check(CLI::Range(0.001, 1e7));
}

bool IsStream(const std::vector<std::string>& inputs, bool each) { return each || (inputs.size() == 1 && acquire::IsVideo(inputs[0])); }

void MeasureStream(const StreamOptions& o, const std::function<StreamResult(const StreamFrame&)>& measure) {
  std::unique_ptr<acquire::FrameSource> source = OpenStream(o);
  const bool per_image_backgrounds = o.backgrounds.size() > 1;
  if (per_image_backgrounds && (!o.source.empty() || o.backgrounds.size() != o.inputs.size() || acquire::IsVideo(o.inputs[0]))) {
    throw Error("give one --background for every frame, or one per image (" + std::to_string(o.inputs.size()) + " inputs, " +
                std::to_string(o.backgrounds.size()) + " backgrounds)");
  }
  const cv::Mat shared_background = o.backgrounds.size() == 1 ? ReadImage(o.backgrounds[0]) : cv::Mat();
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // The measuring threads are the parallelism; OpenCV's own pool would only compete with them.
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const InterruptScope interrupt_scope;

  size_t delivered = 0;
  std::vector<double> latencies;
  const std::function<Measured(const StreamFrame&)> work = [&](const StreamFrame& frame) {
    Measured m;
    if (frame.encoded.empty()) {
      m.result = measure(frame);
    } else {
      StreamFrame decoded = frame;
      decoded.image = DecodeImage(frame.encoded, frame.name);
      decoded.encoded.clear();
      m.result = measure(decoded);
    }
    m.name = frame.name;
    m.id = frame.id;
    m.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - frame.arrived).count();
    return m;
  };
  const std::function<void(Measured&&)> deliver = [&](Measured&& m) {
    if (source->live()) latencies.push_back(m.latency_ms);
    if (o.json) {
      m.result.json["frame"] = delivered;
      m.result.json["source"] = m.name;
      if (source->live()) {
        m.result.json["frame_id"] = m.id;
        m.result.json["latency_ms"] = m.latency_ms;
      }
      PrintJson(m.result.json);
    } else {
      std::printf("%s: %s\n", m.name.c_str(), m.result.text.c_str());
      std::fflush(stdout);
    }
    ++delivered;
  };

  const auto start = Clock::now();
  const bool progress = source->live() && isatty(STDERR_FILENO);
  auto last_progress = start;
  uint64_t dropped_by_monosl = 0;
  OrderedRun<StreamFrame, Measured> run(work, deliver);
  run.Start(threads);
  const size_t ahead = 2 * static_cast<size_t>(threads);
  size_t read = 0;
  std::exception_ptr read_error;
  try {
    for (;;) {
      if (interrupted || (o.max_frames > 0 && read >= static_cast<size_t>(o.max_frames))) break;
      if (o.duration_s > 0 && std::chrono::duration<double>(Clock::now() - start).count() >= o.duration_s) break;
      StreamFrame frame;
      try {
        if (!source->Next(&frame)) break;
      } catch (...) {
        read_error = std::current_exception();  // the frames before it are still measured
        break;
      }
      frame.background = per_image_backgrounds ? ReadImage(o.backgrounds[read]) : shared_background;
      ++read;
      if (source->live() && run.pending() >= ahead) {
        ++dropped_by_monosl;  // every thread busy: the frame's buffer goes back to the camera
      } else {
        run.Push(std::move(frame));
      }
      while (run.TryDeliverNext()) {
      }
      while (!source->live() && run.pending() >= ahead) run.DeliverNext();
      if (progress && Clock::now() - last_progress > std::chrono::seconds(1)) {
        last_progress = Clock::now();
        const double seconds = std::chrono::duration<double>(last_progress - start).count();
        std::fprintf(stderr, "\r%.1f frames/s, %zu measured, %llu dropped   ", delivered / seconds, delivered,
                     static_cast<unsigned long long>(dropped_by_monosl + source->counts().dropped_by_camera));
      }
    }
    while (run.pending() > 0) run.DeliverNext();
  } catch (...) {
    run.Stop();
    cv::setNumThreads(opencv_threads);
    throw;
  }
  run.Stop();
  cv::setNumThreads(opencv_threads);
  if (progress) std::fprintf(stderr, "\n");
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr, "monosl: %zu frame(s) in %.2f s, %.1f frames/s on %d thread(s)", delivered, seconds,
               seconds > 0 ? delivered / seconds : 0.0, threads);
  if (source->live()) {
    const acquire::SourceCounts c = source->counts();
    std::fprintf(stderr, "; %s: received %llu, measured %zu, dropped by the camera %llu, dropped by monosl %llu",
                 source->description().c_str(), static_cast<unsigned long long>(c.received), delivered,
                 static_cast<unsigned long long>(c.dropped_by_camera), static_cast<unsigned long long>(dropped_by_monosl));
    if (!latencies.empty()) {
      std::fprintf(stderr, "; latency median %.1f ms, max %.1f ms", Median(latencies), *std::max_element(latencies.begin(), latencies.end()));
    }
  }
  std::fprintf(stderr, "%s\n", interrupted ? " (interrupted)" : "");
  if (read_error) std::rethrow_exception(read_error);
}

}  // namespace monosl::cli
