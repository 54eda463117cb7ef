#include "monosl/sim/renderer.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <optional>

#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"
#include "monosl/sim/clear_coat.h"
#include "monosl/sim/random.h"
#include "monosl/sim/ray_grid.h"
#include "monosl/sim/tracer.h"

namespace monosl::sim {
namespace {

constexpr int kTile = 16;
// Streams of the per-row random generators, one per use.
constexpr uint64_t kStreamJitter = 1ull << 40;
constexpr uint64_t kStreamNoiseOn = 2ull << 40;
constexpr uint64_t kStreamNoiseOff = 3ull << 40;
constexpr uint64_t kStreamSpeckle = 4ull << 40;

// Everything the per-sample shading needs, in the scene's world frame.
struct LaserInWorld {
  std::vector<Plane> planes;
  std::vector<double> power;
  Eigen::Vector3d emitter;
  Eigen::Vector3d x_axis;
  double nominal_range = 200.0;
  double half_fan = 0.0, edge = 0.0;
  double sigma_nominal = 0.05, divergence = 0.0;
  double max_reach = 0.0;  // |distance to plane| beyond which a line adds nothing
  std::vector<LaserMirror> mirrors;  // the sheets mirrored once by clear coats
};

LaserInWorld PrepareLaser(const Sensor& sensor, const Scene& scene, const Eigen::Isometry3d& world_from_camera,
                          const LaserOptions& laser) {
  LaserInWorld w;
  for (int i = 0; i < sensor.plane_count(); ++i) {
    w.planes.push_back(sensor.laser_planes()[i].TransformedBy(world_from_camera));
    const double factor = i < static_cast<int>(laser.line_power.size()) ? laser.line_power[i] : 1.0;
    w.power.push_back(laser.power * factor);
  }
  for (const GhostSheet& ghost : scene.ghost_sheets) {
    w.planes.push_back(Plane{ghost.normal.normalized(), ghost.offset / ghost.normal.norm()});
    w.power.push_back(ghost.power);
  }
  const Eigen::Isometry3d world_from_laser = world_from_camera * sensor.camera_from_laser();
  w.emitter = world_from_laser.translation();
  w.x_axis = world_from_laser.linear().col(0);
  w.nominal_range = sensor.nominal_distance_mm();
  w.half_fan = 0.5 * sensor.fan_angle_deg().value_or(30.0) * kRadPerDeg;
  w.edge = laser.fan_edge_deg * kRadPerDeg;
  w.sigma_nominal = laser.sheet_sigma_mm;
  w.divergence = laser.divergence_mrad * 1e-3;
  // The sheet is never thicker than at the far end of a generous range.
  w.max_reach = 6.0 * (laser.sheet_sigma_mm + w.divergence * 10.0 * w.nominal_range);
  w.mirrors = LaserMirrors(scene, w.emitter, w.x_axis, w.planes);
  return w;
}

struct Radiance {
  Eigen::Vector3f ambient{0, 0, 0};
  Eigen::Vector3f laser{0, 0, 0};
};

class Shader {
 public:
  Shader(const Tracer& tracer, const Scene& scene, const LaserInWorld& laser, const LaserOptions& options,
         const Eigen::Vector3d& camera_centre)
      : tracer_(tracer), scene_(scene), laser_(laser), options_(options), camera_centre_(camera_centre) {}

