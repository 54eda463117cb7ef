#include "monosl/testing/photo_composite.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "monosl/core/error.h"

namespace monosl::testing {
namespace {

using nlohmann::json;

constexpr double kExpectedVisible = 0.5;  // a round object with this share of its rim in view is to be found
constexpr int kRimSamples = 360;

// The random draws behind an image. Each draw is its own statement (or an
// initialiser of its own): the order in which a call's arguments are
// evaluated is the compiler's choice, and a seed must give the same image
// on every build.
class Draw {
 public:
  explicit Draw(uint64_t seed) : engine_(seed * 0x2545F4914F6CDD1Dull + 0x1234567ull) {}
  double Uniform(double low = 0.0, double high = 1.0) { return std::uniform_real_distribution<double>(low, high)(engine_); }
  double Normal() { return std::normal_distribution<double>(0.0, 1.0)(engine_); }
  bool Chance(double p) { return Uniform() < p; }
  int Integer(int low, int high) { return std::uniform_int_distribution<int>(low, high)(engine_); }
  uint64_t Seed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// A colour from hue (degrees), saturation and value (0…1), as BGR in 0…1.
cv::Vec3f FromHsv(double hue_deg, double saturation, double value) {
  cv::Mat3f pixel(1, 1, cv::Vec3f(static_cast<float>(std::fmod(hue_deg + 720.0, 360.0)), static_cast<float>(saturation),
                                  static_cast<float>(value)));
  cv::cvtColor(pixel, pixel, cv::COLOR_HSV2BGR);
  return pixel(0, 0);
}

double Luminance(const cv::Vec3f& bgr) { return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2]; }

// A plane wave of printed texture: brightness × (1 + amplitude · sin(k·q + phase)).
struct Wave {
  cv::Point2d k;
  double phase = 0, amplitude = 0;
};

// One thing painted over the picture.
struct Layer {
  enum class Kind { kBall, kDisc, kRectangle };
  Kind kind = Kind::kDisc;
  cv::Point2d centre;
  double a = 1, b = 1;  // half-axes (disc: a = b for a round one), or half length and half width
  double angle = 0;     // of the first axis from image x, towards y (rad)
  cv::Vec3f colour{1, 1, 1};
  // Balls: Lambertian with ambient light and a Blinn highlight.
  cv::Vec3d light{0, 0, 1};
  double ambient = 0.3, specular = 0.0, shininess = 30.0;
  // Flat things: a gradient of the light across them and printed texture.
  cv::Point2d gradient{0, 0};
  std::vector<Wave> texture;
  bool band = false;  // a printed band across it
  double band_offset = 0, band_half_width = 0, band_angle = 0;
  cv::Vec3f band_colour{0, 0, 0};
  cv::Point2d motion{0, 0};  // the way it travels while the shutter is open, centred on `centre`

  // Whether point p (with the layer shifted by `shift`) is inside, and its colour there.
  bool Shade(const cv::Point2d& p, cv::Vec3f* out) const {
    const cv::Point2d d = p - centre;
    const double c = std::cos(angle), s = std::sin(angle);
    const double u = (c * d.x + s * d.y) / a, v = (-s * d.x + c * d.y) / b;
    if (kind == Kind::kRectangle ? (std::abs(u) > 1 || std::abs(v) > 1) : (u * u + v * v > 1)) return false;
    if (kind == Kind::kBall) {
      const double x = d.x / a, y = d.y / a, z = std::sqrt(std::max(0.0, 1 - x * x - y * y));
      const cv::Vec3d n(x, y, z);
      const double lambert = std::max(0.0, n.dot(light));
      cv::Vec3d half = light + cv::Vec3d(0, 0, 1);
      half /= cv::norm(half);
      const double highlight = specular * std::pow(std::max(0.0, n.dot(half)), shininess);
      const double level = ambient + (1 - ambient) * lambert;
      for (int ch = 0; ch < 3; ++ch) (*out)[ch] = static_cast<float>(colour[ch] * level + highlight);
      return true;
    }
    double level = 1 + gradient.x * u + gradient.y * v;
    for (const Wave& w : texture) level *= 1 + w.amplitude * std::sin(w.k.x * d.x + w.k.y * d.y + w.phase);
    cv::Vec3f base = colour;
    if (band) {
      const double across = -std::sin(band_angle) * d.x + std::cos(band_angle) * d.y;
      if (std::abs(across - band_offset) <= band_half_width) base = band_colour;
    }
    *out = base * static_cast<float>(level);
    return true;
  }

  bool Inside(const cv::Point2d& p) const {
    cv::Vec3f ignored;
    return Shade(p, &ignored);
  }

  cv::Point2d RimPoint(double t) const {
    const double c = std::cos(angle), s = std::sin(angle);
    const double x = a * std::cos(t), y = b * std::sin(t);
    return centre + cv::Point2d(c * x - s * y, s * x + c * y);
  }

