// A slip module: a grasped object's slip since the first frame of its source
// (thesis ch. 4), one reading per frame.
#include "monosl/core/error.h"
#include "monosl/io/overlay.h"
#include "monosl/io/slip_output.h"
#include "monosl/slip/face_pose.h"
#include "monosl/slip/features.h"
#include "monosl/slip/slip_tracker.h"
#include "monosl/station/measurer.h"

namespace monosl::station {
namespace {

class SlipMeasurer : public Measurer {
 public:
  SlipMeasurer(const ModuleConfig& config, const Sensor& sensor) : sensor_(sensor), tracker_(config.slip_threshold_mm) {
    if (sensor.plane_count() != 1) {
      throw Error("module " + config.name + ": slip sensing needs a one-line sensor; " + config.sensor + " has " +
                  std::to_string(sensor.plane_count()) + " laser planes");
    }
  }

  Measurement Measure(const acquire::Frame& frame) override {
    const slip::SlipFeatures features = slip::DetectSlipFeatures(frame.image, sensor_);
    const slip::FacePose pose = slip::EstimateFacePose(features, sensor_);
    const slip::SlipReading reading = tracker_.Update(pose);
    Measurement m{io::SlipReadingToJson(reading, pose), features.found(), io::OverlayCanvas(frame.image), {}};
    io::DrawSlipFeatures(&m.overlay, features, reading);
    return m;
  }

  Measurement Combine(const std::vector<acquire::Frame>& /*frames*/, const std::vector<Measurement>& parts) override {
    return parts.back();  // the configuration allows combine: 1 only
  }

  void Restart() override { tracker_.Reset(); }

  std::vector<std::string> ValueNames() const override { return {"slip_mm", "increment_mm", "rotation_deg"}; }

 private:
  Sensor sensor_;
  slip::SlipTracker tracker_;
};

}  // namespace

std::unique_ptr<Measurer> MakeSlipMeasurer(const ModuleConfig& config, const Sensor& sensor) {
  return std::make_unique<SlipMeasurer>(config, sensor);
}

}  // namespace monosl::station