  Radiance Shade(const Hit& hit, const Eigen::Vector3d& view_direction) const {
    Radiance out;
    const Primitive& primitive = scene_.primitives[hit.primitive];
    const Material& m = primitive.material;
    Eigen::Vector3d n = hit.normal;
    if (n.dot(view_direction) > 0) n = -n;  // two-sided: the side facing the camera
    const Eigen::Vector3d albedo = AlbedoAt(m, hit.uv);
    const Eigen::Vector3d v = -view_direction;
    out.ambient = (scene_.ambient * scene_.ambient_colour.cwiseProduct(albedo)).cast<float>();
    out.ambient += Eigen::Vector3f::Constant(static_cast<float>(MirroredRoomLights(scene_, tracer_, m, hit.point, n, view_direction)));
    if (!options_.on) return out;

    const double direct = SheetIrradiance(laser_.emitter, laser_.x_axis, laser_.planes, hit.point, n, true);
    if (direct > 0.0) {
      const Eigen::Vector3d l = (laser_.emitter - hit.point).normalized();
      const double cos_incidence = n.dot(l);
      const Eigen::Vector3d diffuse =
          (direct * cos_incidence * CoatTransmission(m, cos_incidence, n.dot(v))) * albedo.cwiseProduct(options_.colour);
      out.laser = diffuse.cast<float>();
      if (m.specular > 0.0) {
        const Eigen::Vector3d reflected = 2.0 * cos_incidence * n - l;
        const double c = reflected.dot((camera_centre_ - hit.point).normalized());
        if (c > 0.0) out.laser += (m.specular * direct * std::pow(c, m.shininess) * options_.colour).cast<float>();
      }
      out.laser += ((direct * CoatHighlight(m, n, l, v)) * options_.colour).cast<float>();
    }
    // The sheets mirrored once by a coat: a faint ghost line where they land.
    for (const LaserMirror& mirror : laser_.mirrors) {
      if (mirror.primitive == hit.primitive) continue;
      Eigen::Vector3d on_mirror;
      if (!MirrorPoint(mirror, hit.point, &on_mirror)) continue;
      const double mirrored = SheetIrradiance(mirror.emitter, mirror.x_axis, mirror.sheets, hit.point, n, false);
      if (mirrored <= 0.0) continue;
      const Eigen::Vector3d l = (mirror.emitter - hit.point).normalized();
      const Eigen::Vector3d to_emitter = laser_.emitter - on_mirror;
      if (tracer_.Occluded(hit.point, l, 1e-6, (on_mirror - hit.point).norm() - 1e-6) ||
          tracer_.Occluded(on_mirror, to_emitter.normalized(), 1e-6, to_emitter.norm() - 1e-6)) {
        continue;
      }
      const Material& coat = scene_.primitives[mirror.primitive].material;
      const double reflectance = SchlickReflectance(coat.coat, std::abs(mirror.plane.normal.dot(l)));
      const double cos_incidence = n.dot(l);
      out.laser += ((mirrored * reflectance * cos_incidence * CoatTransmission(m, cos_incidence, n.dot(v))) *
                    albedo.cwiseProduct(options_.colour))
                       .cast<float>();
    }
    return out;
  }

 private:
  // The laser's irradiance at `point` (facing the emitter, before the
  // cosine) from sheets fanned out from `emitter` along `x_axis`: 0 beyond
  // the fan, on the far side of the surface (normal n), or, if `shadows`,
  // where the emitter is hidden (a mirrored emitter's path is checked by the
  // caller, which knows where it meets the mirror).
  double SheetIrradiance(const Eigen::Vector3d& emitter, const Eigen::Vector3d& x_axis, const std::vector<Plane>& planes,
                         const Eigen::Vector3d& point, const Eigen::Vector3d& n, bool shadows) const {
    const Eigen::Vector3d to_emitter = emitter - point;
    const double range = to_emitter.norm();
    const Eigen::Vector3d l = to_emitter / range;
    if (n.dot(l) <= 0.0) return 0.0;
    // Position along the fan and its soft ends.
    const double along = std::asin(std::clamp(-l.dot(x_axis), -1.0, 1.0));
    const double beyond = std::abs(along) - (laser_.half_fan - laser_.edge);
    double fan_factor = 1.0;
    if (beyond > 0.0) {
      if (beyond >= laser_.edge) return 0.0;
      const double s = 1.0 - beyond / laser_.edge;
      fan_factor = s * s * (3 - 2 * s);
    }
    const double sigma = std::max(0.3 * laser_.sigma_nominal,
                                  laser_.sigma_nominal + laser_.divergence * (range - laser_.nominal_range));
    double irradiance = 0.0;
    for (size_t i = 0; i < planes.size(); ++i) {
      const double d = planes[i].SignedDistance(point);
      if (std::abs(d) > 6.0 * sigma) continue;
      irradiance += laser_.power[i] * std::exp(-0.5 * d * d / (sigma * sigma)) * (laser_.sigma_nominal / sigma);
    }
    if (irradiance < 1e-7) return 0.0;
    irradiance *= fan_factor * laser_.nominal_range / range;
    if (shadows && tracer_.Occluded(point, l, 1e-6, range - 1e-6)) return 0.0;
    return irradiance;
  }

