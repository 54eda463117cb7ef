#include "frame_source.h"

#include <cctype>
#include <filesystem>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_file.h"

namespace monosl::cli {

bool IsVideo(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".avi" || ext == ".mp4" || ext == ".mkv" || ext == ".mov" || ext == ".webm" || ext == ".mjpeg";
}

FrameSource::FrameSource(const std::vector<std::string>& inputs) : inputs_(inputs) {
  if (inputs.size() == 1 && IsVideo(inputs[0])) {
    RequireInputFile(inputs[0], "video", kMaxImageBytes * 64);
    video_.open(inputs[0]);
    if (!video_.isOpened()) throw Error(inputs[0] + ": cannot open the video (unsupported codec?); extract its frames as PNG instead");
  }
}

bool FrameSource::Next(cv::Mat* frame) {
  if (video_.isOpened()) return video_.read(*frame) && !frame->empty();
  if (next_ >= inputs_.size()) return false;
  *frame = ReadImage(inputs_[next_++]);
  return true;
}

double FrameSource::frame_rate() const {
  const double fps = video_.isOpened() ? video_.get(cv::CAP_PROP_FPS) : 0.0;
  return fps > 0 ? fps : 30.0;
}

}  // namespace monosl::cli
