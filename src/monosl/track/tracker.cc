#include "monosl/track/tracker.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>

#include "monosl/circles/radial_refinement.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"
#include "monosl/track/fusion.h"

namespace monosl::track {
namespace {

constexpr int kMeanShiftIterations = 10;
constexpr double kRadiusTolerance = 0.3;  // σ of the radius agreement, as a share of the model's radius
constexpr double kMinColourMass = 20.0;   // back-projection mass (in full-probability pixels) for a colour estimate
constexpr int kConfirmEvery = 10;        // frames between whole-frame searches while no circle confirms the colour
constexpr int kRecentLoss = 30;           // frames after a loss in which the shape alone may re-acquire the target
constexpr double kMaxJump = 1.5;          // a shape estimate this many target radii from the prediction is another object

cv::Rect Around(const Eigen::Vector2d& centre, double width, double height) {
  return cv::Rect(static_cast<int>(std::lround(centre.x() - 0.5 * width)), static_cast<int>(std::lround(centre.y() - 0.5 * height)),
                  std::max(1, static_cast<int>(std::lround(width))), std::max(1, static_cast<int>(std::lround(height))));
}

double RadiusAgreement(double radius, double model) {
  const double d = (radius - model) / (kRadiusTolerance * model);
  return std::exp(-0.5 * d * d);
}

// Grey, stretched to the full 8-bit range: the shape cue must hold when
// the light dims (thesis 3.3.4), and the edge thresholds are absolute.
cv::Mat StretchedGrey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  double low, high;
  cv::minMaxLoc(grey, &low, &high);
  if (high - low > 8) grey.convertTo(grey, CV_8U, 255.0 / (high - low), -255.0 * low / (high - low));
  return grey;
}

// Per-channel gains that bring the frame's mean colour to grey: a colour
// cast of the light (thesis 3.3.4's illumination change) multiplies every
// pixel's channels alike, and so cancels (the grey-world assumption).
cv::Vec3f GreyWorldGains(const cv::Mat& bgr) {
  cv::Mat sample;  // every fourth pixel of every fourth row is plenty for a mean
  cv::resize(bgr, sample, cv::Size(std::max(1, bgr.cols / 4), std::max(1, bgr.rows / 4)), 0, 0, cv::INTER_NEAREST);
  const cv::Scalar mean = cv::mean(sample);
  const double grey = (mean[0] + mean[1] + mean[2]) / 3.0;
  cv::Vec3f gains;
  for (int c = 0; c < 3; ++c) gains[c] = static_cast<float>(mean[c] > 1.0 ? grey / mean[c] : 1.0);
  return gains;
}

// HSV of a region after the grey-world gains.
cv::Mat BalancedHsv(const cv::Mat& bgr, const cv::Vec3f& gains) {
  cv::Mat balanced, hsv;
  cv::multiply(bgr, cv::Scalar(gains[0], gains[1], gains[2]), balanced);
  cv::cvtColor(balanced, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

cv::Mat BlurredGreyFloat(const cv::Mat& bgr) {
  cv::Mat grey = StretchedGrey(bgr), f;
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), 1.0);
  grey.convertTo(f, CV_32F);
  return f;
}

}  // namespace

const char* ToString(Mode mode) { return mode == Mode::kTrack ? "track" : "detect"; }

void TrackerOptions::Check() const {
  const OptionCheck check("tracker options");
  check.Rule(use_colour || use_shape, "use_colour, use_shape", "true for at least one of them");
  check.Rule(low_threshold > 0 && low_threshold < high_threshold, "low_threshold", low_threshold, "in (0, high_threshold)");
  check.Rule(high_threshold > low_threshold && high_threshold <= 1, "high_threshold", high_threshold, "in (low_threshold, 1]");
  check.Range("update_period", update_period, 1, 1e6, "frames");
  check.Rule(update_rate > 0 && update_rate <= 1, "update_rate", update_rate, "in (0, 1]");
  check.Range("search_scale", search_scale, 1.2, 10);
  check.Range("sectors", sectors, 4, 64);
  check.Rule(focal_px >= 0 && std::isfinite(focal_px), "focal_px", focal_px, "≥ 0 (0: no distance)");
  hue.Check();
  detector.Check();
}

