#include "monosl/sim/flat_scenes.h"

#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_file.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/units.h"
#include "monosl/sim/flat_image.h"
#include "monosl/sim/random.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

constexpr double kExpectedVisible = 0.5;  // circles with at least this share of their rim in view should be found

Eigen::Vector3d Grey(double v) { return Eigen::Vector3d::Constant(v); }

// A colour whose brightness differs from `background` by at least `contrast`.
Eigen::Vector3d ContrastingColour(Random& random, double background, double contrast) {
  for (;;) {
    // One draw per statement: the order of a call's arguments is the
    // compiler's choice, and a seed must give the same scene on every build.
    const double red = random.Uniform(), green = random.Uniform(), blue = random.Uniform();
    const Eigen::Vector3d c(blue, green, red);
    const double luminance = 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
    if (std::abs(luminance - background) >= contrast) return c;
  }
}

FlatCamera CameraFrom(const ParameterValues& p) {
  FlatCamera camera;
  camera.noise_sigma = p.Number("noise");
  camera.blur_sigma_px = p.Number("blur");
  camera.jpeg_quality = p.Integer("jpeg");
  if (camera.noise_sigma < 0 || camera.blur_sigma_px < 0) throw Error("flat scenes: --noise and --blur must be ≥ 0");
  if (camera.jpeg_quality < 0 || camera.jpeg_quality > 100) throw Error("flat scenes: --jpeg must be 1…100, or 0 for none");
  return camera;
}

FlatPicture Background(const ParameterValues& p, uint64_t seed) {
  FlatPicture picture;
  picture.width = p.Integer("width");
  picture.height = p.Integer("height");
  if (picture.width < 64 || picture.height < 64 || picture.width > 8192 || picture.height > 8192) {
    throw Error("flat scenes: --width and --height must be 64…8192 px");
  }
  picture.background = Grey(p.Number("background"));
  picture.texture_contrast = p.Number("texture");
  picture.texture_seed = seed;
  return picture;
}

// Rectangles of random size, angle and colour behind everything else.
void AddClutter(FlatPicture* picture, Random& random, int count) {
  for (int k = 0; k < count; ++k) {
    FlatShape s;
    s.kind = FlatShape::Kind::kRectangle;
    const double y = random.Uniform() * picture->height, x = random.Uniform() * picture->width;
    s.centre = Eigen::Vector2d(x, y);
    const double half_height = 2 + 25 * random.Uniform(), half_width = 4 + 40 * random.Uniform();
    s.half_size = Eigen::Vector2d(half_width, half_height);
    s.angle_deg = 180 * random.Uniform();
    s.colour = ContrastingColour(random, picture->background[0], 0.1);
    picture->shapes.push_back(s);
  }
}

// Circles that do not touch each other, fully inside the image; returns their indices in the picture's shapes.
std::vector<size_t> AddCircles(FlatPicture* picture, Random& random, int count, const std::vector<double>& radii) {
  std::vector<size_t> circles;
  for (int attempt = 0; static_cast<int>(circles.size()) < count && attempt < 2000; ++attempt) {
    FlatShape s;
    const double r = radii[0] + (radii[1] - radii[0]) * random.Uniform();
    const double y = r + 3 + random.Uniform() * (picture->height - 2 * r - 6), x = r + 3 + random.Uniform() * (picture->width - 2 * r - 6);
    s.centre = Eigen::Vector2d(x, y);
    s.half_size = Eigen::Vector2d(r, r);
    bool clear = s.centre.x() - r > 2 && s.centre.y() - r > 2 && s.centre.x() + r < picture->width - 3 && s.centre.y() + r < picture->height - 3;
    for (size_t i : circles) {
      clear = clear && (picture->shapes[i].centre - s.centre).norm() > picture->shapes[i].half_size.x() + r + 6;
    }
    if (!clear) continue;
    s.colour = ContrastingColour(random, picture->background[0], 0.2);
    // Shading (darker towards the rim) only on circles darker than the
    // background, where it keeps the rim's contrast: a light ball shaded to
    // the background's brightness would have no edge where its truth is.
    const double luminance = 0.114 * s.colour[0] + 0.587 * s.colour[1] + 0.299 * s.colour[2];
    s.shading = luminance < picture->background[0] && random.Uniform() < 0.5 ? 0.5 : 0.0;
    circles.push_back(picture->shapes.size());
    picture->shapes.push_back(s);
  }
  return circles;
}

