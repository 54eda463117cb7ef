// monosl stripes — laser stripe extraction on one image.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "frame_stream.h"
#include "monosl/core/image_file.h"
#include "monosl/io/overlay.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"
#include "monosl/stripe/exposure_fusion.h"
#include "monosl/stripe/extractor.h"

namespace monosl::cli {
namespace {

struct StripesOptions {
  std::vector<std::string> images;
  std::string sensor;
  std::string background;
  std::string short_exposure, short_background;  // a short exposure of the same view, fused with the image
  double exposure_ratio = 0;                      // the image's exposure time over the short one's
  std::string overlay;
  std::string estimator = "steger";
  std::string laser_colour = "auto";
  std::string bayer;
  std::string direction;
  int polynomial = 0;
  bool json = false;
  int threads = 0;
};

std::string Summary(const stripe::StripeResult& r) {
  char text[160];
  std::snprintf(text, sizeof text, "%zu stripe piece(s), %s the image, status %s (%.1f ms)", r.pieces.size(), ToString(r.direction),
                io::ToString(r.status), r.milliseconds);
  return text;
}

// The image (and its laser-off frame) fused with the short exposure (and
// its own), when one is given.
void FuseWithShortExposure(const StripesOptions& o, cv::Mat* image, cv::Mat* background) {
  if (o.short_exposure.empty()) {
    if (o.exposure_ratio != 0 || !o.short_background.empty()) {
      throw Error("--exposure-ratio and --short-background go with --short, the short exposure of the same view");
    }
    return;
  }
  if (o.exposure_ratio == 0) throw Error("--short needs --exposure-ratio: the image's exposure time over the short one's, above 1");
  if (o.background.empty() != o.short_background.empty()) {
    throw Error("with --short, give a laser-off frame for both exposures (--background and --short-background) or for neither");
  }
  *image = stripe::FuseExposures(ReadImage(o.short_exposure), *image, o.exposure_ratio);
  if (!background->empty()) *background = stripe::FuseExposures(ReadImage(o.short_background), *background, o.exposure_ratio);
}

void Run(const StripesOptions& o) {
  std::vector<std::string> inputs = o.images;
  if (!o.background.empty()) inputs.push_back(o.background);
  if (!o.short_exposure.empty()) inputs.push_back(o.short_exposure);
  if (!o.short_background.empty()) inputs.push_back(o.short_background);
  if (!o.overlay.empty()) RequireOutputPath(o.overlay, inputs, "--overlay");
  std::optional<Sensor> sensor;
  if (!o.sensor.empty()) sensor = LoadSensorArgument(o.sensor);
  stripe::StripeOptions options;
  options.estimator = stripe::EstimatorFromString(o.estimator);
  if (o.laser_colour != "auto") options.laser_colour = LaserColourFromString(o.laser_colour);
  if (!o.bayer.empty()) options.bayer = BayerPatternFromString(o.bayer);
  options.polynomial_degree = o.polynomial;
  if (!o.direction.empty()) options.direction = StripeDirectionFromString(o.direction);
  const stripe::StripeExtractor extractor(options, sensor ? &*sensor : nullptr);
  if (IsStream(o.images, o.images.size() > 1)) {
    if (!o.overlay.empty()) throw Error("--overlay is for one image; leave it out when measuring several");
    if (!o.short_exposure.empty()) throw Error("--short is for one image; leave it out when measuring several");
    const std::vector<std::string> backgrounds = o.background.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.background};
    MeasureStream({o.images, backgrounds, o.threads, o.json, {}, 0, 0}, [&](const StreamFrame& frame) {
      const stripe::StripeResult r = extractor.Extract(frame.image, frame.background);
      return StreamResult{io::StripesToJson(r), Summary(r), {}, {}};
    });
    return;
  }
  cv::Mat image = ReadImage(o.images[0]);
  cv::Mat background = o.background.empty() ? cv::Mat() : ReadImage(o.background);
  FuseWithShortExposure(o, &image, &background);
  const stripe::StripeResult result = extractor.Extract(image, background);
  if (!o.overlay.empty()) {
    cv::Mat canvas = io::OverlayCanvas(image);
    io::DrawStripes(&canvas, result);
    WriteImage(o.overlay, canvas);
  }
  if (o.json) {
    PrintJson(io::StripesToJson(result));
    return;
  }
  std::printf("%s: %s\n", o.images[0].c_str(), Summary(result).c_str());
  if (!result.reason.empty()) std::printf("  %s\n", result.reason.c_str());
  for (const stripe::StripePiece& p : result.pieces) {
    std::printf("  plane %-2s  %5zu points  ends (%.2f, %.2f) – (%.2f, %.2f)  confidence %.2f\n",
                p.plane >= 0 ? std::to_string(p.plane).c_str() : "?", p.points.size(), p.ends[0].x(), p.ends[0].y(),
                p.ends[1].x(), p.ends[1].y(), p.confidence);
  }
}

}  // namespace

void AddStripesCommand(CLI::App& app) {
  auto o = std::make_shared<StripesOptions>();
  CLI::App* command = app.add_subcommand("stripes", "Find the laser stripes in an image: sub-pixel centres, ends, laser line");
  command->add_option("images", o->images, "image(s) (PNG, TIFF …), 8 or 16 bit, mono or colour, each measured on its own; or a video")
      ->required();
  command->add_option("--sensor", o->sensor, "sensor.yaml or a built-in sensor: gives the stripe direction and the laser line of each piece");
  command->add_option("--background", o->background, "laser-off image to subtract (from every frame)");
  command->add_option("--short", o->short_exposure,
                      "a shorter exposure of the same view: each pixel from the image where it does not clip, else from this one");
  command->add_option("--short-background", o->short_background, "the short exposure's laser-off image (with --background)");
  command->add_option("--exposure-ratio", o->exposure_ratio, "the image's exposure time over the short exposure's, above 1");
  AddThreadsOption(command, &o->threads);
  command->add_option("--overlay", o->overlay, "write a PNG with the stripes drawn on the image");
  command->add_option("--estimator", o->estimator, "centre estimator: steger, com (centre of mass) or gauss3")->capture_default_str();
  command->add_option("--laser-colour,--channel", o->laser_colour,
                      "the laser's colour in colour and Bayer frames: auto, red, green, blue or white")->capture_default_str();
  command->add_option("--bayer", o->bayer, "the frame is raw with this colour filter layout: RGGB, GRBG, GBRG or BGGR");
  command->add_option("--direction", o->direction, "across or down (default: from the sensor, else detected)");
  command->add_option("--polynomial", o->polynomial, "smooth each piece by a polynomial of this degree (0 = off)")->capture_default_str();
  command->add_flag("--json", o->json, "print one JSON object");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