  cv::Rect Bounds() const {
    const double c = std::abs(std::cos(angle)), s = std::abs(std::sin(angle));
    double ex, ey;
    if (kind == Kind::kRectangle) {
      ex = a * c + b * s;
      ey = a * s + b * c;
    } else {
      ex = std::sqrt(a * a * c * c + b * b * s * s);
      ey = std::sqrt(a * a * s * s + b * b * c * c);
    }
    ex += 0.5 * std::abs(motion.x) + 2;
    ey += 0.5 * std::abs(motion.y) + 2;
    return cv::Rect(static_cast<int>(std::floor(centre.x - ex)), static_cast<int>(std::floor(centre.y - ey)),
                    static_cast<int>(std::ceil(2 * ex)) + 2, static_cast<int>(std::ceil(2 * ey)) + 2);
  }
};

// Paints a layer over a CV_32FC3 canvas: 16 samples a pixel, each at its own
// place in the pixel and its own moment of the exposure (motion blur).
void Paint(cv::Mat3f& canvas, const Layer& layer) {
  const cv::Rect box = layer.Bounds() & cv::Rect(0, 0, canvas.cols, canvas.rows);
  constexpr int kSide = 4, kSamples = kSide * kSide;
  for (int y = box.y; y < box.y + box.height; ++y) {
    cv::Vec3f* row = canvas.ptr<cv::Vec3f>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      int inside = 0;
      cv::Vec3f sum(0, 0, 0), colour;
      for (int k = 0; k < kSamples; ++k) {
        const double sx = ((k % kSide) + 0.5) / kSide - 0.5, sy = ((k / kSide) + 0.5) / kSide - 0.5;
        const double moment = ((k * 7) % kSamples + 0.5) / kSamples - 0.5;  // decorrelated from the sample's place
        const cv::Point2d p(x + sx - moment * layer.motion.x, y + sy - moment * layer.motion.y);
        if (layer.Shade(p, &colour)) {
          sum += colour;
          ++inside;
        }
      }
      if (inside == 0) continue;
      const float coverage = static_cast<float>(inside) / kSamples;
      row[x] = row[x] * (1 - coverage) + sum / static_cast<float>(kSamples);
    }
  }
}

// Share of a round layer's rim inside the image and under none of `over`.
double VisibleRim(const Layer& round, const std::vector<const Layer*>& over, cv::Size size) {
  int visible = 0;
  for (int i = 0; i < kRimSamples; ++i) {
    const cv::Point2d p = round.RimPoint(2 * M_PI * i / kRimSamples);
    if (p.x < 0 || p.y < 0 || p.x > size.width - 1 || p.y > size.height - 1) continue;
    if (std::none_of(over.begin(), over.end(), [&](const Layer* l) { return l->Inside(p); })) ++visible;
  }
  return static_cast<double>(visible) / kRimSamples;
}

// The photograph scaled by up to 1.6 beyond filling the frame, cropped at random, maybe mirrored.
cv::Mat3f Background(const cv::Mat& photo, cv::Size size, Draw& draw) {
  if (photo.empty() || photo.type() != CV_8UC3) throw Error("photo composite: the photograph must be an 8-bit colour image");
  const double fill = std::max(static_cast<double>(size.width) / photo.cols, static_cast<double>(size.height) / photo.rows);
  const double scale = fill * draw.Uniform(1.0, 1.6);
  cv::Mat scaled;
  cv::resize(photo, scaled, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const int x = draw.Integer(0, std::max(0, scaled.cols - size.width)), y = draw.Integer(0, std::max(0, scaled.rows - size.height));
  cv::Mat crop = scaled(cv::Rect(x, y, std::min(size.width, scaled.cols), std::min(size.height, scaled.rows)));
  if (crop.size() != size) cv::resize(crop, crop, size);
  if (draw.Chance(0.5)) cv::flip(crop, crop, 1);
  cv::Mat3f out;
  crop.convertTo(out, CV_32FC3, 1.0 / 255.0);
  return out;
}

cv::Vec3f RandomColour(Draw& draw) {
  const double value = draw.Uniform(0.15, 1.0), saturation = draw.Uniform(0.25, 1.0), hue = draw.Uniform(0, 360);
  return FromHsv(hue, saturation, value);
}

// Mean brightness of the canvas in the ring just outside a circle.
double RingLuminance(const cv::Mat3f& canvas, const cv::Point2d& centre, double r) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 72; ++i) {
    const double t = 2 * M_PI * i / 72;
    for (double rho : {1.12, 1.3}) {
      const int x = static_cast<int>(std::lround(centre.x + rho * r * std::cos(t)));
      const int y = static_cast<int>(std::lround(centre.y + rho * r * std::sin(t)));
      if (x < 0 || y < 0 || x >= canvas.cols || y >= canvas.rows) continue;
      sum += Luminance(canvas(y, x));
      ++n;
    }
  }
  return n ? sum / n : 0.5;
}