// Ellipses that are not circles, for the detector to reject, clear of the circles and each other.
std::vector<size_t> AddEllipses(FlatPicture* picture, Random& random, int count, const std::vector<double>& radii,
                                const std::vector<double>& ratios, const std::vector<size_t>& circles) {
  std::vector<size_t> ellipses;
  for (int attempt = 0; static_cast<int>(ellipses.size()) < count && attempt < 2000; ++attempt) {
    FlatShape s;
    const double a = radii[0] + (radii[1] - radii[0]) * random.Uniform();
    s.half_size = Eigen::Vector2d(a, a * (ratios[0] + (ratios[1] - ratios[0]) * random.Uniform()));
    const double y = a + random.Uniform() * (picture->height - 2 * a), x = a + random.Uniform() * (picture->width - 2 * a);
    s.centre = Eigen::Vector2d(x, y);
    s.angle_deg = 180 * random.Uniform();
    s.colour = ContrastingColour(random, picture->background[0], 0.2);
    bool clear = true;
    for (size_t i : circles) clear = clear && (picture->shapes[i].centre - s.centre).norm() > picture->shapes[i].half_size.x() + a + 6;
    for (size_t i : ellipses) clear = clear && (picture->shapes[i].centre - s.centre).norm() > picture->shapes[i].half_size.x() + a + 6;
    if (!clear) continue;
    ellipses.push_back(picture->shapes.size());
    picture->shapes.push_back(s);
  }
  return ellipses;
}

// Occluders over a share of the circles: a rectangle whose near edge lies at
// `cover` of the radius from the centre (0 hides half the rim).
void AddOccluders(FlatPicture* picture, Random& random, const std::vector<size_t>& circles, double occluded, const std::vector<double>& cover) {
  for (size_t i : circles) {
    if (random.Uniform() >= occluded) continue;
    const FlatShape& c = picture->shapes[i];
    const double r = c.half_size.x();
    const double direction = 2 * M_PI * random.Uniform();
    const Eigen::Vector2d normal(std::cos(direction), std::sin(direction));
    FlatShape s;
    s.kind = FlatShape::Kind::kRectangle;
    s.half_size = Eigen::Vector2d(1.2 * r, 1.5 * r);
    s.angle_deg = direction * kDegPerRad;
    s.centre = c.centre + normal * (s.half_size.x() + r * (cover[0] + (cover[1] - cover[0]) * random.Uniform()));
    s.colour = ContrastingColour(random, picture->background[0], 0.15);
    picture->shapes.push_back(s);
  }
}

json CirclesTruth(const FlatPicture& picture, const std::vector<size_t>& circles, const std::vector<size_t>& ellipses) {
  json list = json::array();
  for (size_t i : circles) {
    const FlatShape& s = picture.shapes[i];
    const double visible = VisibleRimFraction(picture, i);
    list.push_back({{"x", s.centre.x()}, {"y", s.centre.y()}, {"r", s.half_size.x()}, {"visible", visible},
                    {"expected", visible >= kExpectedVisible}});
  }
  json not_circles = json::array();
  for (size_t i : ellipses) {
    const FlatShape& s = picture.shapes[i];
    not_circles.push_back({{"x", s.centre.x()}, {"y", s.centre.y()}, {"a", s.half_size.x()}, {"b", s.half_size.y()}, {"angle_deg", s.angle_deg}});
  }
  return {{"circles", list}, {"ellipses", not_circles},
          {"expected_rule", "a circle is expected to be found when at least half of its rim is in view"}};
}

FlatSimulation BuildCircles(const ParameterValues& p, uint64_t seed) {
  Random random(seed, 11);
  FlatPicture picture = Background(p, seed);
  const int count = p.Integer("count");
  const std::vector<double> radii = p.Numbers("radius");
  if (radii.size() != 2 || radii[0] < 3 || radii[1] < radii[0]) throw Error("scene circles: --radius must be min,max with 3 ≤ min ≤ max");
  if (count < 0 || count > 100) throw Error("scene circles: --count must be 0…100");
  const std::vector<double> ratios = p.Numbers("ellipse_ratio");
  if (ratios.size() != 2 || !(ratios[0] > 0.05) || !(ratios[1] >= ratios[0]) || !(ratios[1] < 1.0)) {
    throw Error("scene circles: --ellipse-ratio must be min,max with 0.05 < min ≤ max < 1");
  }
  const std::vector<double> cover = p.Numbers("cover");
  if (cover.size() != 2 || !(cover[0] >= 0) || !(cover[1] >= cover[0]) || !(cover[1] <= 1.0)) {
    throw Error("scene circles: --cover must be min,max with 0 ≤ min ≤ max ≤ 1");
  }
  AddClutter(&picture, random, p.Integer("clutter"));
  const std::vector<size_t> circles = AddCircles(&picture, random, count, radii);
  const std::vector<size_t> ellipses = AddEllipses(&picture, random, p.Integer("ellipses"), radii, ratios, circles);
  AddOccluders(&picture, random, circles, p.Number("occluded"), cover);

  FlatSimulation out;
  out.images.push_back(RenderFlat(picture, CameraFrom(p), seed));
  out.names.push_back("image");
  out.truth = CirclesTruth(picture, circles, ellipses);
  return out;
}

