// A surface module: the plane angle and distance of surface/, each frame's
// stripe points drawn where they were seen.
#include <opencv2/imgproc.hpp>

#include "monosl/io/overlay.h"
#include "monosl/io/stripes_output.h"
#include "monosl/io/surface_output.h"
#include "monosl/station/measurer.h"
#include "monosl/surface/surface_measurement.h"

namespace monosl::station {
namespace {

class SurfaceMeasurer : public Measurer {
 public:
  SurfaceMeasurer(const ModuleConfig& /*config*/, const Sensor& sensor) : sensor_(sensor) { options_.Check(); }

  Measurement Measure(const acquire::Frame& frame) override { return MeasureFrames({frame}); }

  // The frames' stripes fused into one plane (the surface measurement of several views in one place).
  Measurement Combine(const std::vector<acquire::Frame>& frames, const std::vector<Measurement>& /*parts*/) override {
    return MeasureFrames(frames);
  }

  std::vector<std::string> ValueNames() const override { return {"angle_deg", "distance_mm", "rms_mm"}; }

 private:
  Measurement MeasureFrames(const std::vector<acquire::Frame>& frames) {
    std::vector<cv::Mat> images, backgrounds;
    std::vector<std::string> names;
    surface::SurfaceOptions options = options_;
    for (const acquire::Frame& f : frames) {
      images.push_back(f.image);
      if (!f.background.empty()) backgrounds.push_back(f.background);
      names.push_back(f.name);
      if (f.bayer != BayerPattern::kNone) options.stripes.bayer = f.bayer;
    }
    if (backgrounds.size() != images.size()) backgrounds.clear();
    const surface::SurfaceMeasurement m = surface::MeasureSurface(sensor_, images, backgrounds, {}, options);
    using S = surface::PlaneStatus;
    const bool in_range = m.plane.status != S::kNoStripes && m.plane.status != S::kOutOfRange;
    return Measurement{io::SurfaceToJson(m, names), in_range, Overlay(frames.back().image, m), {}};
  }

  // The last frame's stripe points, projected back into it.
  cv::Mat Overlay(const cv::Mat& image, const surface::SurfaceMeasurement& m) const {
    cv::Mat canvas = io::OverlayCanvas(image);
    const int last = static_cast<int>(m.frames.size()) - 1;
    for (const surface::CloudPoint& p : m.cloud) {
      if (p.frame != last) continue;
      const Eigen::Vector2d pixel = sensor_.camera().Project(sensor_.camera_from_laser() * p.position);
      cv::circle(canvas, cv::Point(cvRound(pixel.x()), cvRound(pixel.y())), 2, io::PlaneColour(p.plane), cv::FILLED);
    }
    return canvas;
  }

  Sensor sensor_;
  surface::SurfaceOptions options_;
};

}  // namespace

std::unique_ptr<Measurer> MakeSurfaceMeasurer(const ModuleConfig& config, const Sensor& sensor) {
  return std::make_unique<SurfaceMeasurer>(config, sensor);
}

}  // namespace monosl::station
