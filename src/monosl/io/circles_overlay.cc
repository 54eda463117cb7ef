// circles: the overlay drawing of the results.
#include "monosl/io/circles_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <string>

#include "monosl/core/json_values.h"

namespace monosl::io {

void DrawCircles(cv::Mat* canvas, const std::vector<circles::Circle>& found, const cv::Scalar& colour) {
  constexpr int kShift = 4;  // sub-pixel drawing
  for (size_t i = 0; i < found.size(); ++i) {
    const circles::Circle& c = found[i];
    const cv::Point centre(static_cast<int>(std::lround(c.centre.x() * (1 << kShift))), static_cast<int>(std::lround(c.centre.y() * (1 << kShift))));
    cv::circle(*canvas, centre, static_cast<int>(std::lround(c.radius * (1 << kShift))), colour, 1, cv::LINE_AA, kShift);
    cv::drawMarker(*canvas, cv::Point(static_cast<int>(std::lround(c.centre.x())), static_cast<int>(std::lround(c.centre.y()))), colour,
                   cv::MARKER_CROSS, 7, 1);
    cv::putText(*canvas, std::to_string(i + 1), cv::Point(static_cast<int>(c.centre.x() + 0.7 * c.radius), static_cast<int>(c.centre.y() - 0.7 * c.radius)),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
  }
}

}  // namespace monosl::io
