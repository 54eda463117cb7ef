// slip: the overlay drawing of the results.
#include "monosl/io/slip_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

namespace {

cv::Point2f At(const Eigen::Vector2d& p) { return cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())); }

}  // namespace

void DrawSlipFeatures(cv::Mat* canvas, const slip::SlipFeatures& f, const slip::SlipReading& r) {
  const cv::Scalar edge_colour(255, 200, 0), laser_colour(0, 0, 255), corner_colour(0, 255, 0);
  for (const auto& points : f.edge_points) {
    for (const Eigen::Vector2d& p : points) cv::circle(*canvas, At(p), 1, edge_colour, cv::FILLED);
  }
  for (size_t k = 0; k < f.laser_points.size(); k += 2) cv::circle(*canvas, At(f.laser_points[k]), 1, laser_colour, cv::FILLED);
  if (f.found()) {
    cv::line(*canvas, At(f.corners[0]), At(f.corners[1]), corner_colour, 1, cv::LINE_AA);
    for (int k = 0; k < 2; ++k) {
      cv::line(*canvas, At(f.corners[k]), At(f.crossings[k]), corner_colour, 1, cv::LINE_AA);
      cv::drawMarker(*canvas, At(f.corners[k]), corner_colour, cv::MARKER_CROSS, 15, 2);
      cv::drawMarker(*canvas, At(f.crossings[k]), laser_colour, cv::MARKER_TILTED_CROSS, 11, 2);
    }
    cv::drawMarker(*canvas, At(0.5 * (f.corners[0] + f.corners[1])), cv::Scalar(0, 255, 255), cv::MARKER_DIAMOND, 15, 2);
  }
  std::string text = SlipReadingSummary(r);
  for (size_t at; (at = text.find("°")) != std::string::npos;) text.replace(at, std::string("°").size(), " deg");  // not in the Hershey fonts
  const double scale = std::max(0.35, canvas->cols / 2200.0);
  cv::putText(*canvas, text, cv::Point(10, static_cast<int>(30 * scale)), cv::FONT_HERSHEY_SIMPLEX, scale,
              r.event ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace monosl::io