CircleTracker::CircleTracker(TrackerOptions options) : options_(options), detector_(options.detector) { options_.Check(); }

double CircleTracker::ColourRho(const cv::Mat& frame, const Eigen::Vector2d& centre, double radius, HueHistogram* histogram) const {
  const cv::Rect box = Around(centre, 2 * radius, 2 * radius) & cv::Rect(0, 0, frame.cols, frame.rows);
  if (box.area() < 4) return 0.0;
  const cv::Mat hsv = BalancedHsv(frame(box), gains_);
  cv::Mat mask = cv::Mat::zeros(box.size(), CV_8U);
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(centre.x() - box.x)), static_cast<int>(std::lround(centre.y() - box.y))),
             std::max(1, static_cast<int>(0.9 * radius)), cv::Scalar(255), cv::FILLED);
  const HueHistogram h = HueHistogram::FromHsv(hsv, mask, options_.hue);
  if (histogram) *histogram = h;
  return h.empty() ? 0.0 : colour_model_.Bhattacharyya(h);
}

double CircleTracker::ShapeRho(const cv::Mat& frame, const circles::Circle& circle, std::vector<double>* sectors) const {
  const double reach = 1.2 * circle.radius + 6;
  const cv::Rect box = Around(circle.centre, 2 * reach, 2 * reach) & cv::Rect(0, 0, frame.cols, frame.rows);
  if (box.area() < 16) return 0.0;
  circles::Circle local = circle;
  local.centre -= Eigen::Vector2d(box.x, box.y);
  const std::vector<double> support = circles::RimSupportBySector(BlurredGreyFloat(frame(box)), local, options_.sectors);
  if (sectors) *sectors = support;
  // A sub-normalised distribution: sector u holds its support / sectors, so
  // hidden or edgeless stretches of the rim lower ρ below 1.
  double rho = 0;
  for (size_t u = 0; u < support.size(); ++u) rho += std::sqrt(support[u] / support.size() * shape_model_.sectors[u]);
  return std::min(1.0, rho) * RadiusAgreement(circle.radius, shape_model_.radius);
}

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
  gains_ = GreyWorldGains(frame);
  colour_model_ = HueHistogram(options_.hue.bins);
  shape_model_.sectors.assign(options_.sectors, 1.0 / options_.sectors);
  shape_model_.radius = target.radius;
  HueHistogram colour;
  ColourRho(frame, target.centre, target.radius, &colour);
  colour_model_ = colour;
  if (options_.use_colour && (colour_model_.empty() || colour_model_.colourless() > 0.5)) {
    throw Error("tracker: the target has no colour (grey or too dark) to learn; track it by shape only");
  }
  std::vector<double> sectors;
  ShapeRho(frame, target, &sectors);
  double total = 0;
  for (double s : sectors) total += s;
  if (total > 0) {
    for (size_t u = 0; u < sectors.size(); ++u) shape_model_.sectors[u] = sectors[u] / total;
  }
  centre_ = target.centre;
  velocity_ = Eigen::Vector2d::Zero();
  radius_ = target.radius;
  window_ = Around(centre_, 2.4 * radius_, 2.4 * radius_);
  mode_ = Mode::kTrack;
  frames_since_check_ = 0;
  initialised_ = true;
}

