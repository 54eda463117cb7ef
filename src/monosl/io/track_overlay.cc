// track: the overlay drawing of the results.
#include "monosl/io/track_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"

namespace monosl::io {

namespace {

cv::Point Pixel(const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); }

}  // namespace

void DrawTrackState(cv::Mat* canvas, const track::TrackState& s) {
  const cv::Scalar target(0, 0, 255), colour_cue(0, 200, 255), shape_cue(255, 160, 0), window(0, 255, 0);
  if (s.found) {
    constexpr int kShift = 4;  // sub-pixel drawing
    constexpr double kScale = 1 << kShift;
    cv::ellipse(*canvas, cv::Point(static_cast<int>(std::lround(s.centre.x() * kScale)), static_cast<int>(std::lround(s.centre.y() * kScale))),
                cv::Size(static_cast<int>(std::lround(s.radius * kScale)), static_cast<int>(std::lround(s.radius * s.axis_ratio * kScale))),
                s.angle_deg, 0, 360, target, 2, cv::LINE_AA, kShift);
    cv::rectangle(*canvas, s.window, window, 1);
  }
  if (s.colour_valid) cv::drawMarker(*canvas, Pixel(s.colour_centre), colour_cue, cv::MARKER_TILTED_CROSS, 9, 1);
  if (s.shape_valid) cv::drawMarker(*canvas, Pixel(s.shape_centre), shape_cue, cv::MARKER_CROSS, 9, 1);
  char label[96];  // ASCII: OpenCV's fonts have no degree sign or rho
  std::snprintf(label, sizeof label, "%d %s%s  colour %.2f  shape %.2f", s.frame, track::ToString(s.mode), s.lost ? " LOST" : "", s.rho_colour,
                s.rho_shape);
  cv::putText(*canvas, label, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, s.found ? target : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

}  // namespace monosl::io
