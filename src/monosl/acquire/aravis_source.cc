#include "monosl/acquire/aravis_source.h"

#include <arv.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include "monosl/acquire/uri.h"
#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/number_parsing.h"

namespace monosl::acquire {
namespace {

constexpr const char* kFakePrefix = "Fake";

// An Aravis call's error as a monosl::Error naming the camera and what was being done.
void ThrowOn(GError* error, const std::string& device, const std::string& doing) {
  if (!error) return;
  const std::string message = error->message;
  g_error_free(error);
  throw Error("camera " + device + ": cannot " + doing + ": " + message);
}

struct PixelLayout {
  int type;             // OpenCV type of the view
  BayerPattern bayer;
  bool rgb;             // RGB order: converted to BGR
};

// The pixel formats handed to the stripe extractor, and how.
const std::map<std::string, std::pair<ArvPixelFormat, PixelLayout>>& PixelFormats() {
  static const std::map<std::string, std::pair<ArvPixelFormat, PixelLayout>> formats{
      {"Mono8", {ARV_PIXEL_FORMAT_MONO_8, {CV_8UC1, BayerPattern::kNone, false}}},
      {"Mono10", {ARV_PIXEL_FORMAT_MONO_10, {CV_16UC1, BayerPattern::kNone, false}}},
      {"Mono12", {ARV_PIXEL_FORMAT_MONO_12, {CV_16UC1, BayerPattern::kNone, false}}},
      {"Mono16", {ARV_PIXEL_FORMAT_MONO_16, {CV_16UC1, BayerPattern::kNone, false}}},
      {"BayerRG8", {ARV_PIXEL_FORMAT_BAYER_RG_8, {CV_8UC1, BayerPattern::kRGGB, false}}},
      {"BayerGR8", {ARV_PIXEL_FORMAT_BAYER_GR_8, {CV_8UC1, BayerPattern::kGRBG, false}}},
      {"BayerBG8", {ARV_PIXEL_FORMAT_BAYER_BG_8, {CV_8UC1, BayerPattern::kBGGR, false}}},
      {"BayerGB8", {ARV_PIXEL_FORMAT_BAYER_GB_8, {CV_8UC1, BayerPattern::kGBRG, false}}},
      {"BayerRG16", {ARV_PIXEL_FORMAT_BAYER_RG_16, {CV_16UC1, BayerPattern::kRGGB, false}}},
      {"BayerGR16", {ARV_PIXEL_FORMAT_BAYER_GR_16, {CV_16UC1, BayerPattern::kGRBG, false}}},
      {"BayerBG16", {ARV_PIXEL_FORMAT_BAYER_BG_16, {CV_16UC1, BayerPattern::kBGGR, false}}},
      {"BayerGB16", {ARV_PIXEL_FORMAT_BAYER_GB_16, {CV_16UC1, BayerPattern::kGBRG, false}}},
      {"RGB8", {ARV_PIXEL_FORMAT_RGB_8_PACKED, {CV_8UC3, BayerPattern::kNone, true}}},
  };
  return formats;
}

const std::pair<const std::string, std::pair<ArvPixelFormat, PixelLayout>>* FormatOf(ArvPixelFormat format) {
  for (const auto& entry : PixelFormats()) {
    if (entry.second.first == format) return &entry;
  }
  return nullptr;
}

std::string FormatNames() {
  std::string names;
  for (const auto& [name, format] : PixelFormats()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

struct Settings {
  std::string device;
  std::map<std::string, std::string> values;
  bool Has(const std::string& key) const { return values.count(key) > 0; }
  double Number(const std::string& key, double lo, double hi) const {
    const double v = ParseNumber(values.at(key), "aravis setting " + key);
    if (!(v >= lo && v <= hi)) {
      throw Error("aravis setting " + key + " must be " + std::to_string(lo).substr(0, 8) + "…" + std::to_string(hi).substr(0, 10) +
                  ", got " + values.at(key));
    }
    return v;
  }
};

Settings ParseSettings(const std::string& text) {
  static const char* known[] = {"exposure", "gain", "fps", "roi", "format", "buffers", "timeout", "fill"};
  const SourceUri uri = ParseSourceUri("aravis", text);
  if (uri.name.empty()) throw Error("aravis: give a device id, e.g. aravis:Fake_1 (monosl camera list shows the cameras)");
  for (const auto& setting : uri.settings) {
    const std::string& key = setting.first;
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) == std::end(known)) {
      throw Error("aravis: unknown setting '" + key + "'; the settings are exposure, gain, fps, roi, format, buffers, timeout, fill");
    }
  }
  return Settings{uri.name, uri.settings};
}

// The fake camera's frames from a folder of images, in a loop (Aravis's fill-pattern callback).
struct FakeFill {
  std::vector<cv::Mat> frames;  // already in the camera's pixel layout
  std::atomic<size_t> next{0};
};

void FillFromFrames(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat) {
  FakeFill* fill = static_cast<FakeFill*>(data);
  size_t allocated = 0;
  void* pixels = const_cast<void*>(arv_buffer_get_data(buffer, &allocated));
  const cv::Mat& frame = fill->frames[fill->next++ % fill->frames.size()];
  const size_t bytes = frame.total() * frame.elemSize();
  if (pixels && static_cast<int>(arv_buffer_get_image_width(buffer)) == frame.cols &&
      static_cast<int>(arv_buffer_get_image_height(buffer)) == frame.rows) {
    std::memcpy(pixels, frame.data, bytes);
  }
}

// The camera's buffers shared with the frames that view them: a frame's
// lease pushes its buffer back into the stream when the last copy goes.
struct BufferPool {
  ArvStream* stream = nullptr;
  ~BufferPool() {
    if (stream) g_object_unref(stream);
  }
};

class AravisCamera : public FrameSource {
 public:
  explicit AravisCamera(const Settings& s) : device_(s.device) {
    if (device_.rfind(kFakePrefix, 0) == 0) arv_enable_interface("Fake");
    GError* error = nullptr;
    camera_ = arv_camera_new(device_.c_str(), &error);
    if (!camera_) {
      if (error) g_error_free(error);
      throw Error("camera " + device_ + ": not found; monosl camera list shows the cameras Aravis sees (aravis:Fake_1 is the fake one)");
    }
    try {
      Configure(s);
      Start(s);
    } catch (...) {
      Close();
      throw;
    }
  }
  ~AravisCamera() override { Close(); }

