// Stripe extraction and the whole gap & flush measurement on every input
// format a camera delivers: 8- and 16-bit mono, BGR and BGRA, Bayer raw
// (RGGB) 8 and 16 bits, each with and without a laser-off frame. One
// 5-megapixel frame of the sample pattern (red laser, room light), one
// thread; each time is also given as a multiple of one memory pass over the
// frame (a cv::Mat::copyTo of it).
//   build/bench/bench_formats [repeats=21] [only formats whose name holds this]
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/io/status_names.h"
#include "monosl/stripe/extractor.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "timing.h"

using namespace monosl;

namespace {

struct Format {
  std::string name;
  cv::Mat image, background;
  BayerPattern bayer = BayerPattern::kNone;
  bool colour = false;
};

// The RGGB mosaic of a BGR frame: each site keeps its own colour's value.
cv::Mat Mosaic(const cv::Mat& bgr) {
  cv::Mat raw(bgr.size(), CV_MAKETYPE(bgr.depth(), 1));
  std::vector<cv::Mat> planes;
  cv::split(bgr, planes);
  for (int y = 0; y < raw.rows; ++y) {
    for (int x = 0; x < raw.cols; ++x) {
      const int channel = (y % 2 == 0 && x % 2 == 0) ? 2 : (y % 2 == 1 && x % 2 == 1) ? 0 : 1;
      if (raw.depth() == CV_8U) {
        raw.at<uint8_t>(y, x) = planes[channel].at<uint8_t>(y, x);
      } else {
        raw.at<uint16_t>(y, x) = planes[channel].at<uint16_t>(y, x);
      }
    }
  }
  return raw;
}

cv::Mat Wide(const cv::Mat& m) {
  cv::Mat out;
  m.convertTo(out, CV_MAKETYPE(CV_16U, m.channels()), 256.0);
  return out;
}

cv::Mat WithAlpha(const cv::Mat& bgr) {
  cv::Mat out;
  cv::cvtColor(bgr, out, cv::COLOR_BGR2BGRA);
  return out;
}

std::vector<Format> Formats(const sim::RenderedFrame& mono, const sim::RenderedFrame& colour) {
  return {
      {"mono 8-bit", mono.image, mono.laser_off},
      {"mono 16-bit", Wide(mono.image), Wide(mono.laser_off)},
      {"BGR 8-bit", colour.image, colour.laser_off, BayerPattern::kNone, true},
      {"BGRA 8-bit", WithAlpha(colour.image), WithAlpha(colour.laser_off), BayerPattern::kNone, true},
      {"BGR 16-bit", Wide(colour.image), Wide(colour.laser_off), BayerPattern::kNone, true},
      {"Bayer RGGB 8-bit", Mosaic(colour.image), Mosaic(colour.laser_off), BayerPattern::kRGGB, true},
      {"Bayer RGGB 16-bit", Wide(Mosaic(colour.image)), Wide(Mosaic(colour.laser_off)), BayerPattern::kRGGB, true},
  };
}

// One row of the table: a format with or without its laser-off frame.
void Row(const Sensor& sensor, const Format& f, bool with_off, const gapflush::GapFlushOptions& options, int repeats) {
  const gapflush::GapFlushGauge gauge(sensor, options);
  const stripe::StripeExtractor extractor(options.stripes, &sensor);
  const cv::Mat background = with_off ? f.background : cv::Mat();
  const LaserColour colour = options.stripes.laser_colour.value_or(LaserColour::kAuto);
  cv::Mat copy;
  const double floor = bench::MedianMs([&] { f.image.copyTo(copy); }, repeats);
  const double signal = bench::MedianMs([&] { bench::KeepAlive(stripe::PrepareLaserSignal(f.image, background, colour, f.bayer, false)); }, repeats);
  const double stripes = bench::MedianMs([&] { bench::KeepAlive(extractor.Extract(f.image, background)); }, repeats);
  gapflush::GapFlushResult result;
  const double whole = bench::MedianMs([&] { result = gauge.Measure(f.image, background); }, repeats);
  std::printf("%-20s %-9s | %8.2f | %8.2f | %8.2f %6.1f | %8.2f %6.1f | %9.4f %9.4f | %s\n", f.name.c_str(), with_off ? "yes" : "no",
              floor, signal, stripes, stripes / floor, whole, whole / floor, result.gap_mm, result.flush_mm, io::ToString(result.status));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 21;
  const std::string only = argc > 2 ? argv[2] : "";
  const Sensor sensor = BuiltinSensor("thesis");
  const sim::SimulationCase s1 = sim::BuildBuiltinScene("sample_pattern", sensor, {{"position", "S1"}, {"ambient", "0.3"}});
  sim::RenderOptions rendering;
  rendering.camera.speckle_contrast = 0.2;
  cv::setNumThreads(2);
  const sim::RenderedFrame mono = sim::Renderer(sensor, s1.views[0].scene, rendering).Render(7, true);
  rendering.camera.colour = true;
  const sim::RenderedFrame colour = sim::Renderer(sensor, s1.views[0].scene, rendering).Render(7, true);
  cv::setNumThreads(1);

  std::printf("== Stripe extraction and gap & flush per input format, 2590×1942, one thread, median of %d\n", repeats);
  std::printf("  (truth: gap %.3f mm, flush %.3f mm; colour frames with the laser's colour known to be red)\n",
              static_cast<double>(s1.truth["gap_mm"]), static_cast<double>(s1.truth["flush_mm"]));
  std::printf("%-20s %-9s | %8s | %8s | %8s %6s | %8s %6s | %9s %9s | %s\n", "format", "laser-off", "copy ms", "signal", "stripes", "×copy",
              "gap&fl.", "×copy", "gap mm", "flush mm", "status");
  const std::vector<Format> formats = Formats(mono, colour);
  for (const Format& f : formats) {
    if (f.name.find(only) == std::string::npos) continue;
    for (bool with_off : {false, true}) {
      gapflush::GapFlushOptions options;
      options.stripes.bayer = f.bayer;
      options.stripes.laser_colour = f.colour ? LaserColour::kRed : LaserColour::kWhite;
      Row(sensor, f, with_off, options, repeats);
    }
  }
  std::printf("colour frames whose laser colour is not given (found per frame):\n");
  for (const Format& f : formats) {
    if (!f.colour || f.name.find(only) == std::string::npos) continue;
    gapflush::GapFlushOptions options;
    options.stripes.bayer = f.bayer;
    Row(sensor, f, false, options, repeats);
  }
  return 0;
}
