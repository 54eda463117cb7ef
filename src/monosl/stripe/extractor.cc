#include "monosl/stripe/extractor.h"

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/statistics.h"
#include "monosl/stripe/centre.h"
#include "monosl/stripe/image_input.h"
#include "monosl/stripe/line_assignment.h"
#include "monosl/stripe/linking.h"
#include "monosl/stripe/piece_ends.h"
#include "monosl/stripe/roi.h"
#include "monosl/stripe/segments.h"
#include "monosl/stripe/statistics.h"

namespace monosl::stripe {
namespace {

constexpr int kSigmaSamples = 256;       // columns sampled to measure the stripes' width
constexpr double kWideCandidate = 4.0;   // centres wider than this many σ are blobs, not stripes
constexpr double kWidePiece = 2.5;       // pieces wider than this × the median piece width are dropped
constexpr double kMinContrastShare = 0.5;  // a centre's peak must stand this share of the threshold above its surroundings
constexpr double kFaintContrast = 20.0;  // stripes fainter than this many noise σ are detected on a smoothed copy
constexpr int kSmoothAlong = 7, kSmoothAcross = 3;

template <typename T>
int TransitionCount(const cv::Mat& m, double threshold, bool along_rows) {
  const T t = static_cast<T>(std::min(threshold, sizeof(T) == 1 ? 255.0 : 65535.0));
  int transitions = 0;
  if (along_rows) {
    for (int y = 0; y < m.rows; y += 8) {
      const T* row = m.ptr<T>(y);
      for (int x = 1; x < m.cols; ++x) transitions += (row[x] > t) != (row[x - 1] > t);
    }
  } else {
    for (int x = 0; x < m.cols; x += 8) {
      for (int y = 1; y < m.rows; ++y) transitions += (m.ptr<T>(y)[x] > t) != (m.ptr<T>(y - 1)[x] > t);
    }
  }
  return transitions;
}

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

void ProfileMaxima(const cv::Mat& m, const ColumnSegment& s, double sigma, std::vector<int>* peaks) {
  if (m.depth() == CV_8U) {
    ProfileMaximaT<uint8_t>(m, s, sigma, peaks);
  } else {
    ProfileMaximaT<uint16_t>(m, s, sigma, peaks);
  }
}

// Polynomial fit of y(x) over a piece (thesis 5.3.2: "approximated to a higher polynomial").
void SmoothPiece(std::vector<Centre>* points, int degree) {
  const int n = static_cast<int>(points->size());
  if (n < 3 * (degree + 1)) return;
  const double x0 = points->front().x, span = std::max(1.0, points->back().x - x0);
  Eigen::MatrixXd a(n, degree + 1);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * ((*points)[i].x - x0) / span - 1.0;
    double power = 1.0;
    for (int d = 0; d <= degree; ++d, power *= t) a(i, d) = power;
    b[i] = (*points)[i].y;
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd fitted = a * c;
  for (int i = 0; i < n; ++i) (*points)[i].y = fitted[i];
}

// Drops the centres within Steger's filter reach of an end inside the image:
// the filter straddles the end there and pulls the centre off the line.
void TrimNearEnds(std::vector<Centre>* points, const Eigen::Vector2d ends[2], double sigma, int width) {
  const double reach = 1.5 * sigma;
  const double low = ends[0].x() > -0.25 ? ends[0].x() + reach : -1e300;
  const double high = ends[1].x() < width - 0.75 ? ends[1].x() - reach : 1e300;
  points->erase(std::remove_if(points->begin(), points->end(), [&](const Centre& c) { return c.x < low || c.x > high; }),
                points->end());
}

}  // namespace

StripeDirection DetectStripeDirection(const cv::Mat& signal, double threshold) {
  // Scanning along a row rarely crosses a horizontal stripe; scanning down a column crosses every one.
  const bool bytes = signal.depth() == CV_8U;
  const int along_rows = bytes ? TransitionCount<uint8_t>(signal, threshold, true) : TransitionCount<uint16_t>(signal, threshold, true);
  const int along_columns = bytes ? TransitionCount<uint8_t>(signal, threshold, false) : TransitionCount<uint16_t>(signal, threshold, false);
  return along_columns >= along_rows ? StripeDirection::kAcross : StripeDirection::kDown;
}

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
  StripeResult result;
  // Direction: given, from the sensor, or detected on the untransposed image.
  std::optional<StripeDirection> direction = options_.direction;
  if (!direction && sensor_) direction = sensor_->stripe_direction();
  PreparedImage prepared = PrepareImage(image, background, options_.channel, direction == StripeDirection::kDown);
  if (!direction) {
    const FrameLevels levels = MeasureLevels(prepared.signal, cv::Rect(0, 0, prepared.signal.cols, prepared.signal.rows),
                                             options_.bright_fraction);
    direction = DetectStripeDirection(prepared.signal, ChooseThreshold(levels, options_));
    if (direction == StripeDirection::kDown) prepared = PrepareImage(image, background, options_.channel, true);
  }
  result.direction = *direction;
  const cv::Mat& signal = prepared.signal;
  const cv::Rect full(0, 0, signal.cols, signal.rows);