  const Tracer& tracer_;
  const Scene& scene_;
  const LaserInWorld& laser_;
  const LaserOptions& options_;
  Eigen::Vector3d camera_centre_;
};

void AddSpot(cv::Mat& buffer, const StraySpot& spot) {
  const int r = static_cast<int>(std::ceil(3.0 * spot.radius_px));
  const int x0 = std::max(0, static_cast<int>(spot.pixel.x()) - r), x1 = std::min(buffer.cols - 1, static_cast<int>(spot.pixel.x()) + r);
  const int y0 = std::max(0, static_cast<int>(spot.pixel.y()) - r), y1 = std::min(buffer.rows - 1, static_cast<int>(spot.pixel.y()) + r);
  const double s2 = 2.0 * spot.radius_px * spot.radius_px;
  for (int y = y0; y <= y1; ++y) {
    float* row = buffer.ptr<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const double d2 = (x - spot.pixel.x()) * (x - spot.pixel.x()) + (y - spot.pixel.y()) * (y - spot.pixel.y());
      const float v = static_cast<float>(spot.intensity * std::exp(-d2 / s2));
      for (int c = 0; c < buffer.channels(); ++c) row[x * buffer.channels() + c] += v;
    }
  }
}

}  // namespace

void LaserOptions::Check() const {
  const OptionCheck check("simulated laser");
  check.Rule(power >= 0.0 && std::isfinite(power), "power", power, "finite and ≥ 0");
  for (double p : line_power) check.Rule(p >= 0.0 && std::isfinite(p), "line_power", p, "a list of finite factors ≥ 0");
  check.Rule(sheet_sigma_mm > 0.0 && sheet_sigma_mm < 10.0, "sheet_sigma_mm", sheet_sigma_mm, "in (0, 10) mm");
  check.Rule(std::abs(divergence_mrad) < 100.0, "divergence_mrad", divergence_mrad, "within ±100 mrad");
  check.Rule(fan_edge_deg > 0.0 && fan_edge_deg < 10.0, "fan_edge_deg", fan_edge_deg, "in (0, 10)°");
  check.Rule(colour.minCoeff() >= 0.0 && colour.maxCoeff() <= 1.0, "colour", "three channels of 0…1");
}

void CameraOptions::Check() const {
  const OptionCheck check("simulated camera");
  check.Range("supersampling", supersampling, 1, 16);
  check.Range("blur_sigma_px", blur_sigma_px, 0, 20, "px");
  check.Range("speckle_contrast", speckle_contrast, 0, 1);
  check.Range("speckle_grain_px", speckle_grain_px, 0.3, 20, "px");
  check.Rule(exposure > 0.0 && std::isfinite(exposure), "exposure", exposure, "positive");
  check.Rule(gain > 0.0 && std::isfinite(gain), "gain", gain, "positive");
  check.Rule(full_well_electrons >= 0.0, "full_well_electrons", full_well_electrons, "≥ 0");
  check.Rule(read_noise_electrons >= 0.0, "read_noise_electrons", read_noise_electrons, "≥ 0");
  check.Rule(read_noise_electrons == 0.0 || full_well_electrons > 0.0, "full_well_electrons", full_well_electrons,
             "positive when there is read noise");
  check.Rule(bits == 8 || bits == 10 || bits == 12 || bits == 16, "bits", bits, "8, 10, 12 or 16");
}

void RenderOptions::Check() const {
  camera.Check();
  laser.Check();
}

RenderOptions RenderOptions::Ideal() {
  RenderOptions o;
  o.camera.blur_sigma_px = 0.0;
  o.camera.full_well_electrons = 0.0;
  o.camera.read_noise_electrons = 0.0;
  o.camera.speckle_contrast = 0.0;
  o.camera.bits = 16;
  return o;
}

Eigen::Isometry3d CameraFromWorld(const Sensor& sensor, const Scene& scene) {
  return scene.frame == Scene::Frame::kLaser ? sensor.camera_from_laser() : Eigen::Isometry3d::Identity();
}

