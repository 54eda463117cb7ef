// Frames of any size, format and content through the measuring entry
// points: stripe extraction, gap & flush and surface measurement, on a
// sensor designed for the frame's size. The input's first bytes choose the
// size (16…128 px a side), the format (mono, colour or Bayer, 8 or 16 bits,
// with or without a laser-off frame) and the entry point (one per input, so
// that each input costs one measurement); the rest are the pixels.
// Every frame is a result (with whatever status) or one monosl::Error.
#include <opencv2/core.hpp>

#include <cstdint>
#include <cstring>
#include <algorithm>
#include <map>
#include <memory>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/surface_measurement.h"

namespace {

// The sensor designed for the frame's size, or null where that design cannot
// see its laser lines (a frame far taller than it is wide): the design is
// refused with a monosl::Error, and there is nothing to measure.
const monosl::Sensor* SensorFor(int width, int height) {
  static std::map<std::pair<int, int>, std::unique_ptr<monosl::Sensor>> sensors;
  const auto found = sensors.find({width, height});
  if (found != sensors.end()) return found->second.get();
  monosl::SensorDesign design;
  design.image_width = width;
  design.image_height = height;
  // The thesis module's field of view on fewer, larger pixels.
  design.pixel_pitch_um = 50.0;
  // At least 52 px: the camera refuses a focal length under 50 px (the narrowest frames would have 45).
  design.focal_length_mm = std::max(16.0 * 50.0 / (2.2 * 2590.0 / width), 2.6);
  std::unique_ptr<monosl::Sensor> sensor;
  try {
    sensor = std::make_unique<monosl::Sensor>(monosl::DesignSensor(design));
  } catch (const monosl::Error&) {
  }
  return (sensors[{width, height}] = std::move(sensor)).get();
}

cv::Mat Pixels(const uint8_t* data, size_t size, int width, int height, int type) {
  cv::Mat m(height, width, type);
  const size_t bytes = m.total() * m.elemSize();
  for (size_t i = 0; i < bytes; ++i) m.data[i] = size ? data[i % size] : 0;
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const int width = 16 + data[0] % 113, height = 16 + data[1] % 113;
  const int kind = data[2] % 7;
  static const int types[] = {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC1, CV_8UC1, CV_8UC4};
  const monosl::Sensor* designed = SensorFor(width, height);
  if (!designed) return 0;
  const monosl::Sensor& sensor = *designed;
  const cv::Mat image = Pixels(data + 3, size - 3, width, height, types[kind]);
  const cv::Mat background = kind == 5 ? Pixels(data + 3 + (size - 3) / 2, (size - 3) / 2, width, height, CV_8UC1) : cv::Mat();
  monosl::stripe::StripeOptions stripes;
  if (kind == 4) stripes.bayer = monosl::BayerPattern::kRGGB;
  try {
    switch (data[2] / 7 % 3) {
      case 0:
        monosl::stripe::StripeExtractor(stripes, &sensor).Extract(image, background);
        break;
      case 1: {
        monosl::gapflush::GapFlushOptions options;
        options.stripes = stripes;
        monosl::gapflush::GapFlushGauge(sensor, options).Measure(image, background);
        break;
      }
      default: {
        monosl::surface::SurfaceOptions options;
        options.stripes = stripes;
        const std::vector<cv::Mat> backgrounds = background.empty() ? std::vector<cv::Mat>{} : std::vector<cv::Mat>{background};
        monosl::surface::MeasureSurface(sensor, {image}, backgrounds, {}, options);
      }
    }
  } catch (const monosl::Error&) {
  }
  return 0;
}
