#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/circles/ccda.h"
#include "monosl/track/hue_histogram.h"
#include "monosl/track/rim_ellipse.h"

namespace monosl::track {

// The thesis's two modes (3.3.1): detection over the whole frame until the
// target is found (DTS), then tracking in a window about it (TKS).
enum class Mode { kDetect, kTrack };
const char* ToString(Mode mode);

struct TrackerOptions {
  HueOptions hue;
  bool use_colour = true;      // the colour cue: hue back-projection, mean shift, and the hue model's likeness (eq. 3-1 … 3-6, 3-20)
  bool use_shape = true;       // the shape cue: the ellipse of the target's rim (without colour: CCDA's circles)
  double low_threshold = 0.5;  // T_l: the models are updated only while ρ lies in [T_l, T_h] (thesis 3.2.3) …
  double high_threshold = 0.85;  // T_h
  // Hue likeness (ρ over the hues alone) below which a region is not the
  // target: a lookalike 10–20° off in hue scores about 0.5–0.7 against the
  // model, the target itself about 0.9 or more, dimmed, cast or partly hidden.
  double min_colour_likeness = 0.78;
  double min_rim_support = 0.35;  // share of the rim with an edge on the target's ellipse for the shape to agree
  double min_axis_ratio = 0.4;    // a flatter outline is not the round target seen at a slant
  int update_period = 30;      // frames between model checks (thesis: 30)
  double update_rate = 0.3;    // how far an update moves the model towards the current view
  double search_scale = 2.0;   // the search region is this many target radii about the prediction, each way
  double focal_px = 0.0;       // for the pan/tilt correction; 0 = a 60° horizontal field of view
  // The circle detector for the automatic start (the frame's best circle)
  // and for the whole-frame search without colour.
  circles::CircleOptions detector = TrackingDetector();
  void Check() const;          // throws monosl::Error naming the field

  static circles::CircleOptions TrackingDetector() {
    circles::CircleOptions o;
    o.min_score = 0.3;
    o.min_arc_share = 0.2;
    return o;
  }
};

// One frame's result.
struct TrackState {
  int frame = 0;                 // 0, 1, … in the order of the Update calls
  Mode mode = Mode::kDetect;     // the mode this frame was processed in
  bool found = false;            // the target's position is known this frame
  bool lost = false;             // tracking gave up this frame; detection follows
  std::string reason;            // why the target is not found (empty when it is)
  Eigen::Vector2d centre{0, 0};  // px
  double radius = 0.0;           // px: the outline's major half-axis, the round object's radius
  double axis_ratio = 1.0;       // minor over major half-axis of the outline (1: seen square-on; cos of the slant)
  double angle_deg = 0.0;        // direction of the major axis, from image x towards y
  cv::Rect window;               // where the target is looked for next
  double rho_colour = 0.0;       // the hue model's likeness to the target's region (eq. 3-20 over the hues)
  double rho_shape = 0.0;        // share of the rim with an edge on the outline
  bool colour_valid = false, shape_valid = false;
  Eigen::Vector2d colour_centre{0, 0}, shape_centre{0, 0};
  double pan_deg = 0.0, tilt_deg = 0.0;  // camera turn that would centre the target (+ right, + down)
};

// Circular object tracking by colour and shape (thesis 3.2). Per frame a
// colour estimate (mean shift of the hue back-projection about the
// prediction) and a shape estimate (the ellipse of the rim about the colour
// estimate), each checked against its model: the region's hues against the
// hue model (ρ, eq. 3-20, over the coloured pixels), the rim's support and
// size against the target's. The target is reported only where both agree;
// the position is the rim's centre. The thesis fuses the two centres by
// their ρ (eq. 3-21, 3-22); the colour centroid is pulled by shading and by
// a partial occlusion, the rim's centre is not, so it is taken instead. When
// the cues no longer agree — the target hidden, a lookalike in its place,
// a shape of another colour — the frame says `lost` and the next frames
// search the whole frame for a region of the target's colour whose rim
// is the target's. Colours are compared after undoing the change of the
// light since the model was learnt (each channel scaled back to the first
// frame's mean: a dimming and a colour cast of the light cancel).
class CircleTracker {
 public:
  explicit CircleTracker(TrackerOptions options = {});  // throws monosl::Error for bad options
  // Learns the models from a circle in a frame; the next Update tracks it.
  void Initialise(const cv::Mat& frame, const circles::Circle& target);
  // Processes the next frame (8-bit BGR). Before Initialise, the frame's
  // best circle becomes the target. Throws monosl::Error for a frame that
  // is not 8-bit colour or changes size.
  TrackState Update(const cv::Mat& frame);
  bool initialised() const { return initialised_; }
  const TrackerOptions& options() const { return options_; }

 private:
  // Throws monosl::Error for a frame that is not 8-bit colour or too small to show a circle.
  void CheckFrame(const cv::Mat& frame) const;
  struct Look;  // one look at a candidate region: its rim, colour and verdict
  Look LookAt(const cv::Mat& frame, const cv::Rect& region, const Eigen::Vector2d& start, const Ellipse& expected) const;
  TrackState Track(const cv::Mat& frame);
  TrackState Detect(const cv::Mat& frame);
  TrackState Report(const Look& look, Mode mode);
  TrackState Lose(Mode mode, const std::string& reason);
  void UpdateModels(const cv::Mat& frame, const Look& look);
  void Finish(TrackState* state, const cv::Size& size) const;

  TrackerOptions options_;
  circles::CircleDetector detector_;
  bool initialised_ = false;
  int frame_ = 0, frames_since_check_ = 0, frames_colour_only_ = 0;
  Mode mode_ = Mode::kDetect;
  cv::Size size_;
  cv::Scalar reference_mean_;       // the first frame's mean colour
  cv::Vec3f gains_{1, 1, 1};        // this frame's channels scaled back to it
  HueHistogram colour_model_;
  double radius_ = 0.0;             // the target's radius (major half-axis) as last seen
  Ellipse outline_;                 // where and how it was last seen
  Eigen::Vector2d velocity_{0, 0};  // px a frame
};

}  // namespace monosl::track
