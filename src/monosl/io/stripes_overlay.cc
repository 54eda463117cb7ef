// stripes: the overlay drawing of the results.
#include "monosl/io/stripes_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

cv::Scalar PlaneColour(int plane) {
  static const cv::Scalar colours[] = {{255, 80, 0}, {0, 200, 0}, {0, 140, 255}, {255, 0, 200}, {0, 230, 230},
                                       {255, 255, 0}, {120, 0, 255}, {0, 80, 255}};
  if (plane < 0) return {160, 160, 160};
  return colours[plane % 8];
}

void DrawStripes(cv::Mat* canvas, const stripe::StripeResult& result) {
  const int thickness = std::max(1, canvas->cols / 1000);
  cv::rectangle(*canvas, result.roi, cv::Scalar(80, 80, 80), thickness);
  for (const stripe::StripePiece& p : result.pieces) {
    const cv::Scalar colour = PlaneColour(p.plane);
    std::vector<cv::Point> line;
    for (const stripe::StripePoint& s : p.points) line.emplace_back(static_cast<int>(std::lround(s.pixel.x())), static_cast<int>(std::lround(s.pixel.y())));
    cv::polylines(*canvas, line, false, colour, thickness, cv::LINE_AA);
    for (const Eigen::Vector2d& e : p.ends) {
      cv::drawMarker(*canvas, cv::Point(static_cast<int>(std::lround(e.x())), static_cast<int>(std::lround(e.y()))), colour,
                     cv::MARKER_CROSS, 10 * thickness, thickness);
    }
    const Eigen::Vector2d& mid = p.points[p.points.size() / 2].pixel;
    cv::putText(*canvas, p.plane >= 0 ? std::to_string(p.plane) : "?", cv::Point(static_cast<int>(mid.x()), static_cast<int>(mid.y()) - 6 * thickness),
                cv::FONT_HERSHEY_SIMPLEX, 0.5 * thickness, colour, thickness, cv::LINE_AA);
  }
}

}  // namespace monosl::io