// "a:b:c,d:e:f" → rows of numbers.
std::vector<std::vector<double>> Events(const ParameterValues& p, const std::string& name, size_t fields) {
  std::vector<std::vector<double>> rows;
  const std::string text = p.Text(name);
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    std::vector<double> row;
    size_t at = start;
    while (at < end) {
      const size_t colon = std::min(text.find(':', at), end);
      const std::optional<double> value = TryParseNumber(text.substr(at, colon - at));
      if (!value) throw Error("scene ball_sequence: --" + name + " must be a list like 60:20,200:15 (got '" + text + "')");
      row.push_back(*value);
      at = colon + 1;
    }
    if (row.size() != fields) {
      throw Error("scene ball_sequence: each --" + name + " entry needs " + std::to_string(fields) + " numbers separated by ':'");
    }
    rows.push_back(row);
    start = end + 1;
  }
  return rows;
}

// A colour of the same family as `bgr`: its hue turned by `hue_deg`, its
// saturation and value scaled.
Eigen::Vector3d ColourNear(const Eigen::Vector3d& bgr, double hue_deg, double saturation, double value) {
  cv::Mat3f pixel(1, 1, cv::Vec3f(static_cast<float>(bgr[0]), static_cast<float>(bgr[1]), static_cast<float>(bgr[2])));
  cv::cvtColor(pixel, pixel, cv::COLOR_BGR2HSV);
  cv::Vec3f& hsv = pixel(0, 0);
  hsv[0] = static_cast<float>(std::fmod(hsv[0] + hue_deg + 360.0, 360.0));
  hsv[1] = static_cast<float>(std::clamp(hsv[1] * saturation, 0.0, 1.0));
  hsv[2] = static_cast<float>(std::clamp(hsv[2] * value, 0.0, 1.0));
  cv::cvtColor(pixel, pixel, cv::COLOR_HSV2BGR);
  return Eigen::Vector3d(pixel(0, 0)[0], pixel(0, 0)[1], pixel(0, 0)[2]);
}

// Where a moving disc is at time t (frames × speed): a Lissajous path over the picture.
Eigen::Vector2d PathAt(const FlatPicture& p, double t, double period_x, double period_y, double phase) {
  return Eigen::Vector2d(0.5 * p.width + 0.33 * p.width * std::sin(2 * M_PI * t / period_x + phase),
                         0.5 * p.height + 0.3 * p.height * std::sin(2 * M_PI * t / period_y + 0.7 + phase));
}

// A smooth 0 → 1 → 0 bump over [start − ramp, start + length + ramp].
double Bump(double frame, double start, double length, double ramp) {
  if (frame < start - ramp || frame > start + length + ramp) return 0.0;
  if (frame < start) return 0.5 - 0.5 * std::cos(M_PI * (frame - (start - ramp)) / ramp);
  if (frame > start + length) return 0.5 + 0.5 * std::cos(M_PI * (frame - (start + length)) / ramp);
  return 1.0;
}

// The target's path: the Lissajous periods (frames) of its x and y.
constexpr double kTargetPeriodX = 240.0, kTargetPeriodY = 170.0;

// Lookalikes: discs of the target's colour family and size on paths of their own that cross its path.
struct Lookalike {
  FlatShape shape;
  double period_x, period_y, phase;
  bool in_front;
};