  // The laser is wired to the camera's first user output (GenICam
  // LineSelector/LineMode/LineSource, UserOutputSelector/UserOutputValue).
  void SwitchLaserEvery(int n) override {
    static const char* needed[] = {"LineSelector", "LineSource", "UserOutputSelector", "UserOutputValue"};
    std::string missing;
    for (const char* feature : needed) {
      GError* error = nullptr;
      const bool available = arv_camera_is_feature_available(camera_, feature, &error);
      if (error) g_error_free(error);
      if (!available) missing += (missing.empty() ? "" : ", ") + std::string(feature);
    }
    if (!missing.empty()) {
      throw Error("camera " + device_ + " has no digital output line to switch the laser (no " + missing +
                  "); --background-every needs the laser wired to one, or give laser-off frames with --background");
    }
    GError* error = nullptr;
    arv_camera_set_string(camera_, "LineSelector", "Line1", &error);
    if (!error && arv_camera_is_feature_available(camera_, "LineMode", nullptr)) arv_camera_set_string(camera_, "LineMode", "Output", &error);
    if (!error) arv_camera_set_string(camera_, "LineSource", "UserOutput1", &error);
    if (!error) arv_camera_set_string(camera_, "UserOutputSelector", "UserOutput1", &error);
    ThrowOn(error, device_, "route its user output 1 to line 1 for the laser");
    SetLaser(true);
    laser_off_every_ = n;
  }

  bool Next(Frame* frame) override {
    if (laser_off_every_ > 0 && counts_.received % static_cast<uint64_t>(laser_off_every_ - 1) == 0) TakeBackground();
    if (!NextBuffer(frame)) return false;
    frame->background = background_;
    ++counts_.received;  // the laser-off frames and those skipped around them are not frames of the stream
    return true;
  }