// A colour whose brightness differs from `around` by at least `contrast`
// (brightness of a ball: its colour at the average of its shading).
cv::Vec3f ContrastingColour(Draw& draw, double around, double contrast, double brightness_factor) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const cv::Vec3f c = RandomColour(draw);
    if (std::abs(Luminance(c) * brightness_factor - around) >= contrast) return c;
  }
  return around > 0.5 ? cv::Vec3f(0.05f, 0.05f, 0.05f) : cv::Vec3f(0.95f, 0.95f, 0.95f);
}

void AddPrint(Layer* l, Draw& draw, double size) {
  const double gy = draw.Uniform(-0.12, 0.12), gx = draw.Uniform(-0.12, 0.12);
  l->gradient = cv::Point2d(gx, gy);
  const int waves = draw.Integer(0, 3);
  for (int i = 0; i < waves; ++i) {
    const double wavelength = size * draw.Uniform(0.3, 1.2), direction = draw.Uniform(0, M_PI);
    l->texture.push_back({cv::Point2d(2 * M_PI / wavelength * std::cos(direction), 2 * M_PI / wavelength * std::sin(direction)),
                          draw.Uniform(0, 2 * M_PI), draw.Uniform(0.02, 0.08)});
  }
}

Layer Ball(const cv::Point2d& centre, double r, const cv::Vec3f& colour, Draw& draw) {
  Layer l;
  l.kind = Layer::Kind::kBall;
  l.centre = centre;
  l.a = l.b = r;
  l.colour = colour;
  const double tilt = draw.Uniform(15, 60) * M_PI / 180, azimuth = draw.Uniform(0, 2 * M_PI);
  l.light = cv::Vec3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  l.ambient = draw.Uniform(0.3, 0.55);
  l.specular = draw.Chance(0.6) ? draw.Uniform(0.1, 0.45) : 0.0;
  l.shininess = draw.Uniform(15, 60);
  return l;
}

Layer Disc(const cv::Point2d& centre, double a, double b, double angle, const cv::Vec3f& colour, Draw& draw) {
  Layer l;
  l.kind = Layer::Kind::kDisc;
  l.centre = centre;
  l.a = a;
  l.b = b;
  l.angle = angle;
  l.colour = colour;
  AddPrint(&l, draw, a);
  if (draw.Chance(0.3)) {  // a printed band across the disc
    l.band = true;
    l.band_angle = draw.Uniform(0, M_PI);
    l.band_offset = draw.Uniform(-0.5, 0.5) * b;
    l.band_half_width = draw.Uniform(0.08, 0.2) * b;
    l.band_colour = RandomColour(draw);
  }
  return l;
}

Layer Rectangle(const cv::Point2d& centre, double half_length, double half_width, double angle, const cv::Vec3f& colour, Draw& draw) {
  Layer l;
  l.kind = Layer::Kind::kRectangle;
  l.centre = centre;
  l.a = half_length;
  l.b = half_width;
  l.angle = angle;
  l.colour = colour;
  AddPrint(&l, draw, std::max(half_length, 4.0));
  return l;
}

// Coloured rectangles (blocky) and bars (long and thin) anywhere.
void AddClutter(std::vector<Layer>* layers, cv::Size size, int rectangles, int bars, Draw& draw) {
  for (int k = 0; k < rectangles + bars; ++k) {
    const bool bar = k >= rectangles;
    const double y = draw.Uniform(0, size.height), x = draw.Uniform(0, size.width);
    const cv::Point2d centre(x, y);
    const double length = bar ? draw.Uniform(40, 160) : draw.Uniform(6, 50), width = bar ? draw.Uniform(1.5, 6) : draw.Uniform(4, 35);
    const cv::Vec3f colour = RandomColour(draw);
    layers->push_back(Rectangle(centre, length, width, draw.Uniform(0, M_PI), colour, draw));
  }
}

// Clutter behind a round object with an edge running into its rim.
Layer TouchingClutter(const cv::Point2d& centre, double r, Draw& draw) {
  const double direction = draw.Uniform(0, 2 * M_PI);
  const bool bar = draw.Chance(0.5);
  const double length = bar ? draw.Uniform(1.5, 4) * r : draw.Uniform(0.6, 1.5) * r, width = bar ? draw.Uniform(1.5, 5) : draw.Uniform(0.4, 1.0) * r;
  // Its centre lies outside the object, a little more than its half length away, so it reaches under the rim.
  const double along = draw.Uniform(0.6, 1.0), beyond = draw.Uniform(0.2, 0.9);
  const double reach = length * along + r * beyond;
  const cv::Point2d at = centre + reach * cv::Point2d(std::cos(direction), std::sin(direction));
  const cv::Vec3f colour = RandomColour(draw);
  return Rectangle(at, length, width, direction + draw.Uniform(-0.4, 0.4), colour, draw);
}

