#include "photo_model.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "condition_sweep.h"
#include "sweep_support.h"
#include "monosl/core/error.h"

namespace monosl::bench {
namespace {

constexpr int kStreamConditions = 424242;
constexpr double kFullWellElectrons = 12000.0, kReadNoiseElectrons = 8.0;
constexpr double kDisplayGamma = 2.2;  // photographs are stored gamma-encoded; the room's light is linear

// The laser's colour channel in BGR order: 2 for a red laser, 1 for a green one.
int LaserChannel(const DrawnSensor& s) { return s.laser_rgb.y() > 0.5 ? 1 : 2; }

std::vector<Glow> DrawGlows(Draw& d, int count, int width, int height) {
  std::vector<Glow> glows;
  for (int k = 0; k < count; ++k) {
    Glow g;
    g.centre = Eigen::Vector2d(d.Uniform(0, width), d.Uniform(0, height));
    g.sigma_px = d.Uniform(4.0, 25.0);
    g.peak = d.Uniform(1.5, 4.0);                                       // saturates at its core
    g.rgb = Eigen::Vector3d(1.0, d.Uniform(0.9, 1.0), d.Uniform(0.8, 1.0));  // a lamp: white, or a little warm
    glows.push_back(g);
  }
  return glows;
}

// A value between 0 and 1 in linear light from a photograph's 8-bit value.
cv::Mat LinearPhotograph(const std::string& path) {
  const cv::Mat stored = cv::imread(path, cv::IMREAD_COLOR);
  if (stored.empty()) throw Error("photo model: cannot read the photograph " + path);
  cv::Mat linear;
  stored.convertTo(linear, CV_32FC3, 1.0 / 255.0);
  cv::pow(linear, kDisplayGamma, linear);
  return linear;
}

// Fully developed speckle (the intensity of a low-passed circular complex Gaussian field,
// grain `grain_px`) mixed with a uniform level so its contrast is `contrast`; mean 1.
cv::Mat SpeckleField(cv::Size size, double contrast, double grain_px, cv::RNG& rng) {
  cv::Mat re(size, CV_32F), im(size, CV_32F);
  rng.fill(re, cv::RNG::NORMAL, 0.0, 1.0);
  rng.fill(im, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(re, re, cv::Size(0, 0), grain_px);
  cv::GaussianBlur(im, im, cv::Size(0, 0), grain_px);
  cv::Mat intensity = re.mul(re) + im.mul(im);
  intensity /= cv::mean(intensity)[0];
  return (1.0 - contrast) + contrast * intensity;
}

// The value below which a share q of an image's (CV_32F) pixels lie.
double Quantile(const cv::Mat& image, double q) {
  std::vector<float> values;
  values.reserve(image.total() / 16 + 1);
  for (int y = 0; y < image.rows; y += 4) {
    const float* row = image.ptr<float>(y);
    for (int x = 0; x < image.cols; x += 4) values.push_back(row[x]);
  }
  const size_t k = static_cast<size_t>(q * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

// The laser's level on the paint: a high quantile of the lit pixels.
double LaserPeak(const cv::Mat& radiance) {
  double top = 0;
  cv::minMaxLoc(radiance, nullptr, &top);
  std::vector<float> lit;
  for (int y = 0; y < radiance.rows; ++y) {
    const float* row = radiance.ptr<float>(y);
    for (int x = 0; x < radiance.cols; ++x)
      if (row[x] > 0.1 * top) lit.push_back(row[x]);
  }
  if (lit.empty()) return 1.0;
  const size_t k = static_cast<size_t>(0.9 * (lit.size() - 1));
  std::nth_element(lit.begin(), lit.begin() + k, lit.end());
  return std::max(1e-6, static_cast<double>(lit[k]));
}

// Adds the glows to a frame's light (BGR or mono, before gain).
void AddGlows(const std::vector<Glow>& glows, double gain, cv::Mat* light) {
  const int channels = light->channels();
  for (const Glow& g : glows) {
    const int reach = static_cast<int>(std::ceil(4.0 * g.sigma_px));
    const int x0 = std::max(0, static_cast<int>(g.centre.x()) - reach), x1 = std::min(light->cols - 1, static_cast<int>(g.centre.x()) + reach);
    const int y0 = std::max(0, static_cast<int>(g.centre.y()) - reach), y1 = std::min(light->rows - 1, static_cast<int>(g.centre.y()) + reach);
    const Eigen::Vector3d bgr(g.rgb.z(), g.rgb.y(), g.rgb.x());
    for (int y = y0; y <= y1; ++y) {
      float* row = light->ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const double r2 = std::pow(x - g.centre.x(), 2) + std::pow(y - g.centre.y(), 2);
        const double level = g.peak / gain * std::exp(-0.5 * r2 / (g.sigma_px * g.sigma_px));
        if (channels == 1) {
          row[x] += static_cast<float>(level * bgr.mean());
        } else {
          for (int c = 0; c < 3; ++c) row[3 * x + c] += static_cast<float>(level * bgr[c]);
        }
      }
    }
  }
}

// Light (before gain, 1 = full scale at gain 1) to the camera's digital values: shot and read noise, gain, quantisation.
cv::Mat Expose(const cv::Mat& light, double gain, int bits, cv::RNG& rng) {
  const int max_value = (1 << bits) - 1;
  cv::Mat noise(light.size(), light.type());
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat out(light.size(), CV_MAKETYPE(bits == 8 ? CV_8U : CV_16U, light.channels()));
  const int values = light.cols * light.channels();
  for (int y = 0; y < light.rows; ++y) {
    const float* l = light.ptr<float>(y);
    const float* n = noise.ptr<float>(y);
    for (int i = 0; i < values; ++i) {
      const double electrons = std::max(0.0, static_cast<double>(l[i])) * kFullWellElectrons;
      const double noisy = electrons + n[i] * std::sqrt(electrons + kReadNoiseElectrons * kReadNoiseElectrons);
      const double value = std::clamp(std::round(noisy / kFullWellElectrons * gain * max_value), 0.0, static_cast<double>(max_value));
      if (bits == 8) {
        out.ptr<uint8_t>(y)[i] = static_cast<uint8_t>(value);
      } else {
        out.ptr<uint16_t>(y)[i] = static_cast<uint16_t>(value);
      }
    }
  }
  return out;
}

}  // namespace

const char* ToString(PhotoCondition condition) {
  switch (condition) {
    case PhotoCondition::kStrayLights: return "stray lights";
    case PhotoCondition::kDarkPaint: return "dark paint, high gain";
    case PhotoCondition::kBrightRoom: return "room light 2x the laser";
    case PhotoCondition::kColourCast: return "colour cast";
    case PhotoCondition::kEverything: return "all at once";
  }
  return "?";
}

std::string PhotoConditions::Describe() const {
  char text[320];
  std::snprintf(text, sizeof text,
                "%s: %s, room %.2fx laser, cast %.2f/%.2f/%.2f, gain %.1f, laser peak %.2f, albedo %s, speckle %.2f, texture %.2f, "
                "blur %.2f, glows %zu on / %zu off, leak %.2f/%.2f/%.2f, exposed to %.2f",
                ToString(condition), std::filesystem::path(photograph).filename().c_str(), room_to_laser, room_cast.x(), room_cast.y(),
                room_cast.z(), gain, laser_peak, std::isfinite(albedo) ? Number(albedo).c_str() : "as drawn", speckle, texture, blur_px,
                glows_on.size(), glows_off.size(), leakage.x(), leakage.y(), leakage.z(), exposure_top);
  return text;
}

std::vector<std::string> Photographs(const std::string& folder) {
  std::vector<std::string> out;
  if (std::filesystem::is_directory(folder)) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() == ".jpg") out.push_back(entry.path().string());
    }
  }
  if (out.empty()) throw Error("photo model: no *.jpg photographs in " + folder + " (Debian's opencv-doc installs them); give --photos DIR");
  std::sort(out.begin(), out.end());
  return out;
}

