#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>

namespace monosl::station {

// A folder of images that keeps the newest: beyond `max_files` files or
// `max_bytes` bytes the oldest go. Names are plain file names; nothing is
// read or written outside the folder.
class FrameKeeper {
 public:
  // Makes the folder if missing and counts what is already in it (oldest by
  // modification time). Throws monosl::Error when it cannot be made.
  FrameKeeper(std::filesystem::path folder, size_t max_files, uint64_t max_bytes);

  // Writes the image in the format of the name's extension (.png, .jpg); false
  // when it cannot (the result stays stored without it).
  bool Keep(const std::string& name, const cv::Mat& image);
  // The file of `name` if it is a plain name and the file is there; empty otherwise.
  std::filesystem::path Find(const std::string& name) const;
  const std::filesystem::path& folder() const { return folder_; }

 private:
  struct Kept {
    std::string name;
    uint64_t bytes;
  };
  void RemoveBeyondCaps();

  std::filesystem::path folder_;
  size_t max_files_;
  uint64_t max_bytes_;
  mutable std::mutex mutex_;
  std::deque<Kept> kept_;
  uint64_t bytes_ = 0;
};

// True for a name that stays in its folder: no separators, not "." or "..".
bool IsPlainFileName(const std::string& name);

}  // namespace monosl::station
