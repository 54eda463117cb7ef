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

nlohmann::json SlipReadingToJson(const slip::SlipReading& r, const slip::FacePose& pose) {
  nlohmann::json j = {{"frame", r.frame}, {"status", ToString(r.status)}};
  if (!r.measured) {
    j["reason"] = r.reason;
    return j;
  }
  j["slip_mm"] = Rounded(r.slip_mm, 4);
  j["increment_mm"] = Rounded(r.increment_mm, 4);
  j["rotation_deg"] = Rounded(r.rotation_deg, 4);
  j["event"] = r.event;
  j["displacement_mm"] = Rounded(r.displacement_mm, 4);
  j["normal_mm"] = Rounded(r.normal_mm, 4);
  j["edge_length_mm"] = Rounded(r.edge_length_mm, 3);
  const Eigen::Vector3d c = pose.reference();
  j["reference_mm"] = {Rounded(c.x(), 4), Rounded(c.y(), 4), Rounded(c.z(), 4)};
  const Eigen::Vector3d& n = pose.face.normal;
  j["face_normal"] = {Rounded(n.x(), 6), Rounded(n.y(), 6), Rounded(n.z(), 6)};
  return j;
}

std::string SlipReadingSummary(const slip::SlipReading& r) {
  char line[256];
  if (!r.measured) {
    std::snprintf(line, sizeof line, "frame %4d  %s: %s", r.frame, ToString(r.status), r.reason.c_str());
  } else {
    std::snprintf(line, sizeof line, "frame %4d  slip %7.3f mm  increment %6.3f mm  rotation %+6.2f°  normal %+6.3f mm%s", r.frame,
                  r.slip_mm, r.increment_mm, r.rotation_deg, r.normal_mm, r.event ? "  SLIP EVENT" : "");
  }
  return line;
}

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
