#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace monosl::cli {

// True for the file extensions read as a video rather than an image.
bool IsVideo(const std::string& path);

// Frames one by one from image files (in the order given) or one video.
class FrameSource {
 public:
  explicit FrameSource(const std::vector<std::string>& inputs);  // throws monosl::Error for a video it cannot open
  bool Next(cv::Mat* frame);  // false at the end
  double frame_rate() const;  // the video's, or 30 for images

 private:
  std::vector<std::string> inputs_;
  size_t next_ = 0;
  cv::VideoCapture video_;
};

}  // namespace monosl::cli
