#include "monosl/acquire/frame_source.h"

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "monosl/acquire/aravis_source.h"
#include "monosl/acquire/sim_source.h"
#include "monosl/acquire/uri.h"
#include "monosl/core/build_parts.h"
#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_file.h"

namespace monosl::acquire {
namespace {

class ImageFiles : public FrameSource {
 public:
  ImageFiles(std::vector<std::string> paths, bool decode_later, std::string description)
      : paths_(std::move(paths)), decode_later_(decode_later), description_(std::move(description)) {}

  bool Next(Frame* frame) override {
    if (next_ >= paths_.size()) return false;
    *frame = Frame{};
    frame->name = paths_[next_];
    frame->id = next_;
    if (decode_later_) {
      frame->encoded = ReadImageBytes(paths_[next_]);
    } else {
      frame->image = ReadImage(paths_[next_]);
    }
    frame->arrived = std::chrono::steady_clock::now();
    ++next_;
    ++counts_.received;
    return true;
  }
  std::string description() const override { return description_; }

 private:
  std::vector<std::string> paths_;
  bool decode_later_;
  std::string description_;
  size_t next_ = 0;
};

// FFmpeg reports a damaged video on stderr before monosl can say what is wrong
// in one line. OpenCV reads this variable when it first loads FFmpeg; a level
// the user set is kept.
void QuietenFfmpeg() {
  static const bool once = [] { return setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0) == 0; }();  // AV_LOG_QUIET
  (void)once;
}

class VideoFile : public FrameSource {
 public:
  explicit VideoFile(const std::string& path) : path_(path) {
    RequireInputFile(path, "video", kMaxImageBytes * 64);
    QuietenFfmpeg();
    video_.open(path);
    if (!video_.isOpened()) {
      throw Error(path + ": cannot open the video: it is damaged, cut short, or in a format this FFmpeg does not read; "
                         "extract its frames as PNG instead");
    }
  }

  bool Next(Frame* frame) override {
    *frame = Frame{};
    if (!video_.read(frame->image) || frame->image.empty()) return false;
    frame->id = counts_.received++;
    frame->name = path_ + ":" + std::to_string(frame->id);
    frame->arrived = std::chrono::steady_clock::now();
    return true;
  }
  double frame_rate() const override {
    const double fps = video_.get(cv::CAP_PROP_FPS);
    return fps > 0 ? fps : 30.0;
  }
  std::string description() const override { return "video " + path_; }

 private:
  std::string path_;
  cv::VideoCapture video_;
};

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".pgm" ||
         ext == ".ppm";
}

// A folder's images, then every new one as it appears (polled), until StopRequested.
class WatchedFolder : public FrameSource {
 public:
  explicit WatchedFolder(std::string folder) : folder_(std::move(folder)) {}

