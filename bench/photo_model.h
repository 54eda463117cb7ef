#pragma once

// The second image model of the condition sweep, independent of the
// simulator's lighting. The simulator gives only the laser's light on the
// specimen (its geometry, the paint's albedo, occlusion); everything else is
// made here: a real photograph as the room seen by the camera, speckle, the
// paint's texture, round stray lights that saturate (drawn afresh in each
// exposure, as a lamp, a reflection or a person moving between the laser-on
// and laser-off frames would be), the laser's leakage into the colour
// channels it does not own, shot and read noise, gain and quantisation.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace monosl::bench {

struct DrawnSensor;

// What makes a frame hard; each frame is drawn in one class (all of them
// carry a photograph, speckle and texture).
enum class PhotoCondition {
  kStrayLights,  // one to four saturating white glows per exposure
  kDarkPaint,    // black paint (albedo about 0.06) at gain 6–8
  kBrightRoom,   // room light twice the laser's peak in the laser's own channel
  kColourCast,   // room light tinted towards the laser's colour
  kEverything,   // dark-ish paint, stray lights, a bright tinted room at once
};
const char* ToString(PhotoCondition condition);
constexpr int kPhotoConditionCount = 5;

// A round glow: Gaussian, white or nearly so, its peak in full scales (above 1 saturates).
struct Glow {
  Eigen::Vector2d centre{0, 0};
  double sigma_px = 10;
  double peak = 2;
  Eigen::Vector3d rgb{1, 1, 1};
};

struct PhotoConditions {
  PhotoCondition condition = PhotoCondition::kStrayLights;
  std::string photograph;            // the scene's photograph (a file)
  double zoom = 1.0;                 // photograph pixels per image pixel …
  Eigen::Vector2d offset{0, 0};      // … and where the image's corner lies in it
  bool mirrored = false;
  double room_to_laser = 0.5;        // the room's mean level in the laser's channel over the laser's peak there
  Eigen::Vector3d room_cast{1, 1, 1};  // gains of the room light per channel (R, G, B)
  Eigen::Vector3d leakage{1, 0.12, 0.05};  // the laser's light in (R, G, B)
  double gain = 1.0;
  double laser_peak = 0.4;           // the laser's peak on the paint after gain, full scales (speckle aside), at most …
  double exposure_top = 0.85;        // … as a user exposes: the room's brightest (99th percentile) plus the laser's peak
                                     // reach this share of full scale at most
  double speckle = 0.3, grain_px = 1.0;
  double texture = 0.15;             // the paint's albedo varies with the photograph by this share
  double blur_px = 0.8;
  std::vector<Glow> glows_on, glows_off;
  double albedo = NAN;               // the paint's albedo where the condition sets it, else NaN (the frame's own)
  bool laser_off = false;            // a laser-off frame comes with the laser-on one
  std::string Describe() const;
};

// The *.jpg photographs of a folder, sorted; throws monosl::Error when it has none.
std::vector<std::string> Photographs(const std::string& folder);

// Draws a frame's conditions from its seed.
PhotoConditions DrawPhotoConditions(const DrawnSensor& sensor, uint64_t seed, const std::vector<std::string>& photographs);

// The laser-on (and, when `off` is given, laser-off) frames of a sensor's
// camera from the laser's radiance on the specimen (CV_32FC1, the
// simulator's units: 1 = full scale on white paint at gain 1).
void ComposePhotoFrames(const DrawnSensor& sensor, const cv::Mat& laser_radiance, const PhotoConditions& conditions, uint64_t seed,
                        cv::Mat* on, cv::Mat* off);

}  // namespace monosl::bench
