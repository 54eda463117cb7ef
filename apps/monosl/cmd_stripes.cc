// monosl stripes — laser stripe extraction on one image.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "monosl/core/image_file.h"
#include "monosl/io/overlay.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"
#include "monosl/stripe/extractor.h"

namespace monosl::cli {
namespace {

struct StripesOptions {
  std::string image;
  std::string sensor;
  std::string background;
  std::string overlay;
  std::string estimator = "steger";
  std::string laser_colour = "auto";
  std::string bayer;
  std::string direction;
  int polynomial = 0;
  bool json = false;
};

void Run(const StripesOptions& o) {
  std::optional<Sensor> sensor;
  if (!o.sensor.empty()) sensor = LoadSensorArgument(o.sensor);
  stripe::StripeOptions options;
  options.estimator = stripe::EstimatorFromString(o.estimator);
  if (o.laser_colour != "auto") options.laser_colour = LaserColourFromString(o.laser_colour);
  if (!o.bayer.empty()) options.bayer = BayerPatternFromString(o.bayer);
  options.polynomial_degree = o.polynomial;
  if (o.direction == "across") options.direction = StripeDirection::kAcross;
  else if (o.direction == "down") options.direction = StripeDirection::kDown;
  else if (!o.direction.empty()) throw Error("--direction must be across or down, got '" + o.direction + "'");
  const cv::Mat image = ReadImage(o.image);
  const cv::Mat background = o.background.empty() ? cv::Mat() : ReadImage(o.background);
  const stripe::StripeExtractor extractor(options, sensor ? &*sensor : nullptr);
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
  std::printf("%s: %zu stripe piece(s), %s the image, status %s (%.1f ms)\n", o.image.c_str(), result.pieces.size(),
              ToString(result.direction), io::ToString(result.status), result.milliseconds);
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
  command->add_option("image", o->image, "image (PNG, TIFF …), 8 or 16 bit, mono or colour")->required();
  command->add_option("--sensor", o->sensor, "sensor.yaml or a built-in sensor: gives the stripe direction and the laser line of each piece");
  command->add_option("--background", o->background, "laser-off image to subtract");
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
