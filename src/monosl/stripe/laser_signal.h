#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/core/bayer.h"
#include "monosl/core/laser_colour.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::stripe {

// The single-channel 8- or 16-bit image the extractor works on: the laser's
// light, made in one pass over the frame.
//   mono frames         as they are (minus the laser-off frame, thesis 2.3.2, on a pedestal:
//                       the difference's noise is kept whole, never cut off at 0)
//   colour frames       with a laser-off frame: the laser's channel minus its laser-off value, on a pedestal;
//                       without: its chromatic contrast, the laser's channel minus the brighter
//                       of the other two, which removes white and grey room light
//   Bayer (raw) frames  the same from the laser colour's own sites, one value per 2×2 cell
// Stripes that run down the image are transposed, so the work is always per
// column of the work image.
struct LaserSignal {
  cv::Mat signal;                  // CV_8UC1 or CV_16UC1, work pixels
  bool transposed = false;
  int scale = 1;                   // image pixels per work pixel (2 for Bayer frames)
  Eigen::Vector2d site{0, 0};      // image position of the first cell's sample (Bayer)
  int max_value = 255;             // saturation level of the input
  LaserColour colour = LaserColour::kWhite;  // the light that was taken
  bool clipped = false;            // a difference clipped at 0: a colour's excess over the others, or the
                                   // frame minus a model of it (BackgroundKind::kModel)

  // Image pixel of a work-image position (column, row of the work image).
  Eigen::Vector2d ToImage(double work_x, double work_y) const;
  // Image pixels per work pixel, for lengths.
  double PixelsPerWorkPixel() const { return scale; }
};

// Throws monosl::Error for empty images, unsupported types, a background
// that does not match the image, and a Bayer layout on a colour frame.
// `colour` kAuto picks, for colour and Bayer frames, the colour whose light
// stands out most from the other two colours'; on a frame whose channels hold
// the same light it takes white.
LaserSignal PrepareLaserSignal(const cv::Mat& image, const cv::Mat& background, LaserColour colour, BayerPattern bayer,
                               bool transpose, BackgroundKind kind = BackgroundKind::kLaserOffFrame);

// "W×H, C channel(s), 8-bit": a frame's shape, for messages.
std::string DescribeFrame(const cv::Mat& m);

// The colours a frame's laser may be, the likeliest first (white for mono
// frames): the colours whose light stands out; PrepareLaserSignal's kAuto
// takes the first. Expects a frame PrepareLaserSignal accepts.
std::vector<LaserColour> LaserColourCandidates(const cv::Mat& image, const cv::Mat& background, BayerPattern bayer,
                                               BackgroundKind kind = BackgroundKind::kLaserOffFrame);

}  // namespace monosl::stripe