PhotoConditions DrawPhotoConditions(const DrawnSensor& s, uint64_t seed, const std::vector<std::string>& photographs) {
  Draw d(seed, kStreamConditions);
  PhotoConditions c;
  const int width = s.design.image_width, height = s.design.image_height;
  c.condition = static_cast<PhotoCondition>(d.Integer(0, kPhotoConditionCount - 1));
  c.photograph = photographs[d.Integer(0, static_cast<int>(photographs.size()) - 1)];
  const cv::Mat photo = cv::imread(c.photograph, cv::IMREAD_REDUCED_COLOR_2);  // only its size is needed
  const double photo_w = 2.0 * photo.cols, photo_h = 2.0 * photo.rows;
  c.zoom = std::min(photo_w / width, photo_h / height) * d.Uniform(0.5, 1.0);
  c.offset = Eigen::Vector2d(d.Uniform(0, std::max(0.0, photo_w - c.zoom * width)), d.Uniform(0, std::max(0.0, photo_h - c.zoom * height)));
  c.mirrored = d.Chance(0.5);
  const bool green = LaserChannel(s) == 1;
  c.leakage = green ? Eigen::Vector3d(d.Uniform(0.04, 0.08), 1.0, d.Uniform(0.09, 0.15))
                    : Eigen::Vector3d(1.0, d.Uniform(0.09, 0.15), d.Uniform(0.03, 0.07));
  c.speckle = d.Uniform(0.25, 0.4);
  c.grain_px = d.Uniform(0.8, 1.5);
  c.texture = d.Uniform(0.05, 0.3);
  c.blur_px = d.Uniform(0.5, 1.5);
  c.room_to_laser = d.Uniform(0.3, 1.0);
  c.laser_peak = d.Uniform(0.25, 0.7);
  c.exposure_top = d.Uniform(0.7, 0.95);
  int glows_on = d.Integer(0, 1), glows_off = d.Integer(0, 1);
  auto cast = [&](double low, double high) {
    const double other = d.Uniform(low, high), third = d.Uniform(low, high);
    return green ? Eigen::Vector3d(other, 1.0, third) : Eigen::Vector3d(1.0, other, third);
  };
  switch (c.condition) {
    case PhotoCondition::kStrayLights:
      glows_on = d.Integer(1, 4);
      glows_off = d.Integer(1, 4);
      break;
    case PhotoCondition::kDarkPaint:
      c.albedo = d.Uniform(0.04, 0.08);
      c.gain = d.Uniform(6.0, 8.0);
      c.laser_peak = d.Uniform(0.15, 0.35);
      break;
    case PhotoCondition::kBrightRoom:
      c.room_to_laser = d.Uniform(1.8, 2.2);
      c.laser_peak = d.Uniform(0.2, 0.3);
      break;
    case PhotoCondition::kColourCast:
      c.room_cast = cast(0.3, 0.7);
      c.room_to_laser = d.Uniform(0.8, 1.5);
      break;
    case PhotoCondition::kEverything:
      c.albedo = d.Uniform(0.05, 0.12);
      c.gain = d.Uniform(3.0, 6.0);
      c.laser_peak = d.Uniform(0.15, 0.35);
      c.room_to_laser = d.Uniform(1.0, 2.0);
      c.room_cast = cast(0.6, 0.9);
      glows_on = d.Integer(2, 4);
      glows_off = d.Integer(2, 4);
      break;
  }
  c.glows_on = DrawGlows(d, glows_on, width, height);
  c.glows_off = DrawGlows(d, glows_off, width, height);
  c.laser_off = d.Chance(0.5);
  return c;
}

