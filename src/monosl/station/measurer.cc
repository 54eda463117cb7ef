#include "monosl/station/measurer.h"

#include <opencv2/imgproc.hpp>

namespace monosl::station {

std::unique_ptr<Measurer> MakeMeasurer(const ModuleConfig& config, const Sensor& sensor) {
  switch (config.kind) {
    case MeasurementKind::kGapFlush: return MakeGapFlushMeasurer(config, sensor);
    case MeasurementKind::kSurface: return MakeSurfaceMeasurer(config, sensor);
    case MeasurementKind::kSlip: return MakeSlipMeasurer(config, sensor);
  }
  return nullptr;
}

cv::Mat ShrinkForPage(const cv::Mat& overlay, int max_width) {
  if (overlay.cols <= max_width) return overlay;
  cv::Mat small;
  const double scale = static_cast<double>(max_width) / overlay.cols;
  cv::resize(overlay, small, cv::Size(), scale, scale, cv::INTER_AREA);
  return small;
}

}  // namespace monosl::station