Renderer::Renderer(const Sensor& sensor, const Scene& scene, RenderOptions options)
    : sensor_(sensor), scene_(scene), options_(std::move(options)), camera_from_world_(CameraFromWorld(sensor, scene)) {
  options_.Check();
  const size_t factors = options_.laser.line_power.size(), lines = static_cast<size_t>(sensor_.plane_count());
  if (factors != 0 && factors != lines) {
    throw Error("simulated laser: line_power gives " + std::to_string(factors) + " factor(s) for a sensor with " + std::to_string(lines) +
                " laser line(s); give one factor per line");
  }
}

void Renderer::RenderRadiance(uint64_t seed, cv::Mat* ambient_out, cv::Mat* laser_out) const {
  const PinholeCamera& camera = sensor_.camera();
  const int width = camera.width(), height = camera.height();
  const int channels = options_.camera.colour ? 3 : 1;
  cv::Mat ambient(height, width, CV_32FC(channels), cv::Scalar::all(0));
  cv::Mat laser(height, width, CV_32FC(channels), cv::Scalar::all(0));

  const Tracer tracer(scene_);
  const RayGrid rays(camera);
  const Eigen::Isometry3d world_from_camera = camera_from_world_.inverse();
  const Eigen::Matrix3d world_r = world_from_camera.linear();
  const Eigen::Vector3d centre = world_from_camera.translation();
  const LaserInWorld laser_world = PrepareLaser(sensor_, scene_, world_from_camera, options_.laser);
  const Shader shader(tracer, scene_, laser_world, options_.laser, centre);
  const int n = options_.camera.supersampling;
  const bool jitter = options_.camera.jitter;
  const float weight = 1.0f / (n * n);

  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  cv::parallel_for_(cv::Range(0, tiles_x * tiles_y), [&](const cv::Range& range) {
    for (int tile = range.start; tile < range.end; ++tile) {
      const int tx = tile % tiles_x, ty = tile / tiles_x;
      const int x0 = tx * kTile, y0 = ty * kTile;
      const int x1 = std::min(width, x0 + kTile), y1 = std::min(height, y0 + kTile);
      Eigen::Vector2d lo, hi;
      rays.Bounds(x0 - 0.5, y0 - 0.5, x1 - 0.5, y1 - 0.5, &lo, &hi);
      lo -= Eigen::Vector2d::Constant(1e-4);
      hi += Eigen::Vector2d::Constant(1e-4);
      const std::vector<int> candidates = tracer.CandidatesInView(camera_from_world_, lo, hi);
      if (candidates.empty()) continue;
      for (int y = y0; y < y1; ++y) {
        float* ambient_row = ambient.ptr<float>(y);
        float* laser_row = laser.ptr<float>(y);
        for (int x = x0; x < x1; ++x) {
          std::optional<Random> random;
          if (jitter) random.emplace(seed, kStreamJitter + static_cast<uint64_t>(y) * width + x);
          Eigen::Vector3f sum_ambient(0, 0, 0), sum_laser(0, 0, 0);
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
              const double ox = jitter ? random->Uniform() : 0.5, oy = jitter ? random->Uniform() : 0.5;
              const Eigen::Vector2d r = rays.At(x - 0.5 + (i + ox) / n, y - 0.5 + (j + oy) / n);
              const Eigen::Vector3d direction = (world_r * Eigen::Vector3d(r.x(), r.y(), 1.0)).normalized();
              Hit hit;
              if (!tracer.Trace(centre, direction, 1e-6, 1e12, &hit, &candidates)) continue;
              const Radiance radiance = shader.Shade(hit, direction);
              sum_ambient += radiance.ambient;
              sum_laser += radiance.laser;
            }
          }
          if (channels == 1) {
            ambient_row[x] = sum_ambient.mean() * weight;
            laser_row[x] = sum_laser.sum() / options_.laser.colour.cast<float>().sum() * weight;
          } else {
            // OpenCV's channel order: B, G, R.
            for (int c = 0; c < 3; ++c) {
              ambient_row[3 * x + c] = sum_ambient[2 - c] * weight;
              laser_row[3 * x + c] = sum_laser[2 - c] * weight;
            }
          }
        }
      }
    }
  });
  *ambient_out = ambient;
  *laser_out = laser;
}