CircleTracker::Estimate CircleTracker::ColourEstimate(const cv::Mat& frame, const cv::Rect& search, const cv::Mat& hsv) const {
  Estimate e;
  const cv::Mat b = colour_model_.BackProject(hsv, options_.hue);
  // Mean shift of the window to the back-projection's centroid (eq. 3-1 … 3-4).
  cv::Rect w = (window_ - search.tl()) & cv::Rect(0, 0, b.cols, b.rows);
  double m00 = 0, xc = 0, yc = 0;
  for (int it = 0; it < kMeanShiftIterations && w.area() > 0; ++it) {
    const cv::Moments m = cv::moments(b(w), false);
    if (m.m00 <= 0) return e;
    m00 = m.m00;
    xc = w.x + m.m10 / m.m00;
    yc = w.y + m.m01 / m.m00;
    const cv::Rect moved = Around(Eigen::Vector2d(xc, yc), w.width, w.height) & cv::Rect(0, 0, b.cols, b.rows);
    const bool settled = std::abs(moved.x - w.x) <= 1 && std::abs(moved.y - w.y) <= 1;
    w = moved;
    if (settled) break;
  }
  const double mass = m00 / 256.0;  // full-probability pixels
  if (mass < kMinColourMass) return e;
  const double s = 2.0 * std::sqrt(mass);  // eq. 3-5
  e.centre = Eigen::Vector2d(xc + search.x, yc + search.y);
  e.radius = std::sqrt(mass / M_PI);       // the disc of the same colour mass
  e.window = Around(e.centre, s, 1.2 * s);  // eq. 3-6
  // ρ over the target's extent, not the blob's: the blob holds only the
  // pixels that still match, so it would always look like the model.
  e.rho = ColourRho(frame, e.centre, std::max(e.radius, radius_));
  e.valid = true;
  return e;
}

CircleTracker::Estimate CircleTracker::ShapeEstimate(const cv::Mat& frame, const cv::Rect& search, const Eigen::Vector2d& predicted) const {
  Estimate e;
  std::vector<circles::Circle> found = detector_.Detect(StretchedGrey(frame(search)));
  for (circles::Circle& c : found) c.centre += Eigen::Vector2d(search.x, search.y);
  const double sigma = std::max(10.0, shape_model_.radius);
  double best = 0;
  const circles::Circle* chosen = nullptr;
  for (const circles::Circle& c : found) {
    // The target moves a fraction of its size per frame: a circle farther
    // off is another object.
    if ((c.centre - predicted).norm() > kMaxJump * sigma) continue;
    const double d = (c.centre - predicted).norm() / sigma;
    const double fit = c.score * RadiusAgreement(c.radius, shape_model_.radius) * std::exp(-0.5 * d * d);
    if (fit > best) {
      best = fit;
      chosen = &c;
    }
  }
  if (!chosen) return e;
  e.centre = chosen->centre;
  e.radius = chosen->radius;
  e.window = Around(e.centre, 2.4 * e.radius, 2.4 * e.radius);
  e.rho = ShapeRho(frame, *chosen);
  e.valid = true;
  return e;
}

void CircleTracker::Finish(TrackState* s, const cv::Size& size) const {
  const double f = options_.focal_px > 0 ? options_.focal_px : 0.5 * size.width / std::tan(30.0 * kRadPerDeg);
  if (s->found) {
    s->pan_deg = std::atan((s->centre.x() - 0.5 * (size.width - 1)) / f) * kDegPerRad;
    s->tilt_deg = std::atan((s->centre.y() - 0.5 * (size.height - 1)) / f) * kDegPerRad;
  }
}

// The models moved towards the current view (thesis 3.2.3), each where its ρ
// lies in [T_l, T_h]: close enough to be the target, changed enough to learn.
void CircleTracker::UpdateModels(const cv::Mat& frame, const Estimate& colour, const Estimate& shape, const TrackState& s) {
  if (colour.valid && s.rho_colour >= options_.low_threshold && s.rho_colour <= options_.high_threshold) {
    HueHistogram now;
    ColourRho(frame, s.centre, s.radius, &now);
    colour_model_.BlendTowards(now, options_.update_rate);
  }
  if (shape.valid && s.rho_shape >= options_.low_threshold && s.rho_shape <= options_.high_threshold) {
    std::vector<double> sectors;
    circles::Circle c;
    c.centre = shape.centre;
    c.radius = shape.radius;
    ShapeRho(frame, c, &sectors);
    double total = 0;
    for (double v : sectors) total += v;
    for (size_t u = 0; total > 0 && u < sectors.size(); ++u) {
      shape_model_.sectors[u] = (1 - options_.update_rate) * shape_model_.sectors[u] + options_.update_rate * sectors[u] / total;
    }
  }
  if (shape.valid && s.rho_shape >= options_.low_threshold) {
    shape_model_.radius = (1 - options_.update_rate) * shape_model_.radius + options_.update_rate * shape.radius;
  }
}

