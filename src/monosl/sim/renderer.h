#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/sim/scene.h"

namespace monosl::sim {

// The laser as the renderer sees it: the sensor's planes, lit from the laser
// frame's origin (the emitter), each sheet a Gaussian across its plane.
struct LaserOptions {
  bool on = true;
  double power = 0.8;               // peak irradiance of a line on a surface facing the emitter at the
                                    // nominal distance; a white (albedo 1) surface then reads `power` of full scale
  std::vector<double> line_power;   // per-line factors, one per laser line; empty = all 1
  Eigen::Vector3d colour{1.0, 0.08, 0.04};  // RGB of the laser light (colour cameras)
  double sheet_sigma_mm = 0.05;     // Gaussian σ of each sheet's thickness at the nominal distance
  double divergence_mrad = 0.2;     // σ grows (or shrinks) by this much per mm of range from the nominal distance
  double fan_edge_deg = 0.5;        // soft fall-off at the fan's ends
  void Check() const;
};

// The camera as the renderer sees it: sampling, optics and sensor noise.
struct CameraOptions {
  int supersampling = 2;            // n×n samples per pixel
  bool jitter = false;              // stratified jitter of the samples (seeded)
  double blur_sigma_px = 0.5;       // Gaussian optical blur; 0 = none
  double speckle_contrast = 0.0;    // 0 = no speckle, 1 = fully developed
  double speckle_grain_px = 1.0;    // speckle correlation length
  double exposure = 1.0;            // scales all light before the sensor
  double gain = 1.0;                // amplifies signal and noise
  double full_well_electrons = 12000;  // shot noise from this many electrons at full scale; 0 = none
  double read_noise_electrons = 8.0;   // Gaussian read noise; 0 = none
  int bits = 8;                     // 8 → CV_8U, 10/12/16 → CV_16U with values up to 2^bits − 1
  bool colour = false;              // BGR output (OpenCV order) instead of mono
  void Check() const;
};

struct RenderOptions {
  CameraOptions camera;
  LaserOptions laser;
  // Turns off everything that is not geometry: noise, blur, speckle; 16-bit output.
  static RenderOptions Ideal();
  void Check() const;
};

struct RenderedFrame {
  cv::Mat image;      // laser on (when the laser is on)
  cv::Mat laser_off;  // same scene, laser off, independent noise; empty unless asked for
};

// Ray-casts a scene as the sensor's camera sees it.
class Renderer {
 public:
  // Throws monosl::Error for invalid options.
  Renderer(const Sensor& sensor, const Scene& scene, RenderOptions options);

  RenderedFrame Render(uint64_t seed, bool with_laser_off = false) const;

  // Noise-free radiance buffers (CV_32FC1 or CV_32FC3, full scale = 1): what
  // the sensor receives before blur, speckle and noise.
  void RenderRadiance(uint64_t seed, cv::Mat* ambient, cv::Mat* laser) const;

  const RenderOptions& options() const { return options_; }
  const Eigen::Isometry3d& camera_from_world() const { return camera_from_world_; }

 private:
  cv::Mat Expose(const cv::Mat& radiance, uint64_t seed, uint64_t stream) const;
  cv::Mat Speckle(uint64_t seed) const;

  const Sensor& sensor_;
  const Scene& scene_;
  RenderOptions options_;
  Eigen::Isometry3d camera_from_world_;
};

// The pose of the scene's world frame in the camera frame.
Eigen::Isometry3d CameraFromWorld(const Sensor& sensor, const Scene& scene);

}  // namespace monosl::sim
