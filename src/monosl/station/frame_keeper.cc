#include "monosl/station/frame_keeper.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::station {
namespace {

constexpr int kJpegQuality = 85;

}  // namespace

bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name.size() < 200 && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name.find('\0') == std::string::npos;
}

FrameKeeper::FrameKeeper(std::filesystem::path folder, size_t max_files, uint64_t max_bytes)
    : folder_(std::move(folder)), max_files_(max_files), max_bytes_(max_bytes) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (!std::filesystem::is_directory(folder_)) throw Error(folder_.string() + ": cannot make the folder" + (ec ? ": " + ec.message() : ""));
  std::vector<std::pair<std::filesystem::file_time_type, Kept>> found;
  for (const auto& entry : std::filesystem::directory_iterator(folder_, ec)) {
    if (!entry.is_regular_file()) continue;
    if (entry.path().extension() == ".part") {  // cut short by a crash: never renamed, never linked
      std::filesystem::remove(entry.path(), ec);
      continue;
    }
    found.push_back({entry.last_write_time(), {entry.path().filename().string(), entry.file_size()}});
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [time, kept] : found) {
    kept_.push_back(kept);
    bytes_ += kept.bytes;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  RemoveBeyondCaps();
}

bool FrameKeeper::Keep(const std::string& name, const cv::Mat& image) {
  if (!IsPlainFileName(name) || max_files_ == 0 || max_bytes_ == 0) return false;
  // The name's extension says the format: .jpg (for the page: small, lossy) or .png (lossless).
  const std::string extension = std::filesystem::path(name).extension().string();
  const std::vector<int> settings = extension == ".jpg" ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, kJpegQuality} : std::vector<int>{};
  std::vector<uint8_t> png;
  try {
    if (!cv::imencode(extension.empty() ? ".png" : extension, image, png, settings)) return false;
  } catch (const cv::Exception&) {
    return false;
  }
  // Written under another name and renamed, so a reader never sees half a file.
  const std::filesystem::path path = folder_ / name, partial = folder_ / (name + ".part");
  FILE* file = std::fopen(partial.c_str(), "wb");
  if (!file) return false;
  const bool written = std::fwrite(png.data(), 1, png.size(), file) == png.size();
  if (std::fclose(file) != 0 || !written) return false;
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  kept_.push_back({name, png.size()});
  bytes_ += png.size();
  RemoveBeyondCaps();
  return true;
}

std::filesystem::path FrameKeeper::Find(const std::string& name) const {
  if (!IsPlainFileName(name)) return {};
  const std::filesystem::path path = folder_ / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(path, ec))) return {};
  return path;
}

void FrameKeeper::RemoveBeyondCaps() {
  while (!kept_.empty() && (kept_.size() > max_files_ || bytes_ > max_bytes_)) {
    std::error_code ec;
    std::filesystem::remove(folder_ / kept_.front().name, ec);
    bytes_ -= std::min(bytes_, kept_.front().bytes);
    kept_.pop_front();
  }
}

}  // namespace monosl::station