TrackState CircleTracker::Track(const cv::Mat& frame) {
  TrackState s;
  s.mode = Mode::kTrack;
  const Eigen::Vector2d predicted = centre_ + velocity_;
  window_ = Around(predicted, window_.width, window_.height);
  const cv::Rect search = Around(predicted, options_.search_scale * std::max(window_.width, 8), options_.search_scale * std::max(window_.height, 8)) &
                          cv::Rect(0, 0, frame.cols, frame.rows);
  Estimate colour, shape;
  if (search.width >= 8 && search.height >= 8) {
    if (options_.use_colour) {
      colour = ColourEstimate(frame, search, BalancedHsv(frame(search), gains_));
    }
    if (options_.use_shape) shape = ShapeEstimate(frame, search, predicted);
  }
  // A circle of another colour is another object, unless the colour cue
  // itself has failed (the light changed).
  if (shape.valid && colour.valid && colour.rho >= options_.low_threshold &&
      (colour.centre - shape.centre).norm() > shape.radius &&
      ColourRho(frame, shape.centre, shape.radius) < 0.5 * colour.rho) {
    shape = Estimate();
  }
  s.colour_valid = colour.valid;
  s.shape_valid = shape.valid;
  s.rho_colour = colour.valid ? colour.rho : 0.0;
  s.rho_shape = shape.valid ? shape.rho : 0.0;
  s.colour_centre = colour.centre;
  s.shape_centre = shape.centre;
  if (std::max(s.rho_colour, s.rho_shape) < options_.low_threshold) {
    // Lost in every feature space: back to detection over the whole frame.
    s.lost = true;
    mode_ = Mode::kDetect;
    frames_lost_ = 0;
    velocity_ = Eigen::Vector2d::Zero();
    return s;
  }
  const double wc = s.rho_colour, ws = s.rho_shape;
  // Cues that disagree are two hypotheses (a colour centroid dragged
  // towards a lookalike beside the target, or the lookalike's circle): each
  // is weighed by its ρ and by how well it continues the target's course.
  const bool disagree = colour.valid && shape.valid && (colour.centre - shape.centre).norm() > 0.5 * std::max(shape.radius, 4.0);
  if (disagree) {
    const double course = std::max(radius_, velocity_.norm());
    auto on_course = [&](const Eigen::Vector2d& p) {
      const double d = (p - predicted).norm() / course;
      return std::exp(-0.5 * d * d);
    };
    s.centre = ws * on_course(shape.centre) >= wc * on_course(colour.centre) ? shape.centre : colour.centre;
  } else {
    s.centre = FuseEstimates({colour.valid, colour.centre, colour.radius, wc}, {shape.valid, shape.centre, shape.radius, ws});
  }
  s.radius = shape.valid && ws >= options_.low_threshold ? shape.radius : colour.radius;
  const Estimate& leader = ws >= wc ? shape : colour;
  s.window = Around(s.centre, leader.window.width, leader.window.height);
  s.found = true;

  // Model update every `update_period` frames, where ρ ∈ [T_l, T_h].
  if (++frames_since_check_ >= options_.update_period) {
    frames_since_check_ = 0;
    UpdateModels(frame, colour, shape, s);
  }
  velocity_ = s.centre - centre_;
  centre_ = s.centre;
  radius_ = s.radius;
  window_ = s.window;

  // Colour alone can hold on to a patch of the target's hue that is not the
  // target (after an occlusion, say). While no circle confirms it, the
  // whole frame is searched now and then for one that matches both cues.
  frames_without_shape_ = shape.valid ? 0 : frames_without_shape_ + 1;
  if (options_.use_shape && frames_without_shape_ >= kConfirmEvery && frames_without_shape_ % kConfirmEvery == 0) {
    const Candidate other = FindTarget(frame, false);
    if (other.found && (other.circle.centre - s.centre).norm() > 2 * other.circle.radius) {
      TrackState moved = Acquire(other, Mode::kTrack);
      moved.lost = false;
      return moved;
    }
  }
  return s;
}

