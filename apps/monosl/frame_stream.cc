#include "frame_stream.h"

#include <opencv2/core/utility.hpp>

#include <chrono>
#include <optional>
#include <cstdio>
#include <thread>

#include "cli_util.h"
#include "frame_source.h"
#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/ordered_pipeline.h"

namespace monosl::cli {

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "threads that measure a stream of frames (default: every core)")
      ->check(CLI::Range(1, 256));
}

bool IsStream(const std::vector<std::string>& inputs, bool each) { return each || (inputs.size() == 1 && IsVideo(inputs[0])); }

void MeasureStream(const StreamOptions& o, const std::function<StreamResult(const StreamFrame&)>& measure) {
  const bool video = o.inputs.size() == 1 && IsVideo(o.inputs[0]);
  if (o.backgrounds.size() > 1 && (video || o.backgrounds.size() != o.inputs.size())) {
    throw Error("give one --background for every frame, or one per image (" + std::to_string(o.inputs.size()) + " inputs, " +
                std::to_string(o.backgrounds.size()) + " backgrounds)");
  }
  const cv::Mat shared_background = o.backgrounds.size() == 1 ? ReadImage(o.backgrounds[0]) : cv::Mat();
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // The measuring threads are the parallelism; OpenCV's own pool would only compete with them.
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(1);

  auto name_of = [&](size_t i) { return video ? o.inputs[0] + ":" + std::to_string(i) : o.inputs[i]; };
  std::optional<FrameSource> video_source;
  if (video) video_source.emplace(o.inputs);
  size_t index = 0;
  auto next = [&](StreamFrame* frame) {
    if (video_source) {
      if (!video_source->Next(&frame->image)) return false;
    } else {
      if (index >= o.inputs.size()) return false;
      frame->encoded = ReadImageBytes(o.inputs[index]);
    }
    frame->name = name_of(index);
    frame->background = o.backgrounds.size() > 1 ? ReadImage(o.backgrounds[index]) : shared_background;
    ++index;
    return true;
  };
  size_t delivered = 0;
  auto deliver = [&](StreamResult&& r) {
    const std::string name = name_of(delivered);
    if (o.json) {
      r.json["frame"] = delivered;
      r.json["source"] = name;
      PrintJson(r.json);
    } else {
      std::printf("%s: %s\n", name.c_str(), r.text.c_str());
      std::fflush(stdout);
    }
    ++delivered;
  };
  auto decode_and_measure = [&](const StreamFrame& frame) {
    if (frame.encoded.empty()) return measure(frame);
    StreamFrame decoded{DecodeImage(frame.encoded, frame.name), frame.background, frame.name, {}};
    return measure(decoded);
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    RunOrdered<StreamFrame, StreamResult>(threads, next, decode_and_measure, deliver);
  } catch (...) {
    cv::setNumThreads(opencv_threads);
    throw;
  }
  cv::setNumThreads(opencv_threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "monosl: %zu frame(s) in %.2f s, %.1f frames/s on %d thread(s)\n", delivered, seconds,
               seconds > 0 ? delivered / seconds : 0.0, threads);
}

}  // namespace monosl::cli
