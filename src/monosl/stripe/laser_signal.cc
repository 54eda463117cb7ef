#include "monosl/stripe/laser_signal.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::stripe {
namespace {

constexpr double kColourNoise = 6.0;  // a colour's light stands out when it is this many noise σ above the frame …
constexpr double kRivalColour = 0.2;  // … and a rival colour when also this share of the brightest colour's
constexpr int kMinCoreClosePx = 5, kCoreCloseDivisor = 100;  // a saturated core this wide (px, or share of the image) is closed

std::string Describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "×" + std::to_string(m.rows) + ", " + std::to_string(m.channels()) + " channel(s), " +
         (m.depth() == CV_8U ? "8-bit" : m.depth() == CV_16U ? "16-bit" : "other depth");
}

// How a value of the work image is made from a cell's colours.
enum class Rule {
  kDifference,  // the laser colour's value minus its laser-off value
  kChromatic,   // the laser colour's value minus the brighter of the other two, the room light's colour balanced out
  kWhite,       // the mean of the three, minus their laser-off mean
};

struct Cell {
  int b = 0, g = 0, r = 0;
  int Of(LaserColour c) const { return c == LaserColour::kRed ? r : c == LaserColour::kGreen ? g : b; }
};

// Gains (×256) that make the room light grey: lamps are rarely white, and a
// warm lamp on white paper reads as a red tint everywhere.
struct Balance {
  int b = 256, g = 256, r = 256;
  Cell Apply(const Cell& c) const { return {c.b * b >> 8, c.g * g >> 8, c.r * r >> 8}; }
};

// The colours of the cells of one work row.
template <typename T>
class ColourRow {
 public:
  ColourRow(const cv::Mat& m, int y) : row_(m.ptr<T>(y)), channels_(m.channels()) {}
  Cell At(int i) const {
    const T* p = row_ + static_cast<size_t>(i) * channels_;
    return {p[0], p[1], p[2]};
  }

 private:
  const T* row_;
  int channels_;
};

template <typename T>
class BayerRow {
 public:
  BayerRow(const cv::Mat& m, int y, BayerPattern pattern)
      : rows_{m.ptr<T>(2 * y), m.ptr<T>(2 * y + 1)},
        r_(BayerSite(pattern, LaserColour::kRed)),
        g_(BayerSite(pattern, LaserColour::kGreen)),
        b_(BayerSite(pattern, LaserColour::kBlue)) {}
  Cell At(int i) const {
    const int x = 2 * i;
    const int g = (Site(x, g_.x(), g_.y()) + Site(x, 1 - g_.x(), 1 - g_.y()) + 1) / 2;
    return {Site(x, b_.x(), b_.y()), g, Site(x, r_.x(), r_.y())};
  }

 private:
  int Site(int x, int dx, int dy) const { return rows_[dy][x + dx]; }
  const T* rows_[2];
  Eigen::Vector2i r_, g_, b_;
};

template <typename T>
class MonoRow {
 public:
  MonoRow(const cv::Mat& m, int y) : row_(m.ptr<T>(y)) {}
  int At(int i) const { return row_[i]; }

 private:
  const T* row_;
};

// One work row from the laser-on cells and, for kDifference and kWhite, the laser-off ones.
template <typename T, typename Row>
void MakeRow(const Row& on, const std::optional<Row>& off, Rule rule, LaserColour colour, const Balance& balance, int width,
             int max_value, T* out) {
  for (int i = 0; i < width; ++i) {
    const Cell c = rule == Rule::kChromatic ? balance.Apply(on.At(i)) : on.At(i);
    int v;
    if (rule == Rule::kWhite) {
      v = (c.b + c.g + c.r) / 3;
      if (off) {
        const Cell d = off->At(i);
        v -= (d.b + d.g + d.r) / 3;
      }
    } else if (rule == Rule::kDifference) {
      v = c.Of(colour) - (off ? off->At(i).Of(colour) : 0);
    } else {
      const int others = colour == LaserColour::kRed ? std::max(c.g, c.b) : colour == LaserColour::kGreen ? std::max(c.r, c.b) : std::max(c.r, c.g);
      v = c.Of(colour) - others;
    }
    out[i] = static_cast<T>(std::clamp(v, 0, max_value));
  }
}

template <typename T>
void MakeMonoRow(const MonoRow<T>& on, const std::optional<MonoRow<T>>& off, int width, T* out) {
  if (!off) {
    for (int i = 0; i < width; ++i) out[i] = static_cast<T>(on.At(i));
    return;
  }
  for (int i = 0; i < width; ++i) out[i] = static_cast<T>(std::max(0, on.At(i) - off->At(i)));
}