 private:
  void SetLaser(bool on) {
    GError* error = nullptr;
    arv_camera_set_boolean(camera_, "UserOutputValue", on, &error);
    ThrowOn(error, device_, std::string("switch the laser ") + (on ? "on" : "off"));
  }

  // Laser off; the frame in flight (exposed with the laser on, perhaps) is
  // skipped and the next one kept as the background; laser on, and again
  // the frame in flight skipped.
  void TakeBackground() {
    Frame skipped, off;
    SetLaser(false);
    NextBuffer(&skipped);
    NextBuffer(&off);
    background_ = off.image.clone();
    SetLaser(true);
    NextBuffer(&skipped);
  }

  // The next complete buffer as a frame; incomplete ones go back to the camera.
  bool NextBuffer(Frame* frame) {
    for (;;) {
      ArvBuffer* buffer = arv_stream_timeout_pop_buffer(pool_->stream, timeout_us_);
      if (!buffer) {
        throw Error("camera " + device_ + ": no frame within " + std::to_string(timeout_us_ / 1000000.0).substr(0, 4) +
                    " s (disconnected, or waiting for a trigger); " + std::to_string(counts_.received) + " frame(s) received before");
      }
      if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) {
        ++incomplete_;
        arv_stream_push_buffer(pool_->stream, buffer);
        continue;
      }
      Wrap(buffer, frame);
      return true;
    }
  }
 public:
  SourceCounts counts() const override {
    SourceCounts c = counts_;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(pool_->stream, &completed, &failures, &underruns);
    c.dropped_by_camera = std::max<uint64_t>(incomplete_, failures) + underruns;
    return c;
  }
  bool live() const override { return true; }
  double frame_rate() const override { return frame_rate_; }
  BayerPattern bayer() const override { return layout_.bayer; }
  std::string description() const override {
    return "camera " + device_ + " (" + format_name_ + ", " + std::to_string(width_) + "×" + std::to_string(height_) + ")";
  }

 private:
  void Configure(const Settings& s) {
    GError* error = nullptr;
    if (s.Has("fill")) {
      if (device_.rfind(kFakePrefix, 0) != 0) throw Error("aravis setting fill is for the fake camera only (aravis:Fake_1)");
      LoadFill(s.values.at("fill"));
    }
    if (s.Has("format")) {
      const auto found = PixelFormats().find(s.values.at("format"));
      if (found == PixelFormats().end()) throw Error("aravis setting format must be one of " + FormatNames() + ", got " + s.values.at("format"));
      arv_camera_set_pixel_format(camera_, found->second.first, &error);
      ThrowOn(error, device_, "set the pixel format " + found->first);
    }
    if (s.Has("roi")) SetRegion(s.values.at("roi"));
    if (s.Has("exposure")) {
      arv_camera_set_exposure_time(camera_, s.Number("exposure", 1, 1e7), &error);
      ThrowOn(error, device_, "set the exposure time");
    }
    if (s.Has("gain")) {
      arv_camera_set_gain(camera_, s.Number("gain", 0, 1000), &error);
      ThrowOn(error, device_, "set the gain");
    }
    if (s.Has("fps")) {
      arv_camera_set_frame_rate(camera_, s.Number("fps", 0.01, 10000), &error);
      ThrowOn(error, device_, "set the frame rate");
    }
    timeout_us_ = static_cast<guint64>(1e6 * (s.Has("timeout") ? s.Number("timeout", 0.05, 3600) : 3.0));
    gint x = 0, y = 0;
    arv_camera_get_region(camera_, &x, &y, &width_, &height_, &error);
    ThrowOn(error, device_, "read the region of interest");
    const ArvPixelFormat format = arv_camera_get_pixel_format(camera_, &error);
    ThrowOn(error, device_, "read the pixel format");
    const auto* known = FormatOf(format);
    if (!known) throw Error("camera " + device_ + ": its pixel format is not one monosl reads; set format= to one of " + FormatNames());
    format_name_ = known->first;
    layout_ = known->second.second;
    frame_rate_ = arv_camera_get_frame_rate(camera_, &error);
    if (error) {  // not every camera has a frame rate feature
      g_error_free(error);
      error = nullptr;
      frame_rate_ = 0;
    }
    if (fill_) {
      for (cv::Mat& m : fill_->frames) {
        if (m.cols != width_ || m.rows != height_) {
          throw Error("aravis setting fill: the images are " + std::to_string(m.cols) + "×" + std::to_string(m.rows) +
                      " but the camera's region is " + std::to_string(width_) + "×" + std::to_string(height_));
        }
        if (m.type() != layout_.type) {
          throw Error("aravis setting fill: the images' pixel type does not match " + format_name_ +
                      " (8-bit grey images for Mono8 and Bayer 8, 16-bit for the others)");
        }
      }
      ArvFakeCamera* fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(arv_camera_get_device(camera_)));
      arv_fake_camera_set_fill_pattern(fake, FillFromFrames, fill_.get());
    }
  }