void ComposePhotoFrames(const DrawnSensor& s, const cv::Mat& laser_radiance, const PhotoConditions& c, uint64_t seed, cv::Mat* on,
                        cv::Mat* off) {
  const cv::Size size = laser_radiance.size();
  cv::RNG rng(seed * 2862933555777941757ull + 3037000493ull);
  // The room: the photograph zoomed and cropped, tinted, in linear light.
  cv::Mat photo = LinearPhotograph(c.photograph);
  if (c.mirrored) cv::flip(photo, photo, 1);
  const cv::Mat image_to_photo = (cv::Mat_<double>(2, 3) << c.zoom, 0, c.offset.x(), 0, c.zoom, c.offset.y());
  cv::Mat room;
  cv::warpAffine(photo, room, image_to_photo, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
  cv::multiply(room, cv::Scalar(c.room_cast.z(), c.room_cast.y(), c.room_cast.x()), room);
  cv::Mat luminance;
  cv::transform(room, luminance, cv::Matx13f(0.114f, 0.587f, 0.299f));
  const int channel = LaserChannel(s);
  cv::Mat laser_channel;
  cv::extractChannel(room, laser_channel, channel);
  if (!s.colour) room = luminance;
  // Levels before gain: the laser's peak and the room's mean in the laser's
  // channel, exposed so that the room's brightest parts and the laser stay
  // below full scale.
  const cv::Mat& lit = s.colour ? laser_channel : luminance;
  const double room_mean = std::max(1e-6, cv::mean(lit)[0]);
  const double brightest = Quantile(lit, 0.99) / room_mean;
  const double laser_level = std::min(c.laser_peak, c.exposure_top / (1.0 + c.room_to_laser * brightest)) / c.gain;
  room *= c.room_to_laser * laser_level / room_mean;

  // The laser on the paint: blurred by the optics, speckled, its albedo varying with the photograph.
  cv::Mat laser;
  cv::GaussianBlur(laser_radiance, laser, cv::Size(0, 0), c.blur_px);
  laser *= laser_level / LaserPeak(laser);
  laser = laser.mul(SpeckleField(size, c.speckle, c.grain_px, rng));
  cv::Mat texture = luminance / std::max(1e-6, cv::mean(luminance)[0]);
  cv::min(texture, 2.0, texture);
  laser = laser.mul((1.0 - c.texture) + c.texture * texture);

  cv::Mat light_on = room.clone();
  if (s.colour) {
    cv::Mat laser_bgr;
    cv::merge(std::vector<cv::Mat>{laser * c.leakage.z(), laser * c.leakage.y(), laser * c.leakage.x()}, laser_bgr);
    light_on += laser_bgr;
  } else {
    light_on += laser;
  }
  AddGlows(c.glows_on, c.gain, &light_on);
  *on = Expose(light_on, c.gain, s.bits, rng);
  if (off) {
    cv::Mat light_off = room.clone();
    AddGlows(c.glows_off, c.gain, &light_off);
    *off = Expose(light_off, c.gain, s.bits, rng);
  }
}

}  // namespace monosl::bench