struct Frame {
  const cv::Mat& image;
  const cv::Mat& background;
  BayerPattern bayer;
  Balance balance;
  int work_width() const { return bayer != BayerPattern::kNone ? image.cols / 2 : image.cols; }
  int work_height() const { return bayer != BayerPattern::kNone ? image.rows / 2 : image.rows; }
  bool colour() const { return image.channels() > 1 || bayer != BayerPattern::kNone; }
};

// Work row y of the frame under a rule and colour.
template <typename T>
void FrameRow(const Frame& f, int y, Rule rule, LaserColour colour, T* out) {
  const int width = f.work_width();
  const int max_value = f.image.depth() == CV_8U ? 255 : 65535;
  const bool with_off = !f.background.empty();
  if (f.bayer != BayerPattern::kNone) {
    const std::optional<BayerRow<T>> off = with_off ? std::optional<BayerRow<T>>(BayerRow<T>(f.background, y, f.bayer)) : std::nullopt;
    MakeRow<T>(BayerRow<T>(f.image, y, f.bayer), off, rule, colour, f.balance, width, max_value, out);
  } else if (f.image.channels() > 1) {
    const std::optional<ColourRow<T>> off = with_off ? std::optional<ColourRow<T>>(ColourRow<T>(f.background, y)) : std::nullopt;
    MakeRow<T>(ColourRow<T>(f.image, y), off, rule, colour, f.balance, width, max_value, out);
  } else {
    const std::optional<MonoRow<T>> off = with_off ? std::optional<MonoRow<T>>(MonoRow<T>(f.background, y)) : std::nullopt;
    MakeMonoRow<T>(MonoRow<T>(f.image, y), off, width, out);
  }
}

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
  std::vector<int> values, differences;
  for (int y = step / 2; y < height; y += step) {
    FrameRow<T>(f, y, rule, colour, row.data());
    for (int x = 0; x + 1 < width; x += 2) {
      values.push_back(row[x]);
      differences.push_back(std::abs(static_cast<int>(row[x + 1]) - static_cast<int>(row[x])));
    }
  }
  Contrast c;
  if (values.empty()) return c;
  auto quantile = [](std::vector<int>& v, double q) {
    const size_t k = static_cast<size_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return static_cast<double>(v[k]);
  };
  const double median = quantile(values, 0.5);
  c.level = quantile(values, 0.999) - median;
  c.noise = std::max(0.5, quantile(differences, 0.5) / 0.954);
  return c;
}

// The room light's balance: gains that bring each channel's upper quartile
// (the lit surfaces, not the shadows) to the brightest channel's.
template <typename T>
Balance MeasureBalance(const Frame& f) {
  std::vector<int> values[3];
  const int width = f.work_width(), height = f.work_height();
  const int step = std::max(1, height / 64);
  for (int y = step / 2; y < height; y += step) {
    for (int x = 0; x < width; x += 3) {
      const Cell c = f.bayer != BayerPattern::kNone ? BayerRow<T>(f.image, y, f.bayer).At(x) : ColourRow<T>(f.image, y).At(x);
      values[0].push_back(c.b);
      values[1].push_back(c.g);
      values[2].push_back(c.r);
    }
  }
  double level[3];
  for (int k = 0; k < 3; ++k) {
    if (values[k].empty()) return {};
    const size_t q = values[k].size() * 3 / 4;
    std::nth_element(values[k].begin(), values[k].begin() + q, values[k].end());
    level[k] = std::max(1, values[k][q]);
  }
  const double top = std::max({level[0], level[1], level[2]});
  // Gains beyond 4 are noise on a dark frame, not a lamp's colour.
  auto gain = [&](double v) { return static_cast<int>(std::lround(256.0 * std::min(4.0, top / v))); };
  return {gain(level[0]), gain(level[1]), gain(level[2])};
}

// The colours a colour or Bayer frame's laser may be, the likeliest first:
// those whose light stands out, or white when several hold it alike (with a
// laser-off image) or none stands out of the noise.
template <typename T>
std::vector<LaserColour> CandidateColours(const Frame& f, Rule rule) {
  struct Candidate {
    LaserColour colour;
    Contrast contrast;
  };
  std::vector<Candidate> candidates;
  for (LaserColour c : {LaserColour::kRed, LaserColour::kGreen, LaserColour::kBlue}) candidates.push_back({c, MeasureContrast<T>(f, rule, c)});
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.contrast.level > b.contrast.level; });
  const Candidate& best = candidates[0];
  if (best.contrast.level < kColourNoise * best.contrast.noise) return {LaserColour::kWhite};  // grey light
  if (rule == Rule::kDifference && candidates[1].contrast.level > 0.6 * best.contrast.level) return {LaserColour::kWhite};
  // A coloured object (a hand, a red part) stands out too: every colour that does is a candidate.
  std::vector<LaserColour> out;
  for (const Candidate& c : candidates) {
    if (c.contrast.level >= kColourNoise * c.contrast.noise && c.contrast.level >= kRivalColour * best.contrast.level) out.push_back(c.colour);
  }
  return out;
}