cv::Mat Renderer::Speckle(uint64_t seed) const {
  // Fully developed speckle: |E|² of a complex Gaussian field correlated over
  // the grain size, normalised to mean 1, then mixed with 1 by the contrast.
  const int width = sensor_.camera().width(), height = sensor_.camera().height();
  cv::Mat re(height, width, CV_32F), im(height, width, CV_32F);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      Random random(seed, kStreamSpeckle + y);
      float* a = re.ptr<float>(y);
      float* b = im.ptr<float>(y);
      for (int x = 0; x < width; ++x) {
        a[x] = static_cast<float>(random.Normal());
        b[x] = static_cast<float>(random.Normal());
      }
    }
  });
  const double grain = options_.camera.speckle_grain_px;
  cv::GaussianBlur(re, re, cv::Size(0, 0), grain, grain, cv::BORDER_REFLECT);
  cv::GaussianBlur(im, im, cv::Size(0, 0), grain, grain, cv::BORDER_REFLECT);
  // A normalised Gaussian kernel of σ leaves each component with variance ≈ 1/(4πσ²).
  const double mean_intensity = 2.0 / (4.0 * M_PI * grain * grain);
  cv::Mat intensity = (re.mul(re) + im.mul(im)) * (1.0 / mean_intensity);
  const double c = options_.camera.speckle_contrast;
  return intensity * c + (1.0 - c);
}

cv::Mat Renderer::Expose(const cv::Mat& radiance, uint64_t seed, uint64_t stream) const {
  const CameraOptions& o = options_.camera;
  const int max_value = (1 << o.bits) - 1;
  const int depth = o.bits == 8 ? CV_8U : CV_16U;
  cv::Mat out(radiance.rows, radiance.cols, CV_MAKETYPE(depth, radiance.channels()));
  const int values_per_row = radiance.cols * radiance.channels();
  cv::parallel_for_(cv::Range(0, radiance.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      Random random(seed, stream + y);
      const float* in = radiance.ptr<float>(y);
      for (int k = 0; k < values_per_row; ++k) {
        double signal = std::max(0.0, static_cast<double>(in[k]) * o.exposure);
        if (o.full_well_electrons > 0.0) {
          const double electrons = signal * o.full_well_electrons;
          const double noise = std::sqrt(electrons + o.read_noise_electrons * o.read_noise_electrons) * random.Normal();
          signal = (electrons + noise) / o.full_well_electrons;
        }
        const double value = std::clamp(std::round(o.gain * signal * max_value), 0.0, static_cast<double>(max_value));
        if (depth == CV_8U) {
          out.ptr<uint8_t>(y)[k] = static_cast<uint8_t>(value);
        } else {
          out.ptr<uint16_t>(y)[k] = static_cast<uint16_t>(value);
        }
      }
    }
  });
  return out;
}

RenderedFrame Renderer::Render(uint64_t seed, bool with_laser_off) const {
  cv::Mat ambient, laser;
  RenderRadiance(seed, &ambient, &laser);
  const double blur = options_.camera.blur_sigma_px;
  if (blur > 0.0) {
    cv::GaussianBlur(ambient, ambient, cv::Size(0, 0), blur, blur, cv::BORDER_REFLECT);
    cv::GaussianBlur(laser, laser, cv::Size(0, 0), blur, blur, cv::BORDER_REFLECT);
  }
  if (options_.laser.on && options_.camera.speckle_contrast > 0.0) {
    cv::Mat speckle = Speckle(seed);
    if (laser.channels() == 3) cv::cvtColor(speckle, speckle, cv::COLOR_GRAY2BGR);
    laser = laser.mul(speckle);
  }
  for (const StraySpot& spot : scene_.stray_spots) {
    if (spot.in_laser_off) {
      AddSpot(ambient, spot);
    } else if (options_.laser.on) {
      AddSpot(laser, spot);
    }
  }
  RenderedFrame frame;
  frame.image = Expose(options_.laser.on ? cv::Mat(ambient + laser) : ambient, seed, kStreamNoiseOn);
  if (with_laser_off) frame.laser_off = Expose(ambient, seed, kStreamNoiseOff);
  return frame;
}

}  // namespace monosl::sim