// Distractors: circles of other colours (hue at least 60° away), not moving.
void AddDistractors(FlatPicture* base, Random& random, int count, double radius) {
  const Eigen::Vector3d palette[] = {{0.9, 0.3, 0.1}, {0.2, 0.2, 0.85}, {0.85, 0.2, 0.7}, {0.3, 0.75, 0.2}, {0.9, 0.9, 0.9}};
  for (int k = 0; k < count; ++k) {
    FlatShape s;
    const double r = radius * (0.6 + 0.8 * random.Uniform());
    s.half_size = Eigen::Vector2d(r, r);
    const double y = r + random.Uniform() * (base->height - 2 * r), x = r + random.Uniform() * (base->width - 2 * r);
    s.centre = Eigen::Vector2d(x, y);
    s.colour = palette[k % 5];
    s.shading = 0.4;
    base->shapes.push_back(s);
  }
}

std::vector<Lookalike> MakeLookalikes(const FlatPicture& base, Random& random, int count, double radius, const Eigen::Vector3d& colour) {
  std::vector<Lookalike> lookalikes;
  for (int k = 0; k < count; ++k) {
    Lookalike l;
    const double r = radius * (0.85 + 0.3 * random.Uniform());
    l.shape.half_size = Eigen::Vector2d(r, r);
    const double value = 0.85 + 0.3 * random.Uniform(), saturation = 0.85 + 0.3 * random.Uniform();
    const double hue_sign = random.Uniform() < 0.5 ? -1 : 1;
    const double hue_shift = hue_sign * (8 + 12 * random.Uniform());
    l.shape.colour = ColourNear(colour, hue_shift, saturation, value);
    l.shape.shading = 0.35;
    // Periods at least a quarter off the target's, so the paths cross rather
    // than run together, and a start well clear of it.
    auto away = [&](double period) { return period * (random.Uniform() < 0.5 ? 0.55 + 0.2 * random.Uniform() : 1.25 + 0.3 * random.Uniform()); };
    for (int attempt = 0; attempt < 50; ++attempt) {
      l.period_x = away(kTargetPeriodX);
      l.period_y = away(kTargetPeriodY);
      l.phase = 2 * M_PI * random.Uniform();
      if ((PathAt(base, 0.0, l.period_x, l.period_y, l.phase) - PathAt(base, 0.0, kTargetPeriodX, kTargetPeriodY, 0.0)).norm() > 4 * radius) break;
    }
    l.in_front = random.Uniform() < 0.5;
    lookalikes.push_back(l);
  }
  return lookalikes;
}

// Everything a frame of the sequence is drawn from.
struct BallSequence {
  FlatPicture base;
  double radius = 0;
  Eigen::Vector3d colour;
  size_t first_distractor = 0;  // the distractors' first index in base.shapes
  std::vector<Lookalike> lookalikes;
  std::vector<std::vector<double>> occlusions, lights, views;
  std::vector<double> tint;
  double speed = 1, shutter = 0;
  Eigen::Vector2d TargetAt(double time) const { return PathAt(base, time, kTargetPeriodX, kTargetPeriodY, 0.0); }
};

BallSequence ReadBallSequence(const ParameterValues& p, uint64_t seed, Random& random) {
  BallSequence b;
  b.base = Background(p, seed);
  AddClutter(&b.base, random, p.Integer("clutter"));
  b.radius = p.Number("radius");
  const std::vector<double> colour = p.Numbers("target_colour");
  if (colour.size() != 3) throw Error("scene ball_sequence: --target-colour must be b,g,r (0…1)");
  b.colour = Eigen::Vector3d(colour[0], colour[1], colour[2]);
  b.first_distractor = b.base.shapes.size();
  AddDistractors(&b.base, random, p.Integer("distractors"), b.radius);
  const int frames = p.Integer("frames");
  if (frames < 1 || frames > 100000) throw Error("scene ball_sequence: --frames must be 1…100000");
  b.occlusions = Events(p, "occlusions", 2);
  b.lights = Events(p, "illumination", 3);
  b.views = Events(p, "viewpoint", 3);
  b.tint = p.Numbers("tint");
  if (b.tint.size() != 3) throw Error("scene ball_sequence: --tint must be b,g,r factors");
  b.speed = p.Number("speed");
  b.shutter = p.Number("motion_blur");
  if (!(b.shutter >= 0.0 && b.shutter <= 1.0)) throw Error("scene ball_sequence: --motion-blur must be 0…1 (the share of a frame the shutter is open)");
  b.lookalikes = MakeLookalikes(b.base, random, p.Integer("lookalikes"), b.radius, b.colour);
  return b;
}