// A rectangle or bar in front of a round object covering a share of its rim
// no larger than `max_cover`; none when the draws keep covering more.
std::optional<Layer> Occluder(const Layer& round, double max_cover, Draw& draw) {
  for (int attempt = 0; attempt < 30; ++attempt) {
    const double share = draw.Uniform(0.05, max_cover), direction = draw.Uniform(0, 2 * M_PI);
    const cv::Point2d normal(std::cos(direction), std::sin(direction));
    Layer l;
    if (draw.Chance(0.6)) {
      // A half-plane edge at distance d from the centre hides acos(d/r)/π of the rim.
      const double d = round.a * std::cos(M_PI * share);
      const double depth = draw.Uniform(0.8, 2.0) * round.a;
      const cv::Vec3f colour = RandomColour(draw);
      l = Rectangle(round.centre + normal * (d + depth), depth, draw.Uniform(1.2, 2.0) * round.a, direction, colour, draw);
    } else {
      // A bar across the rim.
      const double width = draw.Uniform(2, std::max(2.5, 0.25 * round.a));
      const double d = round.a * std::cos(M_PI * share) + width;
      const cv::Vec3f colour = RandomColour(draw);
      l = Rectangle(round.centre + normal * d, draw.Uniform(1.5, 3.0) * round.a, width, direction + M_PI / 2, colour, draw);
    }
    const double cover = 1.0 - VisibleRim(round, {&l}, cv::Size(1 << 20, 1 << 20));
    if (cover > 0.01 && cover <= max_cover) return l;
  }
  return std::nullopt;
}

// The light: dimmed, tinted, with a gentle gradient across the frame.
struct Light {
  double level = 1.0;
  cv::Vec3f tint{1, 1, 1};
  cv::Point2d gradient{0, 0};  // relative change from the centre to the frame's edge
};

void Illuminate(cv::Mat3f& canvas, const Light& light) {
  const double cx = 0.5 * canvas.cols, cy = 0.5 * canvas.rows;
  for (int y = 0; y < canvas.rows; ++y) {
    cv::Vec3f* row = canvas.ptr<cv::Vec3f>(y);
    for (int x = 0; x < canvas.cols; ++x) {
      const double local = light.level * (1 + light.gradient.x * (x - cx) / cx + light.gradient.y * (y - cy) / cy);
      for (int c = 0; c < 3; ++c) row[x][c] *= static_cast<float>(local * light.tint[c]);
    }
  }
}

struct Camera {
  double blur_sigma = 0.7, noise_sigma = 2.0;
  double shake_px = 0, shake_angle = 0;  // camera motion during the exposure
  int jpeg_quality = 0;
};

cv::Mat Expose(cv::Mat3f canvas, const Camera& camera, uint64_t seed) {
  if (camera.shake_px >= 1) {
    const int size = static_cast<int>(std::ceil(camera.shake_px)) | 1;
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const cv::Point2d half(0.5 * (size - 1), 0.5 * (size - 1));
    const cv::Point2d d(0.5 * camera.shake_px * std::cos(camera.shake_angle), 0.5 * camera.shake_px * std::sin(camera.shake_angle));
    cv::line(kernel, cv::Point(cvRound(half.x - d.x), cvRound(half.y - d.y)), cv::Point(cvRound(half.x + d.x), cvRound(half.y + d.y)),
             cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(canvas, canvas, -1, kernel);
  }
  if (camera.blur_sigma > 0) cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), camera.blur_sigma);
  cv::Mat noise(canvas.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, camera.noise_sigma / 255.0);
  canvas += noise;
  cv::Mat out;
  canvas.convertTo(out, CV_8UC3, 255.0);
  if (camera.jpeg_quality > 0) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, camera.jpeg_quality});
    out = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  return out;
}

bool ClearOf(const std::vector<Layer>& placed, const cv::Point2d& centre, double r, double gap) {
  return std::all_of(placed.begin(), placed.end(), [&](const Layer& l) { return cv::norm(l.centre - centre) > std::max(l.a, l.b) + r + gap; });
}

}  // namespace

std::vector<std::string> PhotoFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".jpg") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string OpenCvSamplePhotoFolder() { return "/usr/share/doc/opencv-doc/examples/data"; }

