#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace monosl::testing {

// A second image model for circles and tracking, independent of the
// simulator's flat scenes (sim/flat_image): round objects composited onto
// real photographs by a renderer of its own. Shaded balls lit from a random
// direction with a highlight, flat discs with printed texture, slanted discs
// (ellipses), coloured rectangles and bars as clutter, occluders over part
// of a rim, motion blur, dimming and colour casts of the light, noise and
// JPEG compression.

// The JPEG photographs in a folder, sorted by name; empty when there are none.
std::vector<std::string> PhotoFiles(const std::string& folder);
// Debian's opencv-doc sample photographs (/usr/share/doc/opencv-doc/examples/data).
std::string OpenCvSamplePhotoFolder();

struct CompositeStillOptions {
  cv::Size size{640, 480};
  int round_objects = 8;                       // shaded balls and flat discs, each to be found
  std::pair<double, double> radius_px{8, 60};  // their radius range
  double ball_share = 0.5;                     // share of the round objects that are shaded balls
  int ellipses = 3;                            // slanted discs, which are not circles
  std::pair<double, double> ellipse_ratio{0.5, 0.85};
  int rectangles = 12, bars = 5;               // clutter behind the objects; some of it touches their rims
  double occluded = 0.35;                      // share of the round objects partly covered by a rectangle or bar in front
  double max_cover = 0.3;                      // … over at most this share of the rim
  double dimmed = 0.3, cast = 0.3;             // shares of the images dimmed (down to 35 %) and under a colour cast
  double shaken = 0.25;                        // share with camera motion blur (3–7 px)
  double compressed = 0.5;                     // share passed through JPEG (quality 60–95)
};

// An image and its truth in the form of the simulator's `circles` scene:
// "circles" (x, y, r, visible: the share of the rim in view, expected) and
// "ellipses" (x, y, a, b, angle_deg).
struct CompositeImage {
  cv::Mat image;  // 8-bit BGR
  nlohmann::json truth;
};

// A still image on `photo` (any size; cropped and scaled to fill). The same
// photo, options and seed give the same image.
CompositeImage ComposeStill(const cv::Mat& photo, const CompositeStillOptions& options, uint64_t seed);

struct CompositeSequenceOptions {
  cv::Size size{640, 480};
  int frames = 150;
  std::pair<double, double> radius_px{20, 28};  // the target's radius is drawn from this range
  double top_speed_px = 6.0;                    // the target's fastest step per frame
  int occlusions = 4;                           // full occlusions by a grey board sweeping across the target …
  std::pair<int, int> occlusion_frames{6, 12};  // … each lasting this many frames
  bool dimming = false;                         // the light dims to 35 % under a blue cast for 50 frames
  bool slant = false;                           // the target is a flat disc turning away: axis ratio 1 → 0.55 → 1
  int lookalikes = 0;                           // balls of the target's colour family and size crossing its path
  bool takeover = false;                        // a lookalike passes through where the target is hidden, during an occlusion
  int distractors = 5;                          // still balls and discs of other colours
  int rectangles = 10, bars = 4;                // still clutter
  double shutter = 0.5;                         // share of a frame the shutter is open (motion blur of moving objects)
};

// Frames and their truth in the form of the simulator's `ball_sequence`:
// "frames" (x, y, r: the target's major half-axis, axis_ratio, angle_deg,
// visible, illumination, occluded, lookalikes: [{x, y, r}]), "distractors"
// ([{x, y, r}], still), "target_colour_bgr", "occlusions" ([[first, last]]:
// the frames with the target wholly hidden).
struct CompositeSequence {
  std::vector<cv::Mat> frames;  // 8-bit BGR
  nlohmann::json truth;
};

CompositeSequence ComposeSequence(const cv::Mat& photo, const CompositeSequenceOptions& options, uint64_t seed);

}  // namespace monosl::testing