  // roi=x,y,width,height: whole numbers inside the sensor, and the camera must take it as given
  // (a camera that rounds it to its own steps would deliver frames of another size).
  void SetRegion(const std::string& text) {
    const std::vector<double> roi = ParseNumberList(text, "aravis setting roi (x,y,width,height)", 4);
    GError* error = nullptr;
    gint sensor_width = 0, sensor_height = 0;
    arv_camera_get_sensor_size(camera_, &sensor_width, &sensor_height, &error);
    ThrowOn(error, device_, "read the sensor size");
    const std::string size = std::to_string(sensor_width) + "×" + std::to_string(sensor_height);
    for (double v : roi) {
      if (v != std::floor(v) || v < 0 || v > 1e6) throw Error("aravis setting roi: x,y,width,height must be whole pixels ≥ 0, got " + text);
    }
    if (roi[2] < 1 || roi[3] < 1 || roi[0] + roi[2] > sensor_width || roi[1] + roi[3] > sensor_height) {
      throw Error("aravis setting roi: " + text + " does not lie inside the " + size + " sensor of camera " + device_ +
                  "; give x,y,width,height with width, height ≥ 1, x + width ≤ " + std::to_string(sensor_width) + " and y + height ≤ " +
                  std::to_string(sensor_height));
    }
    const gint want[4] = {static_cast<gint>(roi[0]), static_cast<gint>(roi[1]), static_cast<gint>(roi[2]), static_cast<gint>(roi[3])};
    arv_camera_set_region(camera_, want[0], want[1], want[2], want[3], &error);
    ThrowOn(error, device_, "set the region of interest");
    gint got[4] = {0, 0, 0, 0};
    arv_camera_get_region(camera_, &got[0], &got[1], &got[2], &got[3], &error);
    ThrowOn(error, device_, "read the region of interest");
    if (!std::equal(want, want + 4, got)) {
      throw Error("aravis setting roi: camera " + device_ + " took " + text + " as " + std::to_string(got[0]) + "," + std::to_string(got[1]) +
                  "," + std::to_string(got[2]) + "," + std::to_string(got[3]) + "; give a region on its own steps of position and size");
    }
  }