CompositeImage ComposeStill(const cv::Mat& photo, const CompositeStillOptions& o, uint64_t seed) {
  Draw draw(seed);
  cv::Mat3f canvas = Background(photo, o.size, draw);
  std::vector<Layer> behind;
  AddClutter(&behind, o.size, o.rectangles, o.bars, draw);
  // Round objects and ellipses, apart from each other and inside the frame.
  std::vector<Layer> round, ellipses;
  std::vector<Layer> placed;
  const int wanted = o.round_objects + o.ellipses;
  for (int attempt = 0; static_cast<int>(placed.size()) < wanted && attempt < 3000; ++attempt) {
    const bool rounds_done = static_cast<int>(round.size()) >= o.round_objects;
    const bool is_ellipse = static_cast<int>(ellipses.size()) < o.ellipses && (rounds_done || draw.Chance(0.3));
    // Radii drawn evenly on a log scale: as many small objects as large.
    const double r = std::exp(draw.Uniform(std::log(o.radius_px.first), std::log(o.radius_px.second)));
    const double y = draw.Uniform(r + 3, o.size.height - r - 3), x = draw.Uniform(r + 3, o.size.width - r - 3);
    const cv::Point2d centre(x, y);
    if (centre.x < r + 2 || centre.y < r + 2 || !ClearOf(placed, centre, r, 4)) continue;
    Layer l;
    l.centre = centre;
    l.a = l.b = r;
    placed.push_back(l);
    (is_ellipse ? ellipses : round).push_back(l);
  }
  // Clutter reaching under a third of the round objects.
  for (const Layer& r : round) {
    if (draw.Chance(0.35)) behind.push_back(TouchingClutter(r.centre, r.a, draw));
  }
  for (const Layer& l : behind) Paint(canvas, l);
  std::vector<Layer> objects;
  for (const Layer& placeholder : round) {
    const double r = placeholder.a;
    const bool ball = draw.Chance(o.ball_share);
    const double around = RingLuminance(canvas, placeholder.centre, r);
    if (ball) {
      Layer b = Ball(placeholder.centre, r, cv::Vec3f(), draw);
      b.colour = ContrastingColour(draw, around, 0.15, b.ambient + 0.4 * (1 - b.ambient));
      objects.push_back(b);
    } else {
      objects.push_back(Disc(placeholder.centre, r, r, 0, ContrastingColour(draw, around, 0.15, 1.0), draw));
    }
  }
  const size_t first_ellipse = objects.size();
  for (const Layer& placeholder : ellipses) {
    const double ratio = draw.Uniform(o.ellipse_ratio.first, o.ellipse_ratio.second);
    const double around = RingLuminance(canvas, placeholder.centre, placeholder.a);
    objects.push_back(Disc(placeholder.centre, placeholder.a, ratio * placeholder.a, draw.Uniform(0, M_PI),
                           ContrastingColour(draw, around, 0.15, 1.0), draw));
  }
  for (const Layer& l : objects) Paint(canvas, l);
  // Occluders in front of some round objects.
  std::vector<Layer> front;
  for (size_t i = 0; i < first_ellipse; ++i) {
    if (!draw.Chance(o.occluded)) continue;
    if (std::optional<Layer> l = Occluder(objects[i], o.max_cover, draw)) front.push_back(*l);
  }
  for (const Layer& l : front) Paint(canvas, l);

  Light light;
  if (draw.Chance(o.dimmed)) light.level = draw.Uniform(0.35, 0.7);
  if (draw.Chance(o.cast)) {
    const float red = static_cast<float>(draw.Uniform(0.65, 1.35)), green = static_cast<float>(draw.Uniform(0.8, 1.2)),
                blue = static_cast<float>(draw.Uniform(0.65, 1.35));
    const cv::Vec3f tint(blue, green, red);
    light.tint = tint / static_cast<float>((tint[0] + tint[1] + tint[2]) / 3.0);
  }
  const double gy = draw.Uniform(-0.15, 0.15), gx = draw.Uniform(-0.15, 0.15);
  light.gradient = cv::Point2d(gx, gy);
  Illuminate(canvas, light);
  Camera camera;
  camera.blur_sigma = draw.Uniform(0.4, 1.1);
  camera.noise_sigma = draw.Uniform(1.0, 4.0);
  if (draw.Chance(o.shaken)) {
    camera.shake_px = draw.Uniform(3, 7);
    camera.shake_angle = draw.Uniform(0, M_PI);
  }
  if (draw.Chance(o.compressed)) camera.jpeg_quality = draw.Integer(60, 95);

  CompositeImage out;
  out.image = Expose(canvas, camera, draw.Seed());
  json circles = json::array(), not_circles = json::array();
  std::vector<const Layer*> over;
  for (const Layer& l : front) over.push_back(&l);
  for (size_t i = 0; i < first_ellipse; ++i) {
    const Layer& l = objects[i];
    const double visible = VisibleRim(l, over, o.size);
    circles.push_back({{"x", l.centre.x}, {"y", l.centre.y}, {"r", l.a}, {"visible", visible}, {"expected", visible >= kExpectedVisible},
                       {"kind", l.kind == Layer::Kind::kBall ? "ball" : "disc"}});
  }
  for (size_t i = first_ellipse; i < objects.size(); ++i) {
    const Layer& l = objects[i];
    not_circles.push_back({{"x", l.centre.x}, {"y", l.centre.y}, {"a", l.a}, {"b", l.b}, {"angle_deg", l.angle * 180 / M_PI}});
  }
  out.truth = {{"circles", circles}, {"ellipses", not_circles},
               {"light", {{"level", light.level}, {"tint_bgr", {light.tint[0], light.tint[1], light.tint[2]}}}},
               {"camera", {{"blur_sigma_px", camera.blur_sigma}, {"noise_sigma", camera.noise_sigma}, {"shake_px", camera.shake_px},
                           {"jpeg_quality", camera.jpeg_quality}}},
               {"expected_rule", "a round object is expected to be found when at least half of its rim is in view"}};
  return out;
}

