#include "monosl/io/circles_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <string>

#include "monosl/core/json_values.h"

namespace monosl::io {

nlohmann::json CirclesToJson(const std::vector<circles::Circle>& found) {
  nlohmann::json list = nlohmann::json::array();
  for (const circles::Circle& c : found) {
    list.push_back({{"x", Rounded(c.centre.x(), 3)}, {"y", Rounded(c.centre.y(), 3)}, {"r", Rounded(c.radius, 3)},
                    {"score", Rounded(c.score, 3)}, {"axis_ratio", Rounded(c.axis_ratio, 3)},
                    {"complete", c.complete}});
  }
  return {{"circles", list}};
}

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