  // The fill images, and the fake sensor made as large as they are.
  void LoadFill(const std::string& folder) {
    std::unique_ptr<FrameSource> images = OpenSource("dir:" + folder);
    fill_ = std::make_unique<FakeFill>();
    Frame f;
    while (images->Next(&f) && fill_->frames.size() < 64) {
      cv::Mat m = DecodeImage(f.encoded, f.name);
      if (m.channels() != 1) throw Error(f.name + ": the fake camera plays grey images (Mono or raw Bayer); this one has colour");
      fill_->frames.push_back(m);
    }
    const cv::Mat& first = fill_->frames.front();
    ArvFakeCamera* fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(arv_camera_get_device(camera_)));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, static_cast<guint32>(first.cols));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, static_cast<guint32>(first.rows));
    GError* error = nullptr;
    arv_camera_set_region(camera_, 0, 0, first.cols, first.rows, &error);
    ThrowOn(error, device_, "set the region to the fill images' size");
    if (first.depth() == CV_16U) {
      arv_camera_set_pixel_format(camera_, ARV_PIXEL_FORMAT_MONO_16, &error);
      ThrowOn(error, device_, "set the pixel format Mono16");
    }
  }

  void Start(const Settings& s) {
    GError* error = nullptr;
    pool_ = std::make_shared<BufferPool>();
    pool_->stream = arv_camera_create_stream(camera_, nullptr, nullptr, &error);
    ThrowOn(error, device_, "open a stream");
    if (!pool_->stream) throw Error("camera " + device_ + ": cannot open a stream");
    const size_t payload = arv_camera_get_payload(camera_, &error);
    ThrowOn(error, device_, "read the payload size");
    const int buffers = s.Has("buffers") ? static_cast<int>(s.Number("buffers", 2, 256)) : 16;
    for (int i = 0; i < buffers; ++i) arv_stream_push_buffer(pool_->stream, arv_buffer_new(payload, nullptr));
    arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
    ThrowOn(error, device_, "set continuous acquisition");
    arv_camera_start_acquisition(camera_, &error);
    ThrowOn(error, device_, "start acquisition");
    started_ = true;
  }

  // A view of the buffer (or, for RGB8, its BGR copy) and the lease that gives it back.
  void Wrap(ArvBuffer* buffer, Frame* frame) {
    *frame = Frame{};
    size_t size = 0;
    void* data = const_cast<void*>(arv_buffer_get_data(buffer, &size));
    const int w = static_cast<int>(arv_buffer_get_image_width(buffer)), h = static_cast<int>(arv_buffer_get_image_height(buffer));
    cv::Mat view(h, w, layout_.type, data);
    std::shared_ptr<BufferPool> pool = pool_;
    auto lease = std::shared_ptr<void>(buffer, [pool](void* b) { arv_stream_push_buffer(pool->stream, static_cast<ArvBuffer*>(b)); });
    if (layout_.rgb) {
      cv::cvtColor(view, frame->image, cv::COLOR_RGB2BGR);
    } else {
      frame->image = view;
      frame->lease = std::move(lease);
    }
    frame->id = arv_buffer_get_frame_id(buffer);
    frame->timestamp_ns = arv_buffer_get_timestamp(buffer);
    frame->name = "aravis:" + device_ + "#" + std::to_string(frame->id);
    frame->pixel_format = format_name_;
    frame->bayer = layout_.bayer;
    frame->arrived = std::chrono::steady_clock::now();
  }

  void Close() {
    if (camera_ && started_) {
      GError* error = nullptr;
      arv_camera_stop_acquisition(camera_, &error);
      if (error) g_error_free(error);
    }
    if (camera_ && fill_) {
      ArvFakeCamera* fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(arv_camera_get_device(camera_)));
      arv_fake_camera_set_fill_pattern(fake, nullptr, nullptr);
    }
    pool_.reset();  // frames still held keep the stream until they go
    if (camera_) g_object_unref(camera_);
    camera_ = nullptr;
  }

  std::string device_;
  ArvCamera* camera_ = nullptr;
  int laser_off_every_ = 0;
  cv::Mat background_;
  std::shared_ptr<BufferPool> pool_;
  std::unique_ptr<FakeFill> fill_;
  PixelLayout layout_{CV_8UC1, BayerPattern::kNone, false};
  std::string format_name_;
  gint width_ = 0, height_ = 0;
  double frame_rate_ = 0;
  guint64 timeout_us_ = 3000000;
  bool started_ = false;
  uint64_t incomplete_ = 0;
};

}  // namespace

std::vector<CameraInfo> ListCameras(bool include_fake) {
  if (include_fake) arv_enable_interface("Fake");
  arv_update_device_list();
  std::vector<CameraInfo> cameras;
  auto text = [](const char* s) { return std::string(s ? s : ""); };
  for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
    cameras.push_back({text(arv_get_device_id(i)), text(arv_get_device_vendor(i)), text(arv_get_device_model(i)),
                       text(arv_get_device_serial_nbr(i)), text(arv_get_device_protocol(i)), text(arv_get_device_address(i))});
  }
  return cameras;
}

std::unique_ptr<FrameSource> OpenAravisCamera(const std::string& device_and_settings) {
  return std::make_unique<AravisCamera>(ParseSettings(device_and_settings));
}

}  // namespace monosl::acquire
