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
#include "monosl/acquire/stream_runner.h"
#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/statistics.h"

namespace monosl::cli {
namespace {

std::atomic<bool>& interrupted = acquire::StopRequested();
void OnInterrupt(int) { interrupted = true; }

// A result on its way to the output, with where it came from.
struct Measured {
  StreamResult result;
  std::string name;
  uint64_t id = 0;
};


// "monosl: 12 frame(s) in 0.59 s, 20.4 frames/s on 2 thread(s)", and for a camera what it received and dropped.
void PrintSummary(const acquire::FrameSource& source, const acquire::StreamStats& s, int threads) {
  std::fprintf(stderr, "monosl: %zu frame(s) in %.2f s, %.1f frames/s on %d thread(s)", s.measured, s.seconds,
               s.seconds > 0 ? s.measured / s.seconds : 0.0, threads);
  if (source.live()) {
    const acquire::SourceCounts c = source.counts();
    std::fprintf(stderr, "; %s: received %llu, measured %zu, dropped by the camera %llu, dropped by monosl %llu",
                 source.description().c_str(), static_cast<unsigned long long>(c.received), s.measured,
                 static_cast<unsigned long long>(c.dropped_by_camera), static_cast<unsigned long long>(s.dropped_by_monosl));
    if (!s.latencies_ms.empty()) {
      std::fprintf(stderr, "; latency median %.1f ms, max %.1f ms", Median(s.latencies_ms),
                   *std::max_element(s.latencies_ms.begin(), s.latencies_ms.end()));
    }
  }
  std::fprintf(stderr, "%s\n", interrupted ? " (interrupted)" : "");
}

std::unique_ptr<acquire::FrameSource> OpenStream(const StreamOptions& o) {
  if (!o.source.empty()) {
    if (!o.inputs.empty()) throw Error("give the frames either as files or with --source, not both");
    std::unique_ptr<acquire::FrameSource> source = acquire::OpenSource(o.source);
    if (o.background_every > 0) source->SwitchLaserEvery(o.background_every);
    return source;
  }
  if (o.background_every > 0) throw Error("--background-every is for a camera (--source aravis:…)");
  return acquire::OpenFiles(o.inputs, true);
}

}  // namespace

InterruptScope::InterruptScope() {
  interrupted = false;
  previous_ = std::signal(SIGINT, OnInterrupt);
}

InterruptScope::~InterruptScope() { std::signal(SIGINT, previous_); }

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "threads that measure a stream of frames (default: every core)")
      ->check(CLI::Range(1, 256));
}

void AddSourceOptions(CLI::App* command, StreamOptions* o) {
  command->add_option("--source", o->source, "measure a stream: dir:FOLDER, a video, or aravis:CAMERA (docs/formats.md \"Frame sources\")");
  command->add_option("--max-frames", o->max_frames, "end the stream after this many frames")->check(CLI::Range(1L, 1000000000L));
  command->add_option("--duration", o->duration_s, "end the stream after this many seconds")->check(CLI::Range(0.001, 1e7));
  command->add_option("--background-every", o->background_every,
                      "a camera: switch the laser off for one frame in N (its digital output line) as the background of the next ones")
      ->check(CLI::Range(2, 100000));
}

SequentialFrames::SequentialFrames(const std::vector<std::string>& inputs, const StreamOptions& options) : limits_(options) {
  if (inputs.empty() && options.source.empty()) throw Error("give the frames (images in order, or a video), or a stream with --source");
  StreamOptions o = options;
  o.inputs = inputs;
  source_ = OpenStream(o);
  start_ = std::chrono::steady_clock::now();
}

bool SequentialFrames::Next(acquire::Frame* frame) {
  if (interrupted || (limits_.max_frames > 0 && read_ >= limits_.max_frames)) return false;
  if (limits_.duration_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= limits_.duration_s) {
    return false;
  }
  if (!source_->Next(frame)) return false;
  if (!frame->encoded.empty()) {
    frame->image = DecodeImage(frame->encoded, frame->name);
    frame->encoded.clear();
  }
  ++read_;
  return true;
}

void RequireNoStreamOptions(const StreamOptions& o) {
  if (o.max_frames > 0 || o.duration_s > 0 || o.background_every > 0) {
    throw Error("--max-frames, --duration and --background-every are for a stream (--source, a video or --each)");
  }
}

bool IsStream(const std::vector<std::string>& inputs, bool each) { return each || (inputs.size() == 1 && acquire::IsVideo(inputs[0])); }

void MeasureStream(const StreamOptions& o, const std::function<StreamResult(const StreamFrame&)>& measure, const Grouping& grouping) {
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

  const std::function<void(StreamFrame*, size_t)> prepare = [&](StreamFrame* frame, size_t index) {
    if (!frame->background.empty()) return;  // the camera's own laser-off frame
    frame->background = per_image_backgrounds ? ReadImage(o.backgrounds[index]) : shared_background;
  };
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
    return m;
  };
  size_t printed = 0;
  auto print = [&](StreamResult&& r) {
    if (o.json) {
      r.json["frame"] = printed;
      r.json["source"] = r.source;
      PrintJson(r.json);
    } else {
      std::printf("%s: %s\n", r.source.c_str(), r.text.c_str());
      std::fflush(stdout);
    }
    ++printed;
  };
  const std::function<void(Measured&&, double)> deliver = [&](Measured&& m, double latency_ms) {
    m.result.source = m.name;
    if (source->live()) {
      m.result.json["frame_id"] = m.id;
      m.result.json["latency_ms"] = latency_ms;
    }
    if (!grouping) {
      print(std::move(m.result));
      return;
    }
    for (StreamResult& r : grouping(std::move(m.result), false)) print(std::move(r));
  };
  const bool terminal = source->live() && isatty(STDERR_FILENO);
  double shown = 0;
  const std::function<void(const acquire::StreamStats&)> progress = [&](const acquire::StreamStats& s) {
    if (!terminal || s.seconds < shown + 1.0) return;
    shown = s.seconds;
    std::fprintf(stderr, "\r%.1f frames/s, %zu measured, %llu dropped   ", s.measured / s.seconds, s.measured,
                 static_cast<unsigned long long>(s.dropped_by_monosl + source->counts().dropped_by_camera));
  };

  acquire::StreamStats stats;
  std::exception_ptr error;
  try {
    acquire::MeasureFrames<StreamFrame, Measured>(*source, threads, {o.max_frames, o.duration_s, &interrupted}, prepare, work, deliver,
                                                  progress, &stats);
  } catch (...) {
    error = std::current_exception();
  }
  cv::setNumThreads(opencv_threads);
  if (grouping && !error) {
    for (StreamResult& r : grouping(StreamResult{}, true)) print(std::move(r));
  }
  if (terminal) std::fprintf(stderr, "\n");
  if (!error) {
    PrintSummary(*source, stats, threads);
    return;
  }
  // One line: the error, naming the frame, and where the stream stopped.
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + "; the stream stopped there, after " + std::to_string(stats.measured) + " frame(s) measured");
  }
}

}  // namespace monosl::cli
