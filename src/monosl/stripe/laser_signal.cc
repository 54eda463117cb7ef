#include "monosl/stripe/laser_signal.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/stripe/signal_rows.h"
#include "monosl/stripe/statistics.h"

namespace monosl::stripe {
namespace {

constexpr double kColourNoise = 6.0;  // a colour's light stands out when it is this many noise σ above the frame …
constexpr double kRivalColour = 0.2;  // … and a rival colour when also this share of the brightest colour's
constexpr int kMinCoreClosePx = 5, kCoreCloseDivisor = 100;  // dips this wide (px, or share of the image) in a profile are closed
constexpr int kCloseChunk = 128;       // work columns per chunk whose stripe profiles are closed or left
constexpr double kPedestalNoise = 4.0;  // a laser-off difference's pedestal: this many noise σ of the difference …
constexpr int kMaxPedestalDivisor = 8;   // … at most this share of full scale
constexpr double kCloseLevel = 0.1;    // a chunk holds a stripe when its largest value stands this share of the way
                                       // from the chunks' median to their top

// How a value of the work image is made from a cell's colours.
enum class Rule {
  kDifference,  // the laser colour's value minus its laser-off value
  kChromatic,   // the laser colour's value minus the brighter of the other two, the room light's colour balanced out
                // (with a laser-off frame: of the light that came with the laser, unbalanced)
  kWhite,       // the mean of the three, minus their laser-off mean
};

// Gains that make the room light grey: lamps are rarely white, and a warm
// lamp on white paper reads as a red tint everywhere.
struct Balance {
  double b = 1, g = 1, r = 1;
  double Of(LaserColour c) const { return c == LaserColour::kRed ? r : c == LaserColour::kGreen ? g : b; }
};

struct Frame {
  const cv::Mat& image;
  const cv::Mat& background;
  BayerPattern bayer;
  Balance balance;
  BackgroundKind kind = BackgroundKind::kLaserOffFrame;
  int pedestal = 0;  // added to the laser-on minus laser-off difference, so its noise is not cut off at 0
  int work_width() const { return bayer != BayerPattern::kNone ? image.cols / 2 : image.cols; }
  int work_height() const { return bayer != BayerPattern::kNone ? image.rows / 2 : image.rows; }
  bool colour() const { return image.channels() > 1 || bayer != BayerPattern::kNone; }
  bool laser_off() const { return !background.empty() && kind == BackgroundKind::kLaserOffFrame; }
  int max_value() const { return image.depth() == CV_8U ? 255 : 65535; }
};

// The rows of an image behind work row y: one row, or a Bayer frame's two.
template <typename T>
rows::SourceRows<T> FrameRows(const cv::Mat& image, BayerPattern bayer, int y) {
  rows::SourceRows<T> s;
  s.channels = image.channels();
  s.bayer = bayer;
  const int count = bayer != BayerPattern::kNone ? 2 : 1;
  for (int k = 0; k < count; ++k) s.rows[k] = image.ptr<T>(count * y + k);
  return s;
}

// The two colours other than the laser's.
std::pair<LaserColour, LaserColour> Others(LaserColour c) {
  if (c == LaserColour::kRed) return {LaserColour::kGreen, LaserColour::kBlue};
  if (c == LaserColour::kGreen) return {LaserColour::kRed, LaserColour::kBlue};
  return {LaserColour::kRed, LaserColour::kGreen};
}

// Work rows of a frame under a rule and colour. With a background, the rule
// picks (or averages, for white) the colour from the frame and from the
// background alike, and the background's work row is subtracted.
//
// A camera's laser-off frame is quietened as it is subtracted: what it holds
// that matters (the room's light on the scene) is the same in the laser-on
// frame and changes over more than a few pixels, but subtracted as it is its
// noise adds to the laser-on frame's, doubling the variance beside a faint
// stripe (a dark panel at high gain, the far side of a rounded edge), and
// fainter stripes than without it would be lost. Each of its work values is
// replaced by the 3×3 median of the work image (the same channel or Bayer
// site), which keeps the steps of the room's light (a panel's edge) and
// takes out the noise (variance ×0.17 for white noise). The median is made
// per row as the rows are subtracted, from three work rows sorted column by
// column (SortRows, DifferenceOverMedianOnPedestal): some twenty vectorised
// min/max operations per work value, no copy of the frame, only the laser's
// colour quietened, and only the sampled rows when a contrast is measured.
template <typename T>
class RowMaker {
 public:
  RowMaker(const Frame& f, Rule rule, LaserColour colour)
      : f_(f),
        rule_(rule),
        colour_(colour),
        width_(f.work_width()),
        quiet_(f.laser_off()),
        planes_(3 * static_cast<size_t>(width_)),
        laser_(f.background.empty() ? 0 : static_cast<size_t>(width_)),
        background_rows_(f.background.empty() ? 0 : 3 * static_cast<size_t>(width_)),
        sorted_(quiet_ ? 3 * static_cast<size_t>(width_) : 0) {}

