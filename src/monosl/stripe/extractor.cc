#include "monosl/stripe/extractor.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "monosl/core/error.h"
#include "monosl/stripe/centre.h"
#include "monosl/stripe/chains.h"
#include "monosl/stripe/laser_signal.h"
#include "monosl/stripe/line_contrast.h"
#include "monosl/stripe/line_identity.h"
#include "monosl/stripe/linking.h"
#include "monosl/stripe/pieces.h"
#include "monosl/stripe/roi.h"
#include "monosl/stripe/segments.h"
#include "monosl/stripe/statistics.h"

namespace monosl::stripe {
namespace {

constexpr int kSigmaSamples = 256;         // columns sampled to measure the stripes' width
constexpr double kWideCandidate = 4.0;     // centres wider than this many σ are blobs, not stripes
constexpr double kMinContrastShare = 0.5;  // a centre's peak must stand this share of the threshold above its surroundings
constexpr double kFaintContrast = 20.0;    // stripes fainter than this many noise σ are detected averaged along them …
constexpr int kSmoothAlong = 7;            // … over this many columns
constexpr double kSameCentrePx = 1.0;      // centres of one column this close are one line's
constexpr double kAmbiguousShare = 0.25;   // an undecided group with this share of the stripe points makes the frame ambiguous

template <typename T>
void ProfileMaximaT(const cv::Mat& m, const ColumnSegment& s, double sigma, std::vector<int>* peaks) {
  peaks->clear();
  const int separation = std::max(3, static_cast<int>(std::ceil(2.5 * sigma)));
  if (s.y1 - s.y0 + 1 <= 2 * separation) {
    peaks->push_back((s.y0 + s.y1) / 2);  // the estimator finds the maximum itself
    return;
  }
  auto smooth = [&](int y) {
    auto at = [&](int r) { return static_cast<double>(m.ptr<T>(std::clamp(r, 0, m.rows - 1))[s.x]); };
    return at(y - 1) + 2.0 * at(y) + at(y + 1);
  };
  // Local maxima, the highest first, each at least `separation` from a higher one.
  std::vector<std::pair<double, int>> maxima;
  for (int y = s.y0; y <= s.y1; ++y) {
    const double v = smooth(y);
    if (v >= smooth(y - 1) && v > smooth(y + 1)) maxima.push_back({v, y});
  }
  std::sort(maxima.begin(), maxima.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [value, y] : maxima) {
    bool far = true;
    for (int p : *peaks) far = far && std::abs(p - y) >= separation;
    if (far) peaks->push_back(y);
  }
  if (peaks->empty()) peaks->push_back((s.y0 + s.y1) / 2);
}

// One centre per separate maximum of a segment's profile: a long segment may
// hold a stripe and something touching it (a glint, a reflection, another line).
void ProfileMaxima(const cv::Mat& m, const ColumnSegment& s, double sigma, std::vector<int>* peaks) {
  if (m.depth() == CV_8U) {
    ProfileMaximaT<uint8_t>(m, s, sigma, peaks);
  } else {
    ProfileMaximaT<uint16_t>(m, s, sigma, peaks);
  }
}

// Where the stripes are and how bright: levels, threshold, region of
// interest, and the image they are detected in.
struct Detection {
  FrameLevels levels;    // of the laser signal
  cv::Mat image;         // the stripes are found in this: the signal's line contrast (the thesis's rule: the signal)
  double threshold = 0;  // in the units of `image`
  double min_rise = 0;   // a centre stands at least this far above its sides (in `image`, or the signal for the thesis's rule)
  cv::Rect roi;
};

// The thesis's rule (5.3.2 step 3): the brightest share of the ROI in the signal itself.
Detection DetectByBrightness(const cv::Mat& signal, bool clipped, const StripeOptions& options) {
  Detection d;
  const cv::Rect full(0, 0, signal.cols, signal.rows);
  d.levels = MeasureLevels(signal, full, options.bright_fraction, clipped);
  d.image = signal;
  d.threshold = ChooseThreshold(d.levels, options);
  d.roi = full;
  if (options.use_roi) {
    d.roi = SelectRoi(signal, d.threshold, options.roi_window_fraction);
    if (d.roi != full) {
      d.levels = MeasureLevels(signal, d.roi, options.bright_fraction, clipped);  // the rule is relative to the ROI
      d.threshold = ChooseThreshold(d.levels, options);
    }
  }
  d.min_rise = kMinContrastShare * (d.threshold - d.levels.background);
  return d;
}

// The adaptive rule: the stripes are found in the signal's line contrast
// (line_contrast.h), which a stray light, a lamp, a lit patch of room or
// the edge of a bright square does not reach. Its threshold is set by the
// noise and by the stripes' own level, not by the brightest thing in the
// frame. Faint stripes (black paint, high gain) are found in the line
// contrast of the signal averaged along them; their centres still come
// from the signal itself.
Detection Detect(const cv::Mat& signal, bool clipped, const StripeOptions& options) {
  if (options.threshold_rule == ThresholdRule::kThesis) return DetectByBrightness(signal, clipped, options);
  Detection d;
  const cv::Rect full(0, 0, signal.cols, signal.rows);
  d.levels = MeasureLevels(signal, full, options.bright_fraction, clipped);
  const double sigma = options.stripe_sigma_px > 0 ? options.stripe_sigma_px : GuessStripeSigma(signal);
  const int reach = LineContrastReach(sigma);
  d.image = LineContrast(signal, reach, 1);
  FrameLevels lines = MeasureLevels(d.image, full, options.bright_fraction);
  double line_noise = std::sqrt(2.0) * d.levels.noise;  // of a difference of two pixels
  if (lines.peak - lines.background < kFaintContrast * d.levels.noise) {
    d.image = LineContrast(signal, reach, kSmoothAlong);
    lines = MeasureLevels(d.image, full, options.bright_fraction);
    line_noise = std::sqrt(2.0 / kSmoothAlong) * d.levels.noise;
  }
  const double contrast = std::max(0.0, lines.peak - lines.background);
  d.threshold = std::max({options.noise_factor * line_noise, options.contrast_fraction * contrast, 1.0});
  d.roi = options.use_roi ? SelectRoi(d.image, d.threshold, options.roi_window_fraction) : full;
  d.min_rise = kMinContrastShare * d.threshold;
  return d;
}

// The stripes' profile σ from a sample of the segments, unless given.
double StripeSigma(const cv::Mat& signal, const SegmentSet& segments, const StripeOptions& options) {
  double sigma = options.stripe_sigma_px;
  if (sigma <= 0.0 && !segments.segments.empty()) {
    std::vector<int> xs, ys;
    const size_t step = std::max<size_t>(1, segments.segments.size() / kSigmaSamples);
    for (size_t i = 0; i < segments.segments.size(); i += step) {
      xs.push_back(segments.segments[i].x);
      ys.push_back((segments.segments[i].y0 + segments.segments[i].y1) / 2);
    }
    sigma = MeasureStripeSigma(signal, xs, ys);
  }
  return sigma > 0.0 ? sigma : 1.5;
}

// The largest value of a single-channel image within a row of y in column x.
double NearestRowsMax(const cv::Mat& m, int x, double y) {
  const int row = static_cast<int>(std::lround(y));
  double top = 0;
  for (int r = std::max(0, row - 1); r <= std::min(m.rows - 1, row + 1); ++r) {
    top = std::max(top, m.depth() == CV_8U ? static_cast<double>(m.ptr<uint8_t>(r)[x]) : static_cast<double>(m.ptr<uint16_t>(r)[x]));
  }
  return top;
}

// Sub-pixel centres of every segment's maxima that stand out like a stripe.
std::vector<Candidate> FindCentres(const cv::Mat& signal, const SegmentSet& segments, const Detection& d, double sigma,
                                   const CentreEstimator& estimator) {
  std::vector<Candidate> candidates;
  candidates.reserve(segments.segments.size());
  VerticalSumCache cache;
  std::vector<int> peaks;
  const bool by_line_contrast = d.image.data != signal.data;
  // A stripe cut by the image border has half a profile: its centres would be pulled off the line.
  const double border = std::max(2.0, 2.0 * sigma);
  for (const ColumnSegment& s : segments.segments) {
    ProfileMaxima(signal, s, sigma, &peaks);
    for (int peak : peaks) {
      Centre c = estimator.Estimate(signal, s.x, peak, peak, &cache);
      if (!c.ok || c.width > kWideCandidate * sigma + 1.0) continue;  // a blob wider than a stripe
      // A stripe stands above both of its sides; a bump on a bright patch (a
      // glint, a lamp) or the bright side of an edge (a chessboard's square)
      // does not. A saturated peak's height is unknown: it need only stand
      // above the mean of its sides (a line across a saturating lamp).
      const double rise = by_line_contrast && !c.saturated ? NearestRowsMax(d.image, s.x, c.y) : c.intensity;
      if (rise < d.min_rise) continue;
      if (c.y < border || c.y > signal.rows - 1 - border) continue;
      // A column's profile split by a dark pixel gives two segments, and both
      // the same centre: one line, one centre (the stronger).
      if (!candidates.empty() && candidates.back().column == s.x && std::abs(candidates.back().centre.y - c.y) < kSameCentrePx) {
        if (c.intensity > candidates.back().centre.intensity) candidates.back().centre = c;
        continue;
      }
      candidates.push_back({s.x, c});
    }
  }
  return candidates;
}

// The work image's region of interest in image pixels.
cv::Rect RoiInImage(const LaserSignal& laser, const cv::Rect& roi) {
  const Eigen::Vector2d a = laser.ToImage(roi.x, roi.y), b = laser.ToImage(roi.x + roi.width, roi.y + roi.height);
  return cv::Rect(cv::Point(static_cast<int>(std::min(a.x(), b.x())), static_cast<int>(std::min(a.y(), b.y()))),
                  cv::Point(static_cast<int>(std::max(a.x(), b.x())), static_cast<int>(std::max(a.y(), b.y()))));
}

std::string NoLightReason(const FrameLevels& levels) {
  char reason[256];
  std::snprintf(reason, sizeof reason,
                "no laser stripe found: the brightest pixels stand %.1f above the background %.1f (noise σ %.1f); "
                "check the laser, the exposure and the laser colour",
                std::max(0.0, levels.peak - levels.background), levels.background, levels.noise);
  return reason;
}

// How much stripe a result holds: its chains that look like stripes, the
// long ones counting most (a laser line runs on; noise and texture make
// many short chains).
double StripeLength(const StripeResult& r, double min_chain_px) {
  double length = 0;
  for (const StripeChain& c : r.chains) length += LooksLikeStripe(c, min_chain_px) ? c.length_px * c.length_px : 0.0;
  return length;
}

// The frame's status from its chains and, with a sensor, their line identity.
void SetStatus(const FrameLevels& levels, double min_chain_px, bool with_sensor, StripeResult* result) {
  if (result->pieces.empty()) {
    result->status = StripeStatus::kNoStripes;
    result->reason = NoLightReason(levels);
    return;
  }
  double longest = 0;
  bool stripe_like = false;
  for (const StripeChain& chain : result->chains) {
    longest = std::max(longest, chain.length_px);
    stripe_like = stripe_like || LooksLikeStripe(chain, min_chain_px);
  }
  const bool stripes = with_sensor ? !result->groups.empty() : stripe_like;
  if (!stripes) {
    char reason[320];
    std::snprintf(reason, sizeof reason,
                  "no laser stripe found: %zu bright structure(s), the longest %.0f px, none long, thin and placed like a "
                  "laser stripe (%.0f px or more, where a laser line can fall)",
                  result->chains.size(), longest, min_chain_px);
    result->status = StripeStatus::kNoStripes;
    result->reason = reason;
    return;
  }
  if (!with_sensor) return;
  int total = 0;
  const IdentityGroup* undecided = nullptr;
  for (const IdentityGroup& g : result->groups) {
    total += g.points;
    if (g.basis == IdentityBasis::kUndecided && (!undecided || g.points > undecided->points)) undecided = &g;
  }
  if (undecided && undecided->points >= kAmbiguousShare * total) {
    result->status = StripeStatus::kAmbiguous;
    result->reason = "the laser lines are not decided: " + undecided->description;
  }
}

}  // namespace

StripeExtractor::StripeExtractor(StripeOptions options, const Sensor* sensor) : options_(options), sensor_(sensor) {
  options_.Check();
}

StripeResult StripeExtractor::Extract(const cv::Mat& image, const cv::Mat& background) const {
  const auto start = std::chrono::steady_clock::now();
  if (sensor_ && !image.empty() && (image.cols != sensor_->camera().width() || image.rows != sensor_->camera().height())) {
    throw Error("stripes: the image is " + std::to_string(image.cols) + "×" + std::to_string(image.rows) +
                " but the sensor's camera is " + std::to_string(sensor_->camera().width()) + "×" +
                std::to_string(sensor_->camera().height()) + "; use the sensor file of the camera that took the image");
  }
  const bool mono = !image.empty() && image.channels() == 1 && options_.bayer == BayerPattern::kNone;
  if (mono && options_.laser_colour && *options_.laser_colour != LaserColour::kWhite && *options_.laser_colour != LaserColour::kAuto) {
    throw Error(std::string("stripes: the laser colour ") + ToString(*options_.laser_colour) +
                " was asked for, but the image is mono; it applies to colour and Bayer frames (give the Bayer layout for a raw frame)");
  }
  std::optional<StripeDirection> direction = options_.direction;
  if (!direction && sensor_) direction = sensor_->stripe_direction();
  const LaserColour colour = options_.laser_colour.value_or(sensor_ ? sensor_->laser_colour() : LaserColour::kAuto);
  // What is neither given nor known is tried: each colour whose light stands
  // out (a hand or a red part stands out too), each direction; the result
  // with the longer stripes is kept.
  const std::vector<LaserColour> colours =
      colour == LaserColour::kAuto ? LaserColourCandidates(image, background, options_.bayer, options_.background) : std::vector<LaserColour>{colour};
  const std::vector<StripeDirection> directions =
      direction ? std::vector<StripeDirection>{*direction} : std::vector<StripeDirection>{StripeDirection::kAcross, StripeDirection::kDown};
  StripeResult result;
  double best = -1.0;
  for (LaserColour c : colours) {
    for (StripeDirection d : directions) {
      StripeResult r = ExtractAlong(image, background, c, d);
      const double min_chain_px = MinimumChainLength(d == StripeDirection::kAcross ? image.cols : image.rows, options_);
      const double length = colours.size() * directions.size() > 1 ? StripeLength(r, min_chain_px) : 0.0;
      if (length > best) {
        best = length;
        result = std::move(r);
      }
    }
  }
  result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

StripeResult StripeExtractor::ExtractAlong(const cv::Mat& image, const cv::Mat& background, LaserColour colour,
                                           StripeDirection direction) const {
  StripeResult result;
  result.direction = direction;
  const LaserSignal laser = PrepareLaserSignal(image, background, colour, options_.bayer, direction == StripeDirection::kDown,
                                                 options_.background);
  result.laser_colour = laser.colour;
  const cv::Mat& signal = laser.signal;

  const Detection detection = Detect(signal, laser.clipped, options_);
  result.background = detection.levels.background;
  result.noise = detection.levels.noise;
  result.threshold = detection.threshold;
  const cv::Rect& roi = detection.roi;
  result.roi = RoiInImage(laser, roi);
  const SegmentSet segments = FindSegments(detection.image, roi, detection.threshold, options_.min_region_area_px);
  const double sigma = StripeSigma(signal, segments, options_);
  result.stripe_sigma_px = sigma * laser.scale;

  const CentreEstimator estimator(options_.estimator, sigma, laser.max_value);
  std::vector<std::vector<Centre>> tracks = LinkCentres(FindCentres(signal, segments, detection, sigma, estimator), options_);
  result.pieces = BuildPieces(signal, std::move(tracks), sigma, options_);
  result.chains = JoinPiecesIntoChains({signal, sigma, detection.levels.noise}, options_, &result.pieces);
  for (StripeChain& chain : result.chains) {
    chain.length_px *= laser.scale;
    chain.width_px *= laser.scale;
    chain.scatter_px *= laser.scale;
  }
  PiecesToImage(laser, &result.pieces);
  size_t points = 0, saturated = 0;
  for (const StripePiece& p : result.pieces) {
    points += p.points.size();
    for (const StripePoint& q : p.points) saturated += q.saturated;
  }
  result.saturated_fraction = points > 0 ? static_cast<double>(saturated) / static_cast<double>(points) : 0.0;

  const double min_chain_px = MinimumChainLength(result.direction == StripeDirection::kAcross ? image.cols : image.rows, options_);
  if (sensor_ && !result.pieces.empty()) DecideLaserLines(*sensor_, options_, &result);
  SetStatus(detection.levels, min_chain_px, sensor_ != nullptr, &result);
  if (result.status == StripeStatus::kNoStripes) {
    // Say what was bright and set aside: it is not what a frame without stripes lacks.
    const double level = detection.levels.background + std::max(detection.threshold, options_.noise_factor * detection.levels.noise);
    const int spots = CountBrightSpots(signal, level, detection.image, detection.threshold);
    if (spots > 0) result.reason += "; " + std::to_string(spots) + " bright spot(s) or patch(es) without a thin line ignored (not laser stripes)";
  }
  return result;
}

}  // namespace monosl::stripe