namespace {

// A smooth path over the frame: two sinusoids per axis, scaled in time so
// that its fastest step is `top_speed` px a frame.
std::vector<cv::Point2d> SmoothPath(cv::Size size, double margin, int frames, double top_speed, Draw& draw) {
  const double wx = 0.5 * size.width - margin, wy = 0.5 * size.height - margin;
  const double ax = draw.Uniform(0.55, 0.8), ay = draw.Uniform(0.55, 0.8);
  const double fx = draw.Uniform(0.8, 1.3), fy = draw.Uniform(0.8, 1.3), gx = draw.Uniform(1.8, 2.9), gy = draw.Uniform(1.8, 2.9);
  const double px = draw.Uniform(0, 2 * M_PI), py = draw.Uniform(0, 2 * M_PI), qx = draw.Uniform(0, 2 * M_PI), qy = draw.Uniform(0, 2 * M_PI);
  auto at = [&](double t) {
    return cv::Point2d(0.5 * size.width + wx * (ax * std::sin(fx * t + px) + (1 - ax) * std::sin(gx * t + qx)),
                       0.5 * size.height + wy * (ay * std::sin(fy * t + py) + (1 - ay) * std::sin(gy * t + qy)));
  };
  double fastest = 0;
  for (int k = 1; k < 1000; ++k) fastest = std::max(fastest, cv::norm(at(0.01 * k) - at(0.01 * (k - 1))) / 0.01);
  const double dt = top_speed * draw.Uniform(0.75, 1.0) / fastest;
  std::vector<cv::Point2d> path;
  for (int k = 0; k <= frames; ++k) path.push_back(at(dt * k));
  return path;
}

struct Occlusion {
  int first = 0, frames = 0;
  double speed = 6, half_across = 0, half_along = 0, direction = 0;
  cv::Vec3f grey;
  double Middle() const { return first + 0.5 * (frames - 1); }
};

// The board's layer in frame k, if it is near enough the target to be drawn.
std::optional<Layer> BoardAt(const Occlusion& o, const cv::Point2d& target, const cv::Point2d& step, int k, double r, double shutter) {
  const double along = o.speed * (k - o.Middle());
  if (std::abs(along) > o.half_along + 4 * r) return std::nullopt;
  const cv::Point2d d(std::cos(o.direction), std::sin(o.direction));
  Layer l;
  l.kind = Layer::Kind::kRectangle;
  l.centre = target + along * d;
  l.a = o.half_along;
  l.b = o.half_across;
  l.angle = o.direction;
  l.colour = o.grey;
  l.gradient = cv::Point2d(0.05, -0.04);
  l.motion = shutter * (step + o.speed * d);
  return l;
}

}  // namespace