  // Work row y into `out`; `chunk_maxima`, when given, gets the largest
  // value of each kCloseChunk work columns of it.
  void Make(int y, T* out, T* chunk_maxima = nullptr) {
    if (!f_.background.empty()) {
      Subtract(y, out);
      return;
    }
    if (!f_.colour()) {
      std::copy_n(f_.image.ptr<T>(y), width_, out);
      return;
    }
    T* planes[3] = {Plane(0), Plane(1), Plane(2)};  // B, G, R
    rows::GatherColours(FrameRows<T>(f_.image, f_.bayer, y), width_, planes[0], planes[1], planes[2]);
    if (rule_ == Rule::kWhite) {
      rows::WhiteMean(planes[0], planes[1], planes[2], width_, out);
      return;
    }
    const auto [first, second] = Others(colour_);
    const T* laser = planes[rows::BgrIndex(colour_)];
    const uint32_t gains[3] = {rows::FixedGain(f_.balance.Of(colour_)), rows::FixedGain(f_.balance.Of(first)),
                               rows::FixedGain(f_.balance.Of(second))};
    rows::Chromatic(laser, planes[rows::BgrIndex(first)], planes[rows::BgrIndex(second)], gains, width_, f_.max_value(), out);
    if (chunk_maxima) rows::ChunkMaxima(out, width_, kCloseChunk, chunk_maxima);
  }

 private:
  T* Plane(int k) { return planes_.data() + static_cast<size_t>(k) * width_; }

  // Work row y of `image` (the frame or its background) under the rule, at
  // `buffer` or, for a mono frame, in place.
  const T* Picked(const cv::Mat& image, int y, T* buffer) {
    if (!f_.colour()) return image.ptr<T>(y);
    const rows::SourceRows<T> source = FrameRows<T>(image, f_.bayer, y);
    if (rule_ == Rule::kWhite) {
      rows::GatherColours(source, width_, Plane(0), Plane(1), Plane(2));
      rows::WhiteMean(Plane(0), Plane(1), Plane(2), width_, buffer);
    } else {
      rows::GatherColour(source, colour_, width_, buffer);
    }
    return buffer;
  }

  // The background's work row y, picked once for the three rows about it
  // that quieten the background: each row in a slot of its own (y mod 3).
  const T* BackgroundRow(int y) {
    const int slot = y % 3;
    T* buffer = background_rows_.data() + static_cast<size_t>(slot) * width_;
    if (!f_.colour()) return f_.background.ptr<T>(y);
    if (slot_rows_[slot] != y) {
      Picked(f_.background, y, buffer);
      slot_rows_[slot] = y;
    }
    return buffer;
  }

  // Work row y of the frame less the background's: a laser-off frame's
  // quietened and on the pedestal, a model's as it is.
  void Subtract(int y, T* out) {
    const T* laser = Picked(f_.image, y, laser_.data());
    if (!quiet_) {
      rows::DifferenceOnPedestal(laser, BackgroundRow(y), width_, 0, out);
      return;
    }
    const int above = y > 0 ? y - 1 : y, below = y + 1 < f_.work_height() ? y + 1 : y;
    T* low = sorted_.data();
    T* middle = low + width_;
    T* high = middle + width_;
    rows::SortRows(BackgroundRow(above), BackgroundRow(y), BackgroundRow(below), width_, low, middle, high);
    rows::DifferenceOverMedianOnPedestal(laser, low, middle, high, width_, f_.pedestal, out);
  }

