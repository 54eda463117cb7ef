#pragma once

#include <CLI/CLI.hpp>
#include <any>
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/acquire/frame_source.h"

namespace monosl::cli {

// One frame of a stream, decoded, with its laser-off image (may be empty).
using StreamFrame = acquire::Frame;

// One frame's result: the JSON object of --json and the line printed without it.
struct StreamResult {
  nlohmann::json json;
  std::string text;
  std::any measurement;  // the command's own result, for a Grouping
  std::string source;    // what it was measured from (set by the stream)
};

// Turns the results, in frame order, into what is printed: none, one, or
// several (e.g. K frames of one joint combined). Called once more with
// `end` set (and an empty result) when the stream ends.
using Grouping = std::function<std::vector<StreamResult>(StreamResult&& result, bool end)>;

// What a stream is read from, how many threads measure it, and when it ends.
struct StreamOptions {
  std::vector<std::string> inputs;       // image files, or one video (when `source` is empty)
  std::vector<std::string> backgrounds;  // none, one for every frame, or one per image
  int threads = 0;                       // 0: every core
  bool json = false;
  std::string source;                    // a frame-source URI (dir:, video, aravis:) instead of `inputs`
  long max_frames = 0;                   // 0: no limit
  double duration_s = 0;                 // 0: no limit
  int background_every = 0;              // a camera: the laser off for one frame in N, the background of the next ones
};

// Adds --threads to a measuring command.
void AddThreadsOption(CLI::App* command, int* threads);
// Adds --source, --max-frames and --duration.
void AddSourceOptions(CLI::App* command, StreamOptions* options);

// While it lives, Ctrl-C ends the stream cleanly (acquire::StopRequested);
// the previous handler comes back after.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  void (*previous_)(int);
};

// The frames of a command that measures them in order on one thread (slip,
// track): image files or a video, or a --source, until its end, a limit of
// `options` or Ctrl-C.
class SequentialFrames {
 public:
  SequentialFrames(const std::vector<std::string>& inputs, const StreamOptions& options);
  bool Next(acquire::Frame* frame);
  const acquire::FrameSource& source() const { return *source_; }

 private:
  std::unique_ptr<acquire::FrameSource> source_;
  StreamOptions limits_;
  long read_ = 0;
  std::chrono::steady_clock::time_point start_;
  InterruptScope interrupt_;
};

// Throws when options that only a stream has (--max-frames, --duration,
// --background-every) are given to a single measurement.
void RequireNoStreamOptions(const StreamOptions& options);

// True when inputs are measured frame by frame: a video, or `each` asked for.
bool IsStream(const std::vector<std::string>& inputs, bool each);

// Measures every frame on its own on `threads` threads; a video or camera is
// read on this thread, image files are read here and decoded beside their
// measurement. Each result is printed in input order (a JSON line with
// "frame" and "source" added, or "name: text"). A camera's frames are never
// waited for: when every thread is busy a frame is dropped and counted.
// Ctrl-C, --max-frames or --duration end the stream; a summary line on
// stderr gives the frame rate and, for a camera, the frames received,
// measured and dropped and the latency from arrival to result.
void MeasureStream(const StreamOptions& options, const std::function<StreamResult(const StreamFrame&)>& measure,
                   const Grouping& grouping = nullptr);

}  // namespace monosl::cli
