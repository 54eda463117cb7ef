#include "monosl/track/tracker.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"

namespace monosl::track {
namespace {

constexpr int kMeanShiftIterations = 10;
constexpr double kMinFill = 0.3;            // share of the outline's area of the target's colour for colour to agree
constexpr double kLikely = 128;             // back-projection level (of 255) that counts as the target's colour
constexpr double kCueAgreement = 0.6;       // colour and rim centres this many radii apart disagree
constexpr double kRadiusRange = 1.35;       // the rim's radius within this factor of the target's, either way
constexpr int kColourOnlyFrames = 8;        // frames the colour alone may carry the target while its rim is hidden
constexpr double kColourOnlyMass = 0.25;    // … when at least this share of the target's area shows its colour
constexpr double kMinBlobArea = 0.1, kMaxBlobArea = 2.2;  // candidate regions' areas, as shares of the target's
constexpr int kMaxCandidates = 12;          // regions looked at per whole-frame search
constexpr double kRadiusRate = 0.2;         // how fast the radius follows the rim
constexpr double kReacquireRimSupport = 0.65;  // share of the rim on the outline to take the target up again
constexpr double kLearnNowMargin = 0.1;     // a likeness this close to the floor updates the colour model at once

cv::Rect Around(const Eigen::Vector2d& centre, double width, double height) {
  return cv::Rect(static_cast<int>(std::lround(centre.x() - 0.5 * width)), static_cast<int>(std::lround(centre.y() - 0.5 * height)),
                  std::max(1, static_cast<int>(std::lround(width))), std::max(1, static_cast<int>(std::lround(height))));
}

// The mean colour of a frame (every fourth pixel of every fourth row is plenty).
cv::Scalar MeanColour(const cv::Mat& bgr) {
  cv::Mat sample;
  cv::resize(bgr, sample, cv::Size(std::max(1, bgr.cols / 4), std::max(1, bgr.rows / 4)), 0, 0, cv::INTER_NEAREST);
  return cv::mean(sample);
}

// Per-channel gains that bring this frame's mean colour back to the first
// frame's: a dimming or a colour cast of the light multiplies every pixel's
// channels alike, and so cancels. A dimming to 35 % under a blue cast takes
// the red channel down to a sixth; all three must be undone alike, or the
// hue moves.
constexpr double kMaxGain = 12.0;
cv::Vec3f LightGains(const cv::Mat& bgr, const cv::Scalar& reference) {
  const cv::Scalar mean = MeanColour(bgr);
  cv::Vec3f gains;
  for (int c = 0; c < 3; ++c) gains[c] = static_cast<float>(mean[c] > 1.0 ? std::clamp(reference[c] / mean[c], 1 / kMaxGain, kMaxGain) : 1.0);
  return gains;
}

// HSV of a region after the light's gains.
cv::Mat BalancedHsv(const cv::Mat& bgr, const cv::Vec3f& gains) {
  cv::Mat hsv;
  if (gains == cv::Vec3f(1, 1, 1)) {
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    return hsv;
  }
  cv::Mat balanced;
  cv::multiply(bgr, cv::Scalar(gains[0], gains[1], gains[2]), balanced);
  cv::cvtColor(balanced, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

cv::Mat OutlineMask(const cv::Size& size, const Ellipse& e, double scale) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  cv::ellipse(mask, cv::Point(static_cast<int>(std::lround(e.centre.x())), static_cast<int>(std::lround(e.centre.y()))),
              cv::Size(std::max(1, static_cast<int>(scale * e.major)), std::max(1, static_cast<int>(scale * e.minor))), e.angle * kDegPerRad, 0,
              360, cv::Scalar(255), cv::FILLED);
  return mask;
}

}  // namespace

// One look at a candidate region of a frame (coordinates of the frame).
struct CircleTracker::Look {
  cv::Rect region;
  bool colour_valid = false;  // a blob of the target's colour was found
  Eigen::Vector2d colour_centre{0, 0};
  double colour_mass = 0;     // its area of full likelihood (px)
  RimFit rim;                 // the rim about it
  double likeness = 0, fill = 0;  // the hue model's likeness and the share of the target's colour over the outline (or the blob)
  bool colour_ok = false, shape_ok = false;
  std::string disagreement;   // why it is not the target
};

const char* ToString(Mode mode) { return mode == Mode::kTrack ? "track" : "detect"; }

void TrackerOptions::Check() const {
  const OptionCheck check("tracker options");
  check.Rule(use_colour || use_shape, "use_colour, use_shape", "true for at least one of them");
  check.Rule(low_threshold > 0 && low_threshold < high_threshold, "low_threshold", low_threshold, "in (0, high_threshold)");
  check.Rule(high_threshold > low_threshold && high_threshold <= 1, "high_threshold", high_threshold, "in (low_threshold, 1]");
  check.Range("min_colour_likeness", min_colour_likeness, 0, 1);
  check.Range("min_rim_support", min_rim_support, 0, 1);
  check.Range("min_axis_ratio", min_axis_ratio, 0.1, 1);
  check.Range("update_period", update_period, 1, 1e6, "frames");
  check.Rule(update_rate > 0 && update_rate <= 1, "update_rate", update_rate, "in (0, 1]");
  check.Range("search_scale", search_scale, 1.2, 10);
  check.Rule(focal_px >= 0 && std::isfinite(focal_px), "focal_px", focal_px, "≥ 0 (0: no distance)");
  hue.Check();
  detector.Check();
}

CircleTracker::CircleTracker(TrackerOptions options) : options_(options), detector_(options.detector) { options_.Check(); }

void CircleTracker::CheckFrame(const cv::Mat& frame) const {
  if (frame.empty() || frame.type() != CV_8UC3) throw Error("tracker: frames must be 8-bit colour (BGR) images");
  const int least = 2 * static_cast<int>(std::ceil(options_.detector.min_radius_px)) + 1;
  if (frame.cols < least || frame.rows < least) {
    throw Error("tracker: a " + std::to_string(frame.cols) + "×" + std::to_string(frame.rows) + " frame cannot show a circle of the " +
                "smallest radius looked for (" + FormatNumber(options_.detector.min_radius_px) + " px): frames must be at least " +
                std::to_string(least) + "×" + std::to_string(least) + " px");
  }
}

void CircleTracker::Initialise(const cv::Mat& frame, const circles::Circle& target) {
  CheckFrame(frame);
  if (!(target.radius >= 2)) throw Error("tracker: the initial circle needs a radius of at least 2 px");
  // A circle is seen whole or in part only while its radius is below the frame's half diagonal.
  const double largest = 0.5 * std::hypot(frame.cols, frame.rows);
  if (!(target.radius <= largest)) {
    throw Error("tracker: the initial circle's radius " + FormatNumber(target.radius) + " px does not fit the " + std::to_string(frame.cols) +
                "×" + std::to_string(frame.rows) + " frame (at most " + FormatNumber(std::floor(largest)) + " px)");
  }
  if (!(target.centre.x() >= 0 && target.centre.y() >= 0 && target.centre.x() <= frame.cols - 1 && target.centre.y() <= frame.rows - 1)) {
    throw Error("tracker: the initial circle's centre lies outside the " + std::to_string(frame.cols) + "×" + std::to_string(frame.rows) +
                " frame");
  }
  size_ = frame.size();
  reference_mean_ = MeanColour(frame);
  gains_ = cv::Vec3f(1, 1, 1);
  outline_ = Ellipse::Circle(target.centre, target.radius);
  if (options_.use_colour) {
    const cv::Rect box = Around(target.centre, 2 * target.radius + 2, 2 * target.radius + 2) & cv::Rect(0, 0, frame.cols, frame.rows);
    Ellipse local = outline_;
    local.centre -= Eigen::Vector2d(box.x, box.y);
    const HueHistogram colour = HueHistogram::FromHsv(BalancedHsv(frame(box), gains_), OutlineMask(box.size(), local, 0.9), options_.hue);
    if (colour.empty() || colour.colourless() > 0.95) {
      throw Error("tracker: the initial circle holds no coloured pixels (saturation and value above their floors) to learn a colour from");
    }
    colour_model_ = colour;
  }
  radius_ = target.radius;
  velocity_ = Eigen::Vector2d::Zero();
  mode_ = Mode::kTrack;
  frames_since_check_ = frames_colour_only_ = 0;
  initialised_ = true;
}

CircleTracker::Look CircleTracker::LookAt(const cv::Mat& frame, const cv::Rect& region, const Eigen::Vector2d& start,
                                          const Ellipse& expected) const {
  Look look;
  look.region = region;
  const cv::Mat roi = frame(region);
  const Eigen::Vector2d origin(region.x, region.y);
  const cv::Mat hsv = BalancedHsv(roi, gains_);
  cv::Mat likelihood;
  if (options_.use_colour) {
    likelihood = colour_model_.BackProject(hsv, options_.hue);
    cv::blur(likelihood, likelihood, cv::Size(3, 3));
    // Mean shift of a window the target's size to the back-projection's centroid (eq. 3-1 … 3-4).
    const cv::Rect bounds(0, 0, likelihood.cols, likelihood.rows);
    cv::Rect w = Around(start - origin, 2 * radius_, 2 * radius_) & bounds;
    double m00 = 0, xc = 0, yc = 0;
    for (int it = 0; it < kMeanShiftIterations && w.area() > 0; ++it) {
      const cv::Moments m = cv::moments(likelihood(w), false);
      if (m.m00 <= 0) break;
      m00 = m.m00;
      xc = w.x + m.m10 / m.m00;
      yc = w.y + m.m01 / m.m00;
      const cv::Rect moved = Around(Eigen::Vector2d(xc, yc), 2 * radius_, 2 * radius_) & bounds;
      const bool settled = std::abs(moved.x - w.x) <= 1 && std::abs(moved.y - w.y) <= 1;
      w = moved;
      if (settled) break;
    }
    look.colour_mass = m00 / 255.0;
    look.colour_valid = look.colour_mass >= 0.05 * M_PI * radius_ * radius_;
    look.colour_centre = Eigen::Vector2d(xc, yc) + origin;
  }
  if (options_.use_shape) {
    cv::Mat smooth;
    cv::GaussianBlur(roi, smooth, cv::Size(5, 5), 0.8);
    Ellipse local = expected;
    local.centre -= origin;
    auto fit_from = [&](const Eigen::Vector2d& from) {
      RimFit fit = FitRim(smooth, likelihood, from - origin, local);
      fit.ellipse.centre += origin;
      return fit;
    };
    look.rim = fit_from(look.colour_valid ? look.colour_centre : start);
    if (look.colour_valid && (!look.rim.ok || look.rim.support < options_.min_rim_support)) {
      const RimFit other = fit_from(start);
      if (other.ok && other.support > look.rim.support) look.rim = other;
    }
    const Ellipse& e = look.rim.ellipse;
    look.shape_ok = look.rim.ok && look.rim.support >= options_.min_rim_support && e.major <= kRadiusRange * radius_ &&
                    e.major >= radius_ / kRadiusRange && e.AxisRatio() >= options_.min_axis_ratio;
    if (!look.shape_ok) look.disagreement = look.rim.ok ? "the rim is not the target's (size, flatness or too little of it)" : "no rim";
  }
  if (options_.use_colour) {
    // The hues over the outline, or over the colour blob when there is no rim.
    Ellipse where = look.shape_ok ? look.rim.ellipse : Ellipse::Circle(look.colour_valid ? look.colour_centre : start, radius_);
    where.centre -= origin;
    const cv::Mat mask = OutlineMask(roi.size(), where, 0.9);
    const HueHistogram h = HueHistogram::FromHsv(hsv, mask, options_.hue);
    look.likeness = colour_model_.HueBhattacharyya(h);
    const int area = cv::countNonZero(mask);
    look.fill = area > 0 ? static_cast<double>(cv::countNonZero((likelihood >= kLikely) & mask)) / area : 0.0;
    look.colour_ok = look.colour_valid && look.likeness >= options_.min_colour_likeness && look.fill >= kMinFill;
    if (!look.colour_ok) look.disagreement = look.colour_valid ? "its colour is not the target's" : "none of the target's colour";
  }
  if (look.colour_ok && look.shape_ok && (look.colour_centre - look.rim.ellipse.centre).norm() > kCueAgreement * radius_) {
    look.shape_ok = false;
    look.disagreement = "colour and rim disagree";
  }
  return look;
}

TrackState CircleTracker::Report(const Look& look, Mode mode) {
  TrackState s;
  s.mode = mode;
  s.found = true;
  s.colour_valid = look.colour_valid;
  s.colour_centre = look.colour_centre;
  s.rho_colour = look.likeness;
  s.shape_valid = look.shape_ok;
  s.rho_shape = look.rim.ok ? look.rim.support : 0.0;
  Ellipse seen = outline_;
  if (look.shape_ok) {
    seen = look.rim.ellipse;
    s.shape_centre = seen.centre;
    radius_ = (1 - kRadiusRate) * radius_ + kRadiusRate * seen.major;
  } else {
    seen.centre = look.colour_centre;  // the colour alone, while the rim is hidden
  }
  velocity_ = mode == Mode::kTrack ? Eigen::Vector2d(0.7 * (seen.centre - outline_.centre) + 0.3 * velocity_) : Eigen::Vector2d::Zero();
  outline_ = seen;
  mode_ = Mode::kTrack;
  s.centre = seen.centre;
  s.radius = seen.major;
  s.axis_ratio = seen.AxisRatio();
  s.angle_deg = std::remainder(seen.angle * kDegPerRad, 180.0);
  s.window = Around(seen.centre + velocity_, 2 * (options_.search_scale * radius_ + velocity_.norm()),
                    2 * (options_.search_scale * radius_ + velocity_.norm()));
  return s;
}

TrackState CircleTracker::Lose(Mode mode, const std::string& reason) {
  TrackState s;
  s.mode = mode;
  s.lost = mode == Mode::kTrack;
  s.reason = reason;
  mode_ = Mode::kDetect;
  frames_colour_only_ = 0;
  return s;
}

// The models moved towards the current view (thesis 3.2.3) where its ρ lies
// in [T_l, T_h]: close enough to be the target, changed enough to learn.
// Only the inside of a verified outline is learnt, so the background cannot
// creep into the model.
void CircleTracker::UpdateModels(const cv::Mat& frame, const Look& look) {
  if (!options_.use_colour || !look.colour_ok || (options_.use_shape && !look.shape_ok)) return;
  if (look.likeness < options_.low_threshold || look.likeness > options_.high_threshold) return;
  // Without the shape cue, the target's circle about the colour's centre.
  Ellipse local = options_.use_shape ? look.rim.ellipse : Ellipse::Circle(look.colour_centre, radius_);
  local.centre -= Eigen::Vector2d(look.region.x, look.region.y);
  const cv::Mat roi = frame(look.region);
  const HueHistogram now = HueHistogram::FromHsv(BalancedHsv(roi, gains_), OutlineMask(roi.size(), local, 0.8), options_.hue);
  colour_model_.BlendTowards(now, options_.update_rate);
}

TrackState CircleTracker::Track(const cv::Mat& frame) {
  const Eigen::Vector2d predicted = outline_.centre + velocity_;
  const double half = options_.search_scale * radius_ + velocity_.norm() + 4;
  const cv::Rect region = Around(predicted, 2 * half, 2 * half) & cv::Rect(0, 0, frame.cols, frame.rows);
  if (region.width < 8 || region.height < 8) return Lose(Mode::kTrack, "the target left the frame");
  Ellipse expected = outline_;
  expected.centre = predicted;
  Look look = LookAt(frame, region, predicted, expected);
  // The target moves a fraction of its size a frame beyond its course.
  if (look.shape_ok && (look.rim.ellipse.centre - predicted).norm() > std::max(0.8 * radius_, 0.5 * radius_ + velocity_.norm())) {
    look.shape_ok = false;
    look.disagreement = "the rim jumped";
  }
  const bool both = options_.use_colour && options_.use_shape;
  // The models are checked every update_period frames (thesis 3.2.3), and
  // at once when the colour is close to no longer matching (a change of
  // light, a drifting hue): learnt now, it is not lost a frame later.
  auto check_models = [&] {
    if (++frames_since_check_ >= options_.update_period || look.likeness < options_.min_colour_likeness + kLearnNowMargin) {
      frames_since_check_ = 0;
      UpdateModels(frame, look);
    }
  };
  if (look.shape_ok && (look.colour_ok || !options_.use_colour)) {
    frames_colour_only_ = 0;
    check_models();
    return Report(look, Mode::kTrack);
  }
  // The rim hidden (an occluder sliding over it, motion blur), the colour
  // still there and the target's: the colour carries it for a few frames.
  const bool colour_carries = look.colour_ok && look.colour_mass >= kColourOnlyMass * M_PI * radius_ * radius_ &&
                              (look.colour_centre - predicted).norm() <= std::max(0.8 * radius_, 0.5 * radius_ + velocity_.norm());
  if (colour_carries && (!both || frames_colour_only_ < kColourOnlyFrames)) {
    ++frames_colour_only_;
    look.shape_ok = false;
    if (!options_.use_shape) check_models();  // colour is all there is
    return Report(look, Mode::kTrack);
  }
  return Lose(Mode::kTrack, look.disagreement.empty() ? "the target is not where it was going" : look.disagreement);
}

TrackState CircleTracker::Detect(const cv::Mat& frame) {
  const double area = M_PI * radius_ * radius_;
  std::vector<Eigen::Vector2d> starts;
  if (options_.use_colour) {
    // Regions of the target's colour of about its size, in a half-size copy.
    cv::Mat half;
    cv::pyrDown(frame, half);
    cv::Mat likely = colour_model_.BackProject(BalancedHsv(half, gains_), options_.hue) >= kLikely;
    cv::morphologyEx(likely, likely, cv::MORPH_OPEN, cv::Mat());
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(likely, labels, stats, centroids, 8, CV_32S);
    std::vector<std::pair<double, Eigen::Vector2d>> regions;
    for (int i = 1; i < n; ++i) {
      const double share = 4.0 * stats.at<int>(i, cv::CC_STAT_AREA) / area;
      if (share < kMinBlobArea || share > kMaxBlobArea) continue;
      regions.push_back({std::abs(std::log(share)), Eigen::Vector2d(2 * centroids.at<double>(i, 0) + 0.5, 2 * centroids.at<double>(i, 1) + 0.5)});
    }
    std::sort(regions.begin(), regions.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t i = 0; i < regions.size() && static_cast<int>(i) < kMaxCandidates; ++i) starts.push_back(regions[i].second);
  } else {
    // Without colour, the circles of about the target's size.
    for (const circles::Circle& c : detector_.Detect(frame)) {
      if (c.radius >= radius_ / kRadiusRange && c.radius <= kRadiusRange * radius_) starts.push_back(c.centre);
      if (static_cast<int>(starts.size()) >= kMaxCandidates) break;
    }
  }
  const Look* best = nullptr;
  std::vector<Look> looks;
  looks.reserve(starts.size());
  for (const Eigen::Vector2d& start : starts) {
    const double half = 1.6 * radius_ + 4;
    const cv::Rect region = Around(start, 2 * half, 2 * half) & cv::Rect(0, 0, frame.cols, frame.rows);
    if (region.width < 8 || region.height < 8) continue;
    looks.push_back(LookAt(frame, region, start, Ellipse::Circle(start, radius_)));
  }
  double best_merit = 0;
  for (const Look& look : looks) {
    // Taken up again only on firmer evidence than it is kept by: most of
    // its rim (a patch of the target's colour in the scene has a little rim).
    const bool rim_like_the_target = !options_.use_shape || (look.shape_ok && look.rim.support >= kReacquireRimSupport);
    const bool target = rim_like_the_target && (look.colour_ok || !options_.use_colour);
    const double merit = (options_.use_colour ? look.likeness : 0.0) + (options_.use_shape ? look.rim.support : 0.0);
    if (target && merit > best_merit) {
      best_merit = merit;
      best = &look;
    }
  }
  if (!best) return Lose(Mode::kDetect, "searching: no region of the target's colour with its rim");
  frames_since_check_ = 0;
  return Report(*best, Mode::kDetect);
}

void CircleTracker::Finish(TrackState* s, const cv::Size& size) const {
  const double f = options_.focal_px > 0 ? options_.focal_px : 0.5 * size.width / std::tan(30.0 * kRadPerDeg);
  if (s->found) {
    s->pan_deg = std::atan((s->centre.x() - 0.5 * (size.width - 1)) / f) * kDegPerRad;
    s->tilt_deg = std::atan((s->centre.y() - 0.5 * (size.height - 1)) / f) * kDegPerRad;
  }
}

TrackState CircleTracker::Update(const cv::Mat& frame) {
  CheckFrame(frame);
  if (initialised_ && frame.size() != size_) {
    throw Error("tracker: the frame size changed from " + std::to_string(size_.width) + "×" + std::to_string(size_.height) + " to " +
                std::to_string(frame.cols) + "×" + std::to_string(frame.rows));
  }
  TrackState s;
  if (!initialised_) {
    // No target given: the frame's best circle (highest score, then largest) becomes it.
    std::vector<circles::Circle> found = detector_.Detect(frame);
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return std::abs(a.score - b.score) > 0.05 ? a.score > b.score : a.radius > b.radius;
    });
    s.reason = "no coloured circle in the frame to start from";
    for (const circles::Circle& c : found) {
      try {
        Initialise(frame, c);
      } catch (const Error&) {
        continue;  // a grey circle has no colour to learn; try the next
      }
      s = TrackState();
      s.mode = Mode::kDetect;
      s.found = true;
      s.centre = c.centre;
      s.radius = c.radius;
      s.window = Around(c.centre, 2 * options_.search_scale * c.radius, 2 * options_.search_scale * c.radius);
      s.rho_colour = s.rho_shape = 1.0;
      break;
    }
  } else {
    gains_ = LightGains(frame, reference_mean_);
    s = mode_ == Mode::kTrack ? Track(frame) : Detect(frame);
  }
  s.frame = frame_++;
  Finish(&s, frame.size());
  return s;
}

}  // namespace monosl::track