// Frame k's picture and its truth.
FlatPicture DrawBallFrame(const BallSequence& b, int k, json* truth) {
  FlatPicture picture = b.base;
  const double t = k * b.speed;
  const Eigen::Vector2d centre = b.TargetAt(t);
  // Motion blur: the way travelled while the shutter is open, about the frame's moment.
  auto blur = [&](auto at) { return Eigen::Vector2d(b.shutter * (at(t + 0.5 * b.speed) - at(t - 0.5 * b.speed))); };
  json lookalikes_truth = json::array();
  auto add_lookalikes = [&](bool in_front) {
    for (const Lookalike& l : b.lookalikes) {
      if (l.in_front != in_front) continue;
      FlatShape s = l.shape;
      auto at = [&](double time) { return PathAt(b.base, time, l.period_x, l.period_y, l.phase); };
      s.centre = at(t);
      s.motion = blur(at);
      picture.shapes.push_back(s);
      lookalikes_truth.push_back({{"x", s.centre.x()}, {"y", s.centre.y()}, {"r", s.half_size.x()}});
    }
  };
  add_lookalikes(false);
  double ratio = 1.0;
  for (const auto& v : b.views) ratio = std::min(ratio, 1.0 - (1.0 - v[2]) * Bump(k, v[0], v[1], 0.25 * v[1]));
  FlatShape target;
  target.centre = centre;
  target.half_size = Eigen::Vector2d(b.radius, b.radius * ratio);
  target.angle_deg = 20.0;
  target.colour = b.colour;
  target.shading = ratio < 1.0 ? 0.0 : 0.35;  // a disc seen obliquely is flat
  target.motion = blur([&](double time) { return b.TargetAt(time); });
  picture.shapes.push_back(target);
  const size_t target_index = picture.shapes.size() - 1;
  add_lookalikes(true);
  // Occluder boards slide in from the left, cover the target, slide out to the right.
  for (const auto& o : b.occlusions) {
    const double ramp = 8.0;
    if (k < o[0] - ramp || k > o[0] + o[1] + ramp) continue;
    const double cover = k < o[0] ? (k - o[0]) / ramp : k > o[0] + o[1] ? (k - o[0] - o[1]) / ramp : 0.0;
    FlatShape board;
    board.kind = FlatShape::Kind::kRectangle;
    board.half_size = Eigen::Vector2d(2.0 * b.radius, 2.5 * b.radius);
    board.centre = centre + Eigen::Vector2d(cover * 4.5 * b.radius, 0.0);
    board.colour = Grey(0.3);
    picture.shapes.push_back(board);
  }
  double light = 1.0;
  Eigen::Vector3d light_tint(1, 1, 1);
  for (const auto& l : b.lights) {
    const double bump = Bump(k, l[0], l[1], 3.0);
    light = std::min(light, 1.0 - (1.0 - l[2]) * bump);
    for (int c = 0; c < 3; ++c) light_tint[c] = 1.0 + (b.tint[c] - 1.0) * bump;
  }
  picture.illumination = light;
  picture.tint = light_tint;
  const double visible = VisibleRimFraction(picture, target_index);
  *truth = {{"frame", k}, {"x", centre.x()}, {"y", centre.y()}, {"r", b.radius}, {"axis_ratio", ratio},
            {"visible", visible}, {"illumination", light}, {"lookalikes", lookalikes_truth},
            {"step_px", (centre - b.TargetAt(t - b.speed)).norm()}};
  return picture;
}

FlatSimulation BuildBallSequence(const ParameterValues& p, uint64_t seed) {
  Random random(seed, 13);
  const BallSequence b = ReadBallSequence(p, seed, random);
  FlatSimulation out;
  const FlatCamera camera = CameraFrom(p);
  json frames_truth = json::array();
  for (int k = 0; k < p.Integer("frames"); ++k) {
    json truth;
    const FlatPicture picture = DrawBallFrame(b, k, &truth);
    out.images.push_back(RenderFlat(picture, camera, seed * 100003ull + k));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d", k);
    out.names.push_back(name);
    frames_truth.push_back(truth);
  }
  json distractors = json::array();
  for (size_t i = b.first_distractor; i < b.base.shapes.size(); ++i) {
    distractors.push_back({{"x", b.base.shapes[i].centre.x()}, {"y", b.base.shapes[i].centre.y()}, {"r", b.base.shapes[i].half_size.x()}});
  }
  out.truth = {{"frames", frames_truth}, {"target_colour_bgr", {b.colour[0], b.colour[1], b.colour[2]}}, {"frame_rate_hz", 30},
               {"distractors", distractors}};
  return out;
}