CircleTracker::Candidate CircleTracker::FindTarget(const cv::Mat& frame, bool allow_shape_only) const {
  Candidate best;
  double best_merit = 0;
  const std::vector<circles::Circle> found = detector_.Detect(StretchedGrey(frame));
  std::vector<double> shapes(found.size(), 0.0);
  for (size_t i = 0; i < found.size(); ++i) {
    const circles::Circle& c = found[i];
    const double colour = options_.use_colour ? ColourRho(frame, c.centre, c.radius) : 0.0;
    const double shape = shapes[i] = options_.use_shape ? ShapeRho(frame, c) : 0.0;
    // The target must be recognised by its colour when colour is in use; shape alone cannot tell it from other circles.
    if (options_.use_colour && colour < options_.low_threshold) continue;
    if (!options_.use_colour && shape < options_.low_threshold) continue;
    const double merit = options_.use_colour && options_.use_shape ? 0.5 * (colour + shape) : colour + shape;
    if (merit > best_merit) {
      best_merit = merit;
      best = {true, c, colour, shape};
    }
  }
  // The colour cue may have failed with the light (thesis 3.3.4): soon
  // after a loss, a sharp circle of the target's size close to where it
  // was lost is taken as the target.
  if (!best.found && allow_shape_only && options_.use_shape) {
    for (size_t i = 0; i < found.size(); ++i) {
      const circles::Circle& c = found[i];
      if (shapes[i] >= options_.high_threshold && (c.centre - centre_).norm() <= 3 * shape_model_.radius && shapes[i] > best_merit) {
        best_merit = shapes[i];
        best = {true, c, options_.use_colour ? ColourRho(frame, c.centre, c.radius) : 0.0, shapes[i]};
      }
    }
  }
  return best;
}

TrackState CircleTracker::Acquire(const Candidate& target, Mode mode) {
  TrackState s;
  s.mode = mode;
  s.found = true;
  s.centre = target.circle.centre;
  s.radius = target.circle.radius;
  s.rho_colour = target.rho_colour;
  s.rho_shape = target.rho_shape;
  s.shape_valid = options_.use_shape;
  s.colour_valid = options_.use_colour;
  s.shape_centre = s.colour_centre = s.centre;
  s.window = Around(s.centre, 2.4 * s.radius, 2.4 * s.radius);
  centre_ = s.centre;
  radius_ = s.radius;
  velocity_ = Eigen::Vector2d::Zero();
  window_ = s.window;
  mode_ = Mode::kTrack;
  frames_since_check_ = 0;
  frames_without_shape_ = 0;
  return s;
}

TrackState CircleTracker::Detect(const cv::Mat& frame) {
  const Candidate target = FindTarget(frame, frames_lost_ <= kRecentLoss);
  ++frames_lost_;
  if (!target.found) {
    TrackState s;
    s.mode = Mode::kDetect;
    return s;
  }
  frames_lost_ = 0;
  return Acquire(target, Mode::kDetect);
}

TrackState CircleTracker::Update(const cv::Mat& frame) {
  CheckFrame(frame);
  if (initialised_ && frame.size() != size_) {
    throw Error("tracker: the frame size changed from " + std::to_string(size_.width) + "×" + std::to_string(size_.height) + " to " +
                std::to_string(frame.cols) + "×" + std::to_string(frame.rows));
  }
  TrackState s;
  gains_ = GreyWorldGains(frame);
  if (!initialised_) {
    // No target given: the frame's best circle (highest score, then largest) becomes it.
    std::vector<circles::Circle> found = detector_.Detect(frame);
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return std::abs(a.score - b.score) > 0.05 ? a.score > b.score : a.radius > b.radius;
    });
    for (const circles::Circle& c : found) {
      try {
        Initialise(frame, c);
      } catch (const Error&) {
        continue;  // a grey circle has no colour to learn; try the next
      }
      s.mode = Mode::kDetect;
      s.found = true;
      s.centre = c.centre;
      s.radius = c.radius;
      s.window = window_;
      s.rho_colour = s.rho_shape = 1.0;
      break;
    }
  } else {
    s = mode_ == Mode::kTrack ? Track(frame) : Detect(frame);
  }
  s.frame = frame_++;
  Finish(&s, frame.size());
  return s;
}

}  // namespace monosl::track