  const Frame& f_;
  Rule rule_;
  LaserColour colour_;
  int width_;
  bool quiet_;
  // planes_: the three colours of a work row; laser_: the frame's work row; background_rows_: three of the
  // background's (their rows in slot_rows_); sorted_: the three about the one subtracted, sorted (SortRows).
  std::vector<T> planes_, laser_, background_rows_, sorted_;
  int slot_rows_[3] = {-1, -1, -1};
};

struct Contrast {
  double level = 0;  // a high percentile over the median: how far the brightest light stands out
  double noise = 1;  // pixel noise σ from neighbouring differences
};

// The contrast of the work image a rule and colour make, from a sparse sample of rows.
template <typename T>
Contrast MeasureContrast(const Frame& f, Rule rule, LaserColour colour) {
  const int width = f.work_width(), height = f.work_height();
  const int step = std::max(1, height / 96);
  std::vector<T> row(width);
  ValueHistogram values(f.max_value()), differences(f.max_value());
  RowMaker<T> maker(f, rule, colour);
  for (int y = step / 2; y < height; y += step) {
    maker.Make(y, row.data());
    for (int x = 0; x + 1 < width; x += 2) {
      values.Add(row[x]);
      differences.Add(std::abs(static_cast<int>(row[x + 1]) - static_cast<int>(row[x])));
    }
  }
  Contrast c;
  if (values.total() == 0) return c;
  c.level = values.Quantile(0.999) - values.Quantile(0.5);
  c.noise = std::max(0.5, differences.Quantile(0.5) / 0.954);
  return c;
}

// The pedestal the laser-off frame is subtracted on: four times the noise
// of the difference, which is the laser-on frame's (the laser-off frame is
// quietened as it is subtracted, RowMaker), from neighbouring values of its noisiest
// channel; at most an 8th of full scale. A difference clipped at 0 keeps
// only the positive half of the noise beside a faint stripe, which raises
// the noise measured from it, so the threshold, and biases the stripe's
// local background and its centre; a larger pedestal would show more of
// where the laser-off frame holds light the laser-on one does not (a lamp, a
// person moving between the exposures) as a slope under the stripes.
template <typename T>
int MeasurePedestal(const Frame& f) {
  const bool mosaic = f.bayer != BayerPattern::kNone;
  const int channels = f.image.channels();
  std::vector<ValueHistogram> differences(mosaic ? 4 : channels, ValueHistogram(f.max_value()));  // per channel or site
  const int step = std::max(1, f.image.rows / 64);
  const int neighbour = mosaic ? 2 : channels;  // the next value of the same channel or site
  const int stride = mosaic ? 7 : 3 * channels;  // odd in a mosaic, so both sites of a row are sampled
  const int values_per_row = f.image.cols * channels;
  for (int y = step / 2; y < f.image.rows; y += step) {
    const T* row = f.image.ptr<T>(y);
    for (int x = 0; x + neighbour + channels <= values_per_row; x += stride) {
      for (int c = 0; c < channels; ++c) {
        const int which = mosaic ? 2 * (y % 2) + x % 2 : c;
        differences[which].Add(std::abs(static_cast<int>(row[x + c + neighbour]) - static_cast<int>(row[x + c])));
      }
    }
  }
  // The noisiest channel's: |a − b| of two pixels with noise σ has median 0.954 σ.
  // In steps of a 256th of full scale, so an 8-bit frame and its 16-bit copy get the same pedestal.
  const int unit = (f.max_value() + 1) / 256;
  double noise = 0.5 * unit;
  for (const ValueHistogram& d : differences) noise = std::max(noise, d.Quantile(0.5) / 0.954);
  const int steps = static_cast<int>(std::ceil(kPedestalNoise * noise / unit));
  return std::min(steps * unit, (f.max_value() + 1) / kMaxPedestalDivisor);
}

// The room light's balance: gains that bring each channel's upper quartile
// (the lit surfaces, not the shadows) to the brightest channel's.
template <typename T>
Balance MeasureBalance(const Frame& f) {
  std::vector<ValueHistogram> values(3, ValueHistogram(f.max_value()));
  const int width = f.work_width(), height = f.work_height();
  const int step = std::max(1, height / 64);
  std::vector<T> planes(3 * static_cast<size_t>(width));
  T* bgr[3] = {planes.data(), planes.data() + width, planes.data() + 2 * width};
  for (int y = step / 2; y < height; y += step) {
    rows::GatherColours(FrameRows<T>(f.image, f.bayer, y), width, bgr[0], bgr[1], bgr[2]);
    for (int k = 0; k < 3; ++k) {
      for (int x = 0; x < width; x += 3) values[k].Add(bgr[k][x]);
    }
  }
  double level[3];
  for (int k = 0; k < 3; ++k) {
    if (values[k].total() == 0) return {};
    level[k] = std::max(1.0, values[k].Quantile(0.75));
  }
  const double top = std::max({level[0], level[1], level[2]});
  // Gains beyond 4 are noise on a dark frame, not a lamp's colour.
  auto gain = [&](double v) { return std::min(4.0, top / v); };
  return {gain(level[0]), gain(level[1]), gain(level[2])};
}

// The colours a colour or Bayer frame's laser may be, the likeliest first:
// those whose light stands out of the other two colours' (a laser's light is
// mostly its own colour), or white when none does. A white lamp, a glint or
// a stray light is bright in all three colours and counts for none of them,
// however bright: it cannot make the choice (with a laser-off frame, the
// colours of the light that came with the laser are compared).
template <typename T>
std::vector<LaserColour> CandidateColours(const Frame& f) {
  struct Candidate {
    LaserColour colour;
    Contrast contrast;
  };
  std::vector<Candidate> candidates;
  for (LaserColour c : {LaserColour::kRed, LaserColour::kGreen, LaserColour::kBlue}) {
    candidates.push_back({c, MeasureContrast<T>(f, Rule::kChromatic, c)});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.contrast.level > b.contrast.level; });
  const Candidate& best = candidates[0];
  if (best.contrast.level < kColourNoise * best.contrast.noise) return {LaserColour::kWhite};  // grey light
  // A coloured object (a hand, a red part) stands out too: every colour that does is a candidate.
  std::vector<LaserColour> out;
  for (const Candidate& c : candidates) {
    if (c.contrast.level >= kColourNoise * c.contrast.noise && c.contrast.level >= kRivalColour * best.contrast.level) out.push_back(c.colour);
  }
  return out;
}

// A bright laser saturates every channel at the line's core, so its colour
// shows only in the fringes either side, and speckle's dark grains cut into
// the chromatic profile: the profile's dips across the stripe are closed, or
// the centre falls on one fringe or grain. The closing runs across the
// stripes (down the image, or along its rows for stripes down the image) and
// only where the stripes are: in the chunks of kCloseChunk columns of a row
// whose largest value (`maxima`) stands out of the frame's, and as far as
// the closing reaches from them.
template <typename T>
void CloseStripeProfiles(const std::vector<T>& maxima, int chunks, int max_value, bool along_rows, cv::Mat* signal) {
  ValueHistogram histogram(max_value);
  for (T m : maxima) histogram.Add(m);
  const double floor = histogram.Quantile(0.5), top = histogram.Quantile(0.995);
  const T level = static_cast<T>(std::ceil(floor + kCloseLevel * (top - floor)));
  const int span = std::max(kMinCoreClosePx, (along_rows ? signal->cols : signal->rows) / kCoreCloseDivisor) | 1;
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, along_rows ? cv::Size(span, 1) : cv::Size(1, span));
  const cv::Rect all(0, 0, signal->cols, signal->rows);
  auto close = [&](int chunk, int y0, int y1) {
    cv::Rect r(chunk * kCloseChunk, y0, kCloseChunk, y1 - y0 + 1);
    r = along_rows ? cv::Rect(r.x - span, r.y, r.width + 2 * span, r.height) : cv::Rect(r.x, r.y - span, r.width, r.height + 2 * span);
    cv::Mat view = (*signal)(r & all), closed;
    cv::morphologyEx(view, closed, cv::MORPH_CLOSE, element);
    closed.copyTo(view);
  };
  for (int c = 0; c < chunks; ++c) {
    int first = -1, last = -1;  // the current run of rows that stand out; runs closer than a span are one
    for (int y = 0; y < signal->rows; ++y) {
      if (maxima[static_cast<size_t>(y) * chunks + c] < level) continue;
      if (first >= 0 && y - last > span) {
        close(c, first, last);
        first = -1;
      }
      if (first < 0) first = y;
      last = y;
    }
    if (first >= 0) close(c, first, last);
  }
}