std::vector<SceneParameter> CommonParameters() {
  return {{"width", "640", "image width (px)"},
          {"height", "480", "image height (px)"},
          {"background", "0.45", "background brightness (0…1)"},
          {"texture", "0.15", "background mottling (0…1)"},
          {"clutter", "12", "random rectangles behind the objects"},
          {"noise", "2", "Gaussian noise (grey levels)"},
          {"blur", "0.7", "optical blur σ (px)"},
          {"jpeg", "0", "JPEG compression quality 1…100 the frames go through; 0 = none"}};
}

std::vector<SceneParameter> With(std::vector<SceneParameter> own) {
  for (SceneParameter& p : CommonParameters()) own.push_back(p);
  return own;
}

}  // namespace

const std::vector<FlatScene>& FlatScenes() {
  static const std::vector<FlatScene> scenes = {
      {"circles", "a still image of known circles among clutter, ellipses that are not circles, and occluders (2D)",
       With({{"count", "8", "circles"},
             {"radius", "8,60", "radius range min,max (px)"},
             {"ellipses", "3", "ellipses that must not be taken for circles"},
             {"ellipse_ratio", "0.4,0.75", "the ellipses' axis ratio range min,max"},
             {"occluded", "0.3", "share of circles partly covered by a board"},
             {"cover", "0.2,0.6", "where a board's edge lies from the covered circle's centre, as a share of its radius, min,max (0 hides half the rim)"}}),
       BuildCircles},
      {"ball_sequence",
       "a coloured disc moving over clutter and distractor circles, with full occlusions, a drastic illumination change "
       "and a viewpoint change that flattens it to an ellipse (2D, 30 frames/s)",
       With({{"frames", "300", "frames in the sequence"},
             {"radius", "26", "target radius (px)"},
             {"target_colour", "0.1,0.8,0.95", "target colour b,g,r (0…1); the default is yellow"},
             {"distractors", "5", "circles of other colours"},
             {"speed", "1", "path speed factor (1 ≈ 5 px/frame at most)"},
             {"lookalikes", "0", "moving discs of the target's colour family and size whose paths cross its path"},
             {"motion_blur", "0", "share of a frame the shutter is open, 0…1: moving discs smear over that share of their step"},
             {"occlusions", "60:15,200:12", "full occlusions start:frames, comma-separated"},
             {"illumination", "110:45:0.35", "light changes start:frames:level"},
             {"tint", "1.6,0.8,0.55", "colour of the changed light b,g,r"},
             {"viewpoint", "240:40:0.45", "viewpoint changes start:frames:axis ratio"}}),
       BuildBallSequence},
  };
  return scenes;
}

bool IsFlatScene(const std::string& name) {
  for (const FlatScene& s : FlatScenes()) {
    if (s.name == name) return true;
  }
  return false;
}

FlatSimulation BuildFlatScene(const std::string& name, const std::map<std::string, std::string>& parameters, uint64_t seed) {
  for (const FlatScene& s : FlatScenes()) {
    if (s.name == name) return s.build(ParameterValues(name, s.parameters, parameters), seed);
  }
  throw Error("unknown 2D scene '" + name + "'; the 2D scenes are: circles, ball_sequence");
}

std::vector<std::string> WriteFlatSimulation(const std::string& folder, const std::string& scene,
                                             const std::map<std::string, std::string>& parameters,
                                             const FlatSimulation& simulation, uint64_t seed) {
  PrepareOutputFolder(folder, "-o");
  std::vector<std::string> files;
  json views = json::array();
  for (size_t k = 0; k < simulation.images.size(); ++k) {
    const std::string file = simulation.names[k] + ".png";
    WriteImage((std::filesystem::path(folder) / file).string(), simulation.images[k]);
    files.push_back(file);
    views.push_back({{"name", simulation.names[k]}, {"image", file}});
  }
  json truth = simulation.truth;
  truth["scene"] = scene;
  truth["parameters"] = parameters;
  truth["seed"] = seed;
  truth["views"] = views;
  const std::string path = (std::filesystem::path(folder) / "truth.json").string();
  std::ofstream out(path);
  out << truth.dump(1) << "\n";
  if (!out) throw Error(path + ": cannot write");
  files.push_back("truth.json");
  return files;
}

}  // namespace monosl::sim
