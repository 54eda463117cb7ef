#pragma once

#include <opencv2/core.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "monosl/core/bayer.h"

namespace monosl::acquire {

// One frame from a source: its pixels and where and when they came from.
struct Frame {
  // May view a camera's buffer without a copy: valid while `lease` is held
  // (copies of the Frame share it; the buffer returns to the camera's pool
  // when the last one goes).
  cv::Mat image;
  std::shared_ptr<void> lease;
  std::vector<uint8_t> encoded;  // an image file's bytes, decoded later (on a measuring thread); `image` is then empty
  cv::Mat background;            // the laser-off frame that belongs to it, when there is one
  std::string name;              // "a.png", "run.mp4:12", "aravis:Fake_1#1043"
  uint64_t id = 0;               // the camera's frame id, or the index in the source
  uint64_t timestamp_ns = 0;     // the camera's exposure time stamp; 0 for files
  std::string pixel_format;      // GenICam name for camera frames ("Mono8", "BayerRG16" …); empty for files
  BayerPattern bayer = BayerPattern::kNone;
  std::chrono::steady_clock::time_point arrived;  // when monosl received it
};

// How a source has fared so far.
struct SourceCounts {
  uint64_t received = 0;           // frames handed on by Next
  uint64_t dropped_by_camera = 0;  // lost before monosl saw them: incomplete, or no free buffer
};

}  // namespace monosl::acquire