  FrameLevels levels = MeasureLevels(signal, full, options_.bright_fraction);
  double threshold = ChooseThreshold(levels, options_);
  cv::Rect roi = full;
  if (options_.use_roi) {
    roi = SelectRoi(signal, threshold, options_.roi_window_fraction);
    if (roi != full && options_.threshold_rule == ThresholdRule::kThesis) {
      levels = MeasureLevels(signal, roi, options_.bright_fraction);  // the thesis's rule is relative to the ROI
      threshold = ChooseThreshold(levels, options_);
    }
  }
  result.background = levels.background;
  result.noise = levels.noise;
  result.threshold = threshold;
  result.roi = prepared.transposed ? cv::Rect(roi.y, roi.x, roi.height, roi.width) : roi;

  // Faint stripes (black paint, high gain) are found on a copy smoothed along
  // and across them; their centres still come from the image itself.
  cv::Mat smoothed;
  const cv::Mat* detection = &signal;
  if (levels.peak - levels.background < kFaintContrast * levels.noise) {
    smoothed = cv::Mat::zeros(signal.size(), signal.type());
    cv::blur(signal(roi), smoothed(roi), cv::Size(kSmoothAlong, kSmoothAcross), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    const FrameLevels smooth_levels = MeasureLevels(smoothed, roi, options_.bright_fraction);
    threshold = ChooseThreshold(smooth_levels, options_);
    result.threshold = threshold;
    detection = &smoothed;
  }
  const SegmentSet segments = FindSegments(*detection, roi, threshold, options_.min_region_area_px);

  // The stripes' profile width, for the estimators' windows and smoothing.
  double sigma = options_.stripe_sigma_px;
  if (sigma <= 0.0 && !segments.segments.empty()) {
    std::vector<int> xs, ys;
    const size_t step = std::max<size_t>(1, segments.segments.size() / kSigmaSamples);
    for (size_t i = 0; i < segments.segments.size(); i += step) {
      xs.push_back(segments.segments[i].x);
      ys.push_back((segments.segments[i].y0 + segments.segments[i].y1) / 2);
    }
    sigma = MeasureStripeSigma(signal, xs, ys);
  }
  if (sigma <= 0.0) sigma = 1.5;
  result.stripe_sigma_px = sigma;

  const CentreEstimator estimator(options_.estimator, sigma, prepared.max_value);
  std::vector<Candidate> candidates;
  candidates.reserve(segments.segments.size());
  VerticalSumCache cache;
  std::vector<int> peaks;
  const double min_contrast = kMinContrastShare * (threshold - levels.background);
  for (const ColumnSegment& s : segments.segments) {
    // A long segment may hold a stripe and something touching it (a glint, a
    // reflection, another line): one centre per separate maximum.
    ProfileMaxima(signal, s, sigma, &peaks);
    for (int peak : peaks) {
      Centre c = estimator.Estimate(signal, s.x, peak, peak, &cache);
      // A stripe stands out of its surroundings; a bump on a bright patch (a
      // glint, a lamp) or a blob wider than a stripe does not.
      if (!c.ok || c.width > kWideCandidate * sigma + 1.0 || c.intensity < min_contrast) continue;
      candidates.push_back({s.x, c});
    }
  }
  std::vector<std::vector<Centre>> tracks = LinkCentres(candidates, options_);

  // Pieces: long enough, not blobs, with their ends.
  std::vector<double> widths;
  for (auto& track : tracks) {
    if (track.back().x - track.front().x + 1.0 < options_.min_piece_length_px) {
      track.clear();
      continue;
    }
    double w = 0;
    for (const Centre& c : track) w += c.width;
    widths.push_back(w / track.size());
  }
  const double median_width = Median(widths);
  for (auto& track : tracks) {
    if (track.empty()) continue;
    StripePiece piece;
    double intensity = 0, width = 0, saturated = 0;
    for (const Centre& c : track) {
      intensity += c.intensity;
      width += c.width;
      saturated += c.saturated;
    }
    piece.mean_intensity = intensity / track.size();
    piece.mean_width = width / track.size();
    piece.saturated_fraction = saturated / track.size();
    if (piece.mean_width > kWidePiece * median_width + 0.5) continue;
    LocateEnds(signal, sigma, track, piece.ends);
    if (options_.estimator == Estimator::kSteger) TrimNearEnds(&track, piece.ends, sigma, signal.cols);
    if (track.size() < 2) continue;
    if (options_.polynomial_degree > 0) SmoothPiece(&track, options_.polynomial_degree);
    piece.points.reserve(track.size());
    for (const Centre& c : track) {
      StripePoint p;
      p.pixel = prepared.transposed ? Eigen::Vector2d(c.y, c.x) : Eigen::Vector2d(c.x, c.y);
      p.intensity = c.intensity;
      p.width = c.width;
      p.saturated = c.saturated;
      piece.points.push_back(p);
    }
    if (prepared.transposed) {
      for (Eigen::Vector2d& e : piece.ends) e = Eigen::Vector2d(e.y(), e.x());
    }
    result.pieces.push_back(std::move(piece));
  }
  // Order the pieces across the stripes, then along them.
  const bool across = result.direction == StripeDirection::kAcross;
  std::sort(result.pieces.begin(), result.pieces.end(), [&](const StripePiece& a, const StripePiece& b) {
    const Eigen::Vector2d& pa = a.points[a.points.size() / 2].pixel;
    const Eigen::Vector2d& pb = b.points[b.points.size() / 2].pixel;
    const double ca = across ? pa.y() : pa.x(), cb = across ? pb.y() : pb.x();
    if (std::abs(ca - cb) > 5.0) return ca < cb;
    return (across ? a.ends[0].x() : a.ends[0].y()) < (across ? b.ends[0].x() : b.ends[0].y());
  });

  if (result.pieces.empty()) {
    result.status = StripeStatus::kNoStripes;
    char reason[256];
    std::snprintf(reason, sizeof reason,
                  "no laser stripe found: the brightest pixels stand %.1f above the background %.1f (noise σ %.1f); "
                  "check the laser, the exposure and the channel",
                  std::max(0.0, levels.peak - levels.background), levels.background, levels.noise);
    result.reason = reason;
  } else if (sensor_) {
    const AssignmentOutcome outcome = AssignPlanes(*sensor_, options_, &result.pieces);
    if (outcome.ambiguous) {
      result.status = StripeStatus::kAmbiguous;
      result.reason = outcome.reason;
    }
  }
  result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace monosl::stripe