  bool Next(Frame* frame) override {
    while (pending_.empty()) {
      if (StopRequested()) return false;
      Scan();
      if (pending_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const std::string path = pending_.front();
    pending_.erase(pending_.begin());
    *frame = Frame{};
    frame->name = path;
    frame->id = counts_.received++;
    frame->encoded = ReadImageBytes(path);
    frame->arrived = std::chrono::steady_clock::now();
    return true;
  }
  std::string description() const override { return "watched folder " + folder_; }

 private:
  // New image files, oldest name first. A file is taken once its size holds
  // still between two scans (a writer may still be writing it).
  void Scan() {
    std::error_code error;
    std::vector<std::string> fresh;
    for (const auto& entry : std::filesystem::directory_iterator(folder_, error)) {
      if (!entry.is_regular_file() || !IsImageFile(entry.path())) continue;
      const std::string path = entry.path().string();
      if (seen_.count(path)) continue;
      const auto size = entry.file_size(error);
      auto& last = sizes_[path];
      if (size == 0 || size != last) {
        last = size;
        continue;
      }
      seen_.insert(path);
      fresh.push_back(path);
    }
    if (error) throw Error("dir:" + folder_ + ": cannot list the folder (" + error.message() + ")");
    std::sort(fresh.begin(), fresh.end());
    pending_.insert(pending_.end(), fresh.begin(), fresh.end());
  }

  std::string folder_;
  std::set<std::string> seen_;
  std::map<std::string, uintmax_t> sizes_;
  std::vector<std::string> pending_;
};


std::unique_ptr<FrameSource> OpenFolder(const std::string& text) {
  const SourceUri uri = ParseSourceUri("dir", text);
  const std::string& folder = uri.name;
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) throw Error("dir:" + folder + ": not a folder");
  for (const auto& [key, value] : uri.settings) {
    if (key != "watch" || (value != "1" && value != "0")) throw Error("dir: the one setting is watch=1 (wait for new images), got " + key + "=" + value);
  }
  if (uri.settings.count("watch") && uri.settings.at("watch") == "1") return std::make_unique<WatchedFolder>(folder);
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) paths.push_back(entry.path().string());
  }
  if (error) throw Error("dir:" + folder + ": cannot list the folder (" + error.message() + ")");
  if (paths.empty()) throw Error("dir:" + folder + ": no images (.png, .tif, .jpg, .bmp, .pgm) in the folder");
  std::sort(paths.begin(), paths.end());
  return std::make_unique<ImageFiles>(std::move(paths), true, "folder " + folder);
}

}  // namespace

void FrameSource::SwitchLaserEvery(int) {
  throw Error("--background-every switches the laser through a camera's output line; " + description() +
              " is not a camera: give the laser-off frames with --background");
}

std::atomic<bool>& StopRequested() {
  static std::atomic<bool> stop{false};
  return stop;
}

bool IsVideo(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".avi" || ext == ".mp4" || ext == ".mkv" || ext == ".mov" || ext == ".webm" || ext == ".mjpeg";
}

std::unique_ptr<FrameSource> OpenFiles(const std::vector<std::string>& inputs, bool decode_later) {
  if (inputs.size() == 1 && IsVideo(inputs[0])) return std::make_unique<VideoFile>(inputs[0]);
  for (const std::string& path : inputs) {
    if (IsVideo(path)) throw Error(path + ": a video is measured on its own; give it alone, without other inputs");
  }
  return std::make_unique<ImageFiles>(inputs, decode_later, std::to_string(inputs.size()) + " image file(s)");
}

namespace {

[[noreturn]] void UnknownSource(const std::string& uri) {
  throw Error("unknown frame source '" + uri + "'; give dir:FOLDER, a video file, sim:SCENE or aravis:DEVICE (monosl camera list shows the cameras)");
}

}  // namespace

std::unique_ptr<FrameSource> OpenSource(const std::string& uri) {
  auto rest = [&](size_t n) { return uri.substr(n); };
  if (uri.rfind("dir:", 0) == 0) return OpenFolder(rest(4));
  if (uri.rfind("video:", 0) == 0) return std::make_unique<VideoFile>(rest(6));
  if (uri.rfind("aravis:", 0) == 0) return OpenAravisCamera(rest(7));
  if (uri.rfind("sim:", 0) == 0) return OpenSimulation(rest(4));
  if (IsVideo(uri)) return std::make_unique<VideoFile>(uri);
  UnknownSource(uri);
}

void CheckSourceUri(const std::string& uri) {
  if (uri.rfind("dir:", 0) == 0 || uri.rfind("video:", 0) == 0 || IsVideo(uri)) return;
  if (uri.rfind("aravis:", 0) == 0) {
    build::RequirePart("aravis");
    ParseSourceUri("aravis", uri.substr(7));
    return;
  }
  if (uri.rfind("sim:", 0) == 0) {
    ParseSourceUri("sim", uri.substr(4));
    return;
  }
  UnknownSource(uri);
}

}  // namespace monosl::acquire