CompositeSequence ComposeSequence(const cv::Mat& photo, const CompositeSequenceOptions& o, uint64_t seed) {
  if (o.frames < 2 || o.frames > 100000) throw Error("photo composite: a sequence needs 2…100000 frames");
  Draw draw(seed);
  cv::Mat3f background = Background(photo, o.size, draw);
  const double r = draw.Uniform(o.radius_px.first, o.radius_px.second);
  const double yellow_value = draw.Uniform(0.85, 0.97), yellow_saturation = draw.Uniform(0.8, 0.95), yellow_hue = draw.Uniform(50, 58);
  const cv::Vec3f yellow = FromHsv(yellow_hue, yellow_saturation, yellow_value);
  // Still clutter and distractors of other colours.
  std::vector<Layer> still;
  AddClutter(&still, o.size, o.rectangles, o.bars, draw);
  json distractors = json::array();
  for (int k = 0; k < o.distractors; ++k) {
    const double dr = r * draw.Uniform(0.6, 1.4);
    const double y = draw.Uniform(dr, o.size.height - dr), x = draw.Uniform(dr, o.size.width - dr);
    const cv::Point2d centre(x, y);
    const double side = draw.Chance(0.5) ? 1 : -1;
    const double hue = 54 + side * draw.Uniform(60, 180);  // at least 60° from yellow
    cv::Vec3f colour;
    if (k % 5 == 4) {
      colour = FromHsv(0, 0, draw.Uniform(0.6, 0.95));
    } else {
      const double value = draw.Uniform(0.4, 0.95), saturation = draw.Uniform(0.5, 0.95);
      colour = FromHsv(hue, saturation, value);
    }
    still.push_back(draw.Chance(0.5) ? Ball(centre, dr, colour, draw) : Disc(centre, dr, dr, 0, colour, draw));
    distractors.push_back({{"x", centre.x}, {"y", centre.y}, {"r", dr}});
  }
  for (const Layer& l : still) Paint(background, l);

  const std::vector<cv::Point2d> path = SmoothPath(o.size, r + 6, o.frames, o.top_speed_px, draw);
  // The target: a shaded ball, or a flat disc when it turns away.
  Layer target = o.slant ? Disc(path[0], r, r, draw.Uniform(0, M_PI), yellow, draw) : Ball(path[0], r, yellow, draw);
  target.band = false;
  // Occlusions spread over the sequence, one per slot.
  std::vector<Occlusion> occlusions;
  const int slot = (o.frames - 20) / std::max(1, o.occlusions);
  for (int k = 0; k < o.occlusions; ++k) {
    Occlusion oc;
    oc.frames = draw.Integer(o.occlusion_frames.first, o.occlusion_frames.second);
    oc.speed = draw.Uniform(5, 9);
    oc.first = 12 + k * slot + draw.Integer(0, std::max(0, slot - oc.frames - 2 * static_cast<int>(std::ceil(2 * r / oc.speed)) - 4)) +
               static_cast<int>(std::ceil(2 * r / oc.speed));
    oc.half_along = r + 1.0 + 0.5 * oc.speed * (oc.frames - 1) + 0.5;
    oc.half_across = r * draw.Uniform(1.5, 2.5);
    oc.direction = draw.Uniform(0, 2 * M_PI);
    const float grey = static_cast<float>(draw.Uniform(0.3, 0.6));
    oc.grey = cv::Vec3f(grey, grey, grey);
    occlusions.push_back(oc);
  }
  // Dimming under a blue cast: 50 frames at 35 %, with short ramps.
  const int dim_first = draw.Integer(20, std::max(20, o.frames - 70));
  const float blue_red = static_cast<float>(draw.Uniform(0.5, 0.7)), blue_green = static_cast<float>(draw.Uniform(0.85, 1.0)),
              blue_blue = static_cast<float>(draw.Uniform(1.3, 1.5));
  const cv::Vec3f blue(blue_blue, blue_green, blue_red);
  // Turning away: the axis ratio falls from 1 to 0.55 and back.
  const int turn_first = draw.Integer(15, std::max(15, o.frames - 110)), turn_ramp = draw.Integer(25, 35), turn_hold = draw.Integer(15, 30);
  auto axis_ratio = [&](int k) {
    if (!o.slant) return 1.0;
    const double t = k - turn_first;
    if (t <= 0 || t >= 2 * turn_ramp + turn_hold) return 1.0;
    const double depth = t < turn_ramp ? 0.5 - 0.5 * std::cos(M_PI * t / turn_ramp)
                         : t < turn_ramp + turn_hold ? 1.0
                                                     : 0.5 + 0.5 * std::cos(M_PI * (t - turn_ramp - turn_hold) / turn_ramp);
    return 1.0 - 0.45 * depth;
  };
  // Lookalikes: the target's hue turned by 10–20°, size and brightness within 15 %.
  struct Lookalike {
    Layer layer;
    std::vector<cv::Point2d> path;
    bool in_front = false;
  };
  std::vector<Lookalike> lookalikes;
  auto lookalike_colour = [&] {
    cv::Mat3f pixel(1, 1, yellow);
    cv::cvtColor(pixel, pixel, cv::COLOR_BGR2HSV);
    const cv::Vec3f hsv = pixel(0, 0);
    const double value = std::clamp(hsv[2] * draw.Uniform(0.85, 1.05), 0.0, 1.0);
    const double saturation = std::clamp(hsv[1] * draw.Uniform(0.85, 1.1), 0.0, 1.0);
    const double side = draw.Chance(0.5) ? 1 : -1;
    return FromHsv(hsv[0] + side * draw.Uniform(10, 20), saturation, value);
  };
  for (int k = 0; k < o.lookalikes; ++k) {
    Lookalike l;
    const cv::Vec3f colour = lookalike_colour();
    l.layer = Ball(path[0], r * draw.Uniform(0.85, 1.15), colour, draw);
    l.path = SmoothPath(o.size, l.layer.a + 6, o.frames, o.top_speed_px * draw.Uniform(0.6, 1.0), draw);
    l.in_front = draw.Chance(0.5);
    lookalikes.push_back(l);
  }
  if (o.takeover && !occlusions.empty()) {
    // Through the hidden target's place in the middle of an occlusion, in front of the board.
    const Occlusion& oc = occlusions[occlusions.size() / 2];
    Lookalike l;
    const cv::Vec3f colour = lookalike_colour();
    l.layer = Ball(path[0], r * draw.Uniform(0.9, 1.1), colour, draw);
    const cv::Point2d hidden = path[static_cast<int>(std::lround(oc.Middle()))];
    const double speed = draw.Uniform(2.5, 5), direction = draw.Uniform(0, 2 * M_PI);
    for (int k = 0; k <= o.frames; ++k) {
      l.path.push_back(hidden + speed * (k - oc.Middle()) * cv::Point2d(std::cos(direction), std::sin(direction)));
    }
    l.in_front = true;
    lookalikes.push_back(l);
  }

  Camera camera;
  camera.blur_sigma = draw.Uniform(0.5, 0.9);
  camera.noise_sigma = draw.Uniform(1.5, 3.0);
  camera.jpeg_quality = draw.Chance(0.5) ? draw.Integer(75, 92) : 0;
  const double gy = draw.Uniform(-0.1, 0.1), gx = draw.Uniform(-0.1, 0.1);
  const cv::Point2d gradient(gx, gy);

  CompositeSequence out;
  json frames = json::array();
  std::vector<bool> hidden(o.frames, false);
  for (int k = 0; k < o.frames; ++k) {
    cv::Mat3f canvas = background.clone();
    const cv::Point2d step = path[k + 1] - path[k];
    json lookalike_truth = json::array();
    std::vector<Layer> in_front;
    auto paint_lookalikes = [&](bool front) {
      for (const Lookalike& l : lookalikes) {
        if (l.in_front != front) continue;
        Layer layer = l.layer;
        layer.centre = l.path[k];
        layer.motion = o.shutter * (l.path[k + 1] - l.path[k]);
        const cv::Rect onscreen = layer.Bounds() & cv::Rect(0, 0, o.size.width, o.size.height);
        if (onscreen.area() == 0) continue;
        Paint(canvas, layer);
        if (front) in_front.push_back(layer);
        lookalike_truth.push_back({{"x", layer.centre.x}, {"y", layer.centre.y}, {"r", layer.a}});
      }
    };
    paint_lookalikes(false);
    Layer t = target;
    t.centre = path[k];
    t.b = r * axis_ratio(k);
    t.motion = o.shutter * step;
    Paint(canvas, t);
    std::vector<Layer> boards;
    for (const Occlusion& oc : occlusions) {
      if (std::optional<Layer> b = BoardAt(oc, path[k], step, k, r, o.shutter)) boards.push_back(*b);
    }
    for (const Layer& b : boards) Paint(canvas, b);
    paint_lookalikes(true);
    std::vector<const Layer*> over;
    for (const Layer& b : boards) over.push_back(&b);
    for (const Layer& l : in_front) over.push_back(&l);
    const double visible = VisibleRim(t, over, o.size);
    hidden[k] = visible == 0.0;

    Light light;
    light.gradient = gradient;
    if (o.dimming) {
      const double ramp = 4.0, t0 = dim_first, t1 = dim_first + 50;
      const double depth = k < t0 - ramp || k > t1 + ramp ? 0.0 : k < t0 ? (k - (t0 - ramp)) / ramp : k > t1 ? (t1 + ramp - k) / ramp : 1.0;
      light.level = 1.0 - 0.65 * depth;
      for (int c = 0; c < 3; ++c) light.tint[c] = static_cast<float>(1.0 + (blue[c] - 1.0) * depth);
    }
    Illuminate(canvas, light);
    out.frames.push_back(Expose(canvas, camera, draw.Seed()));
    frames.push_back({{"frame", k}, {"x", t.centre.x}, {"y", t.centre.y}, {"r", r}, {"axis_ratio", axis_ratio(k)},
                      {"angle_deg", t.angle * 180 / M_PI}, {"visible", visible}, {"illumination", light.level},
                      {"occluded", hidden[k]}, {"lookalikes", lookalike_truth}, {"step_px", cv::norm(step)}});
  }
  json spans = json::array();
  for (int k = 0; k < o.frames; ++k) {
    if (!hidden[k] || (k > 0 && hidden[k - 1])) continue;
    int last = k;
    while (last + 1 < o.frames && hidden[last + 1]) ++last;
    spans.push_back({k, last});
  }
  out.truth = {{"frames", frames}, {"distractors", distractors}, {"target_colour_bgr", {yellow[0], yellow[1], yellow[2]}},
               {"occlusions", spans}, {"frame_rate_hz", 30}};
  return out;
}

}  // namespace monosl::testing
