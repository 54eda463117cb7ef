#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "monosl/circles/ccda.h"
#include "monosl/track/hue_histogram.h"

namespace monosl::track {

// The thesis's two modes (3.3.1): detection over the whole frame until the
// target is found (DTS), then tracking in a window about it (TKS).
enum class Mode { kDetect, kTrack };
const char* ToString(Mode mode);

struct TrackerOptions {
  HueOptions hue;
  bool use_colour = true;      // the colour estimate (hue back-projection and moments, eq. 3-1 … 3-6)
  bool use_shape = true;       // the shape estimate (CCDA in the search window)
  double low_threshold = 0.5;  // T_l: below it in every feature space the target is lost
  double high_threshold = 0.85;  // T_h: a model whose ρ lies in [T_l, T_h] is updated
  int update_period = 30;      // frames between model checks (thesis: 30)
  double update_rate = 0.3;    // how far an update moves the model towards the current view
  double search_scale = 2.0;   // the search region is this many times the target window
  int sectors = 16;            // bins of the shape model: rim support around the circle
  double focal_px = 0.0;       // for the pan/tilt correction; 0 = a 60° horizontal field of view
  // The circle detector; in the window about a known target a weaker rim
  // is still evidence, so the tracker accepts less of it than a detector would.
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
  Eigen::Vector2d centre{0, 0};  // px
  double radius = 0.0;           // px
  cv::Rect window;               // the adaptive window for the next frame
  double rho_colour = 0.0, rho_shape = 0.0;  // Bhattacharyya coefficients of the two estimates (eq. 3-20)
  bool colour_valid = false, shape_valid = false;
  Eigen::Vector2d colour_centre{0, 0}, shape_centre{0, 0};
  double pan_deg = 0.0, tilt_deg = 0.0;  // camera turn that would centre the target (+ right, + down)
};

// Circular object tracking by fusing colour and shape (thesis 3.2): per
// frame a colour estimate (mean shift of the hue back-projection in the
// window) and a shape estimate (the CCDA circle in the search region that
// best fits the target's size and place), each scored by a Bhattacharyya
// coefficient against its model, fused by eq. 3-21, 3-22.
//
// The thesis leaves the shape feature space's statistics open; here it is
// the target's rim support over `sectors` stretches of its circle (how
// much of the rim shows an edge, and where), times how well the radius
// agrees with the model's; so a whole, sharp circle of the target's size
// scores 1 and an ellipse or a hidden rim scores low.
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
  struct ShapeModel {
    std::vector<double> sectors;  // sums to 1
    double radius = 0.0;
  };
  struct Estimate {
    bool valid = false;
    Eigen::Vector2d centre{0, 0};
    double radius = 0.0, rho = 0.0;
    cv::Rect window;
  };
  // Throws monosl::Error for a frame that is not 8-bit colour or too small to show a circle.
  void CheckFrame(const cv::Mat& frame) const;
  Estimate ColourEstimate(const cv::Mat& frame, const cv::Rect& search, const cv::Mat& hsv) const;
  Estimate ShapeEstimate(const cv::Mat& frame, const cv::Rect& search, const Eigen::Vector2d& predicted) const;
  double ColourRho(const cv::Mat& frame, const Eigen::Vector2d& centre, double radius, HueHistogram* histogram = nullptr) const;
  double ShapeRho(const cv::Mat& frame, const circles::Circle& circle, std::vector<double>* sectors = nullptr) const;
  struct Candidate {
    bool found = false;
    circles::Circle circle;
    double rho_colour = 0.0, rho_shape = 0.0;
  };
  // The circle in the whole frame that matches the target's models best.
  Candidate FindTarget(const cv::Mat& frame, bool allow_shape_only) const;
  TrackState Acquire(const Candidate& target, Mode mode);
  TrackState Track(const cv::Mat& frame);
  void UpdateModels(const cv::Mat& frame, const Estimate& colour, const Estimate& shape, const TrackState& state);
  TrackState Detect(const cv::Mat& frame);
  void Finish(TrackState* state, const cv::Size& size) const;

  TrackerOptions options_;
  circles::CircleDetector detector_;
  bool initialised_ = false;
  int frame_ = 0, frames_since_check_ = 0, frames_lost_ = 0, frames_without_shape_ = 0;
  Mode mode_ = Mode::kDetect;
  cv::Size size_;
  cv::Vec3f gains_{1, 1, 1};  // this frame's grey-world colour balance
  HueHistogram colour_model_;
  ShapeModel shape_model_;
  Eigen::Vector2d centre_{0, 0}, velocity_{0, 0};
  double radius_ = 0.0;
  cv::Rect window_;
};

}  // namespace monosl::track