// What the rows of a frame are made with: the room light's balance of a colour frame without a
// background, the pedestal of a frame with its laser-off frame.
template <typename T>
void MeasureFrame(Frame* f) {
  if (f->colour() && f->background.empty()) f->balance = MeasureBalance<T>(*f);
  if (f->laser_off()) f->pedestal = MeasurePedestal<T>(*f);
}

template <typename T>
LaserSignal Prepare(Frame f, LaserColour requested, bool transpose) {
  LaserSignal out;
  MeasureFrame<T>(&f);
  out.max_value = f.max_value();
  Rule rule = f.background.empty() ? Rule::kChromatic : Rule::kDifference;
  LaserColour colour = requested;
  if (!f.colour()) {
    colour = LaserColour::kWhite;
  } else if (colour == LaserColour::kAuto) {
    colour = CandidateColours<T>(f).front();
  }
  if (colour == LaserColour::kWhite) rule = Rule::kWhite;
  out.colour = colour;
  // A frame minus a model of it (never above it) is one-sided, as a difference clipped at 0 is.
  out.clipped = rule == Rule::kChromatic || (!f.background.empty() && !f.laser_off());

  const int width = f.work_width(), height = f.work_height();
  cv::Mat signal;
  if (!f.colour() && f.background.empty()) {
    signal = f.image;  // nothing to compute: never written into
  } else {
    signal.create(height, width, CV_MAKETYPE(cv::DataType<T>::depth, 1));
    RowMaker<T> maker(f, rule, colour);
    const int chunks = (width + kCloseChunk - 1) / kCloseChunk;
    std::vector<T> maxima(rule == Rule::kChromatic ? static_cast<size_t>(height) * chunks : 0);
    for (int y = 0; y < height; ++y) {
      maker.Make(y, signal.ptr<T>(y), maxima.empty() ? nullptr : &maxima[static_cast<size_t>(y) * chunks]);
    }
    if (!maxima.empty()) CloseStripeProfiles(maxima, chunks, f.max_value(), transpose, &signal);
  }
  if (f.bayer != BayerPattern::kNone) {
    out.scale = 2;
    if (colour == LaserColour::kRed || colour == LaserColour::kBlue) {
      out.site = BayerSite(f.bayer, colour).cast<double>();
    } else {
      out.site = Eigen::Vector2d(0.5, 0.5);  // green's two sites, or all colours of the cell
    }
  }
  if (transpose) {
    cv::Mat t;
    cv::transpose(signal, t);
    signal = t;
  }
  out.signal = signal;
  out.transposed = transpose;
  return out;
}

}  // namespace

