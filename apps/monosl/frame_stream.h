#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace monosl::cli {

// One frame of a stream: its image, laser-off image (may be empty) and name
// (the file, or "video.mp4:12" for frame 12 of a video).
struct StreamFrame {
  cv::Mat image, background;
  std::string name;
  std::vector<uint8_t> encoded;  // an image file's bytes, decoded on the measuring thread
};

// One frame's result: the JSON object of --json and the line printed without it.
struct StreamResult {
  nlohmann::json json;
  std::string text;
};

// What a stream is read from and how many threads measure it.
struct StreamOptions {
  std::vector<std::string> inputs;       // image files, or one video
  std::vector<std::string> backgrounds;  // none, one for every frame, or one per image
  int threads = 0;                       // 0: every core
  bool json = false;
};

// Adds --threads to a measuring command.
void AddThreadsOption(CLI::App* command, int* threads);

// True when inputs are measured frame by frame: a video, or `each` asked for.
bool IsStream(const std::vector<std::string>& inputs, bool each);

// Measures every frame on its own: a video is decoded on this thread, image
// files are read here and decoded beside their measurement, on `threads`
// other threads; each result is printed in input order (a
// JSON line with "frame" and "source" added, or "name: text"), then a
// summary line with the frame rate on stderr.
void MeasureStream(const StreamOptions& options, const std::function<StreamResult(const StreamFrame&)>& measure);

}  // namespace monosl::cli
