#pragma once

// The condition sweep of bench_conditions: randomly drawn sensor designs and
// frames (gap & flush joints and planes) under the conditions plant and lab
// cameras see, each with what a right answer is.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/core/sensor.h"
#include "monosl/core/sensor_design.h"
#include "monosl/sim/renderer.h"
#include "photo_model.h"

namespace monosl::bench {

// How a frame's image is made from its scene: by the simulator's renderer
// alone, or by the photo model (photo_model.h), which takes only the laser's
// light from the simulator and makes the rest itself.
enum class ImageModel { kSimulator, kPhotographs };
const char* ToString(ImageModel model);

// A drawn sensor and how its camera delivers frames.
struct DrawnSensor {
  int index = 0;
  SensorDesign design;
  Sensor sensor;
  int bits = 8;          // 8, or 12 in a 16-bit image
  bool colour = false;   // BGR camera, no band-pass filter
  Eigen::Vector3d laser_rgb{1.0, 0.08, 0.04};
  std::string summary;   // one line for the report
};

// What a right answer to a frame is, from its truth.
enum class Expected {
  kMeasure,     // every laser line in view and in range: a measurement
  kOutOfRange,  // every line in view, beyond the working range: out_of_range
  kUndecided,   // fewer lines in view than the sensor has: ambiguous, unless geometry decides
  kNoAnswer,    // too few stripes cross the joint (or reach the surface) for any measurement
};
const char* ToString(Expected expected);

struct DrawnFrame {
  std::string kind;  // "gapflush" or "plane"
  int sensor = 0;
  uint64_t seed = 0;
  std::map<std::string, std::string> scene;  // built-in scene parameters
  sim::RenderOptions render;
  bool laser_off = false;                    // a laser-off image comes with the frame
  std::string conditions;                    // a short description for the report
  std::string condition_class;               // what makes the frame hard, for the per-class report
  ImageModel model = ImageModel::kSimulator;
  PhotoConditions photo;                     // the photo model's conditions
};

// The drawn sensors (fixed seeds) and frames per sensor of each kind.
std::vector<DrawnSensor> DrawSensors(int count, uint64_t seed);
std::vector<DrawnFrame> DrawFrames(const std::vector<DrawnSensor>& sensors, int gapflush_per_sensor, int planes_per_sensor,
                                   uint64_t seed);

// Gap & flush frames on glossy clear-coat paint (class "glossy clear coat"):
// highlights, lamps mirrored in the coat, a mirror bounce of the laser.
std::vector<DrawnFrame> DrawGlossyFrames(const std::vector<DrawnSensor>& sensors, int per_sensor, uint64_t seed);

// The photo model's frames: the same kinds of scene, planes tilted up to
// 45°, each with its photo conditions (the paint's albedo and the laser-off
// frame drawn with them); the simulator's own stray spots and texture are
// off. The glossy frames keep their coat's highlights and mirror bounce;
// the photograph stands for the rest of the light, mirrored lamps too.
std::vector<DrawnFrame> DrawPhotoFrames(const std::vector<DrawnSensor>& sensors, int gapflush_per_sensor, int planes_per_sensor,
                                        int glossy_per_sensor, uint64_t seed, const std::vector<std::string>& photographs);

// Planes just beyond either end of the working range, where the outer lines
// leave the frame and shifted assignments fit too: for how well geometry
// tells them apart. Sensors with four lines or more.
std::vector<DrawnFrame> DrawIdentityFrames(const std::vector<DrawnSensor>& sensors, int per_sensor, uint64_t seed);

// Renders a frame by its image model into `folder` (image.png,
// image_off.png, sensor.yaml, truth.json with the frame's expected outcome
// and visible lines); skips the work when the folder already holds this frame.
void RenderFrame(const DrawnSensor& sensor, const DrawnFrame& frame, const std::string& folder);

}  // namespace monosl::bench