std::vector<LaserColour> LaserColourCandidates(const cv::Mat& image, const cv::Mat& background, BayerPattern bayer, BackgroundKind kind) {
  if (image.empty() || (image.channels() == 1 && bayer == BayerPattern::kNone)) return {LaserColour::kWhite};
  Frame f{image, background, bayer, {}, kind};
  if (image.depth() == CV_8U) {
    MeasureFrame<uint8_t>(&f);
    return CandidateColours<uint8_t>(f);
  }
  MeasureFrame<uint16_t>(&f);
  return CandidateColours<uint16_t>(f);
}

std::string DescribeFrame(const cv::Mat& m) {
  return std::to_string(m.cols) + "×" + std::to_string(m.rows) + ", " + std::to_string(m.channels()) + " channel(s), " +
         (m.depth() == CV_8U ? "8-bit" : m.depth() == CV_16U ? "16-bit" : "other depth");
}

Eigen::Vector2d LaserSignal::ToImage(double work_x, double work_y) const {
  const Eigen::Vector2d cell = transposed ? Eigen::Vector2d(work_y, work_x) : Eigen::Vector2d(work_x, work_y);
  return site + scale * cell;
}

LaserSignal PrepareLaserSignal(const cv::Mat& image, const cv::Mat& background, LaserColour colour, BayerPattern bayer,
                               bool transpose, BackgroundKind kind) {
  if (image.empty()) throw Error("stripes: the image is empty");
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    throw Error("stripes: images must be 8- or 16-bit, got " + DescribeFrame(image));
  }
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) {
    throw Error("stripes: images must have 1, 3 or 4 channels, got " + DescribeFrame(image));
  }
  if (!background.empty() && (background.size() != image.size() || background.type() != image.type())) {
    throw Error("stripes: the laser-off image (" + DescribeFrame(background) + ") does not match the image (" + DescribeFrame(image) +
                "); both must come from the same camera settings");
  }
  if (bayer != BayerPattern::kNone) {
    if (image.channels() != 1) {
      throw Error("stripes: a Bayer (raw) frame has one channel, got " + DescribeFrame(image) + "; leave out the Bayer layout for colour frames");
    }
    if (image.cols < 4 || image.rows < 4 || image.cols % 2 || image.rows % 2) {
      throw Error("stripes: a Bayer (raw) frame needs an even width and height, got " + DescribeFrame(image));
    }
  }
  const Frame frame{image, background, bayer, {}, kind};
  return image.depth() == CV_8U ? Prepare<uint8_t>(frame, colour, transpose) : Prepare<uint16_t>(frame, colour, transpose);
}

}  // namespace monosl::stripe