template <typename T>
LaserSignal Prepare(Frame f, LaserColour requested, bool transpose) {
  LaserSignal out;
  if (f.colour() && f.background.empty()) f.balance = MeasureBalance<T>(f);
  out.max_value = f.image.depth() == CV_8U ? 255 : 65535;
  Rule rule = f.background.empty() ? Rule::kChromatic : Rule::kDifference;
  LaserColour colour = requested;
  if (!f.colour()) {
    colour = LaserColour::kWhite;
  } else if (colour == LaserColour::kAuto) {
    colour = CandidateColours<T>(f, rule).front();
  }
  if (colour == LaserColour::kWhite) rule = Rule::kWhite;
  out.colour = colour;

  const int width = f.work_width(), height = f.work_height();
  cv::Mat signal;
  if (!f.colour() && f.background.empty()) {
    signal = f.image;  // nothing to compute: never written into
  } else {
    signal.create(height, width, CV_MAKETYPE(cv::DataType<T>::depth, 1));
    for (int y = 0; y < height; ++y) FrameRow<T>(f, y, rule, colour, signal.ptr<T>(y));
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
  if (rule == Rule::kChromatic) {
    // A bright laser saturates every channel at the line's core, so its colour
    // shows only in the fringes either side: close the dip across the stripe
    // (down the work image's columns), or the centre falls on one fringe.
    const int span = std::max(kMinCoreClosePx, signal.rows / kCoreCloseDivisor) | 1;
    cv::morphologyEx(signal, signal, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, span)));
  }
  out.signal = signal;
  out.transposed = transpose;
  return out;
}

}  // namespace

std::vector<LaserColour> LaserColourCandidates(const cv::Mat& image, const cv::Mat& background, BayerPattern bayer) {
  if (image.empty() || (image.channels() == 1 && bayer == BayerPattern::kNone)) return {LaserColour::kWhite};
  Frame f{image, background, bayer, {}};
  const Rule rule = background.empty() ? Rule::kChromatic : Rule::kDifference;
  if (image.depth() == CV_8U) {
    if (rule == Rule::kChromatic) f.balance = MeasureBalance<uint8_t>(f);
    return CandidateColours<uint8_t>(f, rule);
  }
  if (rule == Rule::kChromatic) f.balance = MeasureBalance<uint16_t>(f);
  return CandidateColours<uint16_t>(f, rule);
}

Eigen::Vector2d LaserSignal::ToImage(double work_x, double work_y) const {
  const Eigen::Vector2d cell = transposed ? Eigen::Vector2d(work_y, work_x) : Eigen::Vector2d(work_x, work_y);
  return site + scale * cell;
}

LaserSignal PrepareLaserSignal(const cv::Mat& image, const cv::Mat& background, LaserColour colour, BayerPattern bayer,
                               bool transpose) {
  if (image.empty()) throw Error("stripes: the image is empty");
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    throw Error("stripes: images must be 8- or 16-bit, got " + Describe(image));
  }
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) {
    throw Error("stripes: images must have 1, 3 or 4 channels, got " + Describe(image));
  }
  if (!background.empty() && (background.size() != image.size() || background.type() != image.type())) {
    throw Error("stripes: the laser-off image (" + Describe(background) + ") does not match the image (" + Describe(image) +
                "); both must come from the same camera settings");
  }
  if (bayer != BayerPattern::kNone) {
    if (image.channels() != 1) {
      throw Error("stripes: a Bayer (raw) frame has one channel, got " + Describe(image) + "; leave out the Bayer layout for colour frames");
    }
    if (image.cols < 4 || image.rows < 4 || image.cols % 2 || image.rows % 2) {
      throw Error("stripes: a Bayer (raw) frame needs an even width and height, got " + Describe(image));
    }
  }
  const Frame frame{image, background, bayer, {}};
  return image.depth() == CV_8U ? Prepare<uint8_t>(frame, colour, transpose) : Prepare<uint16_t>(frame, colour, transpose);
}

}  // namespace monosl::stripe
