#include "monosl/io/gapflush_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"

namespace monosl::io {
using nlohmann::json;

json GapFlushToJson(const gapflush::GapFlushResult& r) {
  json out;
  out["status"] = ToString(r.status);
  if (!r.reason.empty()) out["reason"] = r.reason;
  out["gap_mm"] = JsonNumber(r.gap_mm);
  out["flush_mm"] = JsonNumber(r.flush_mm);
  out["gap_spread_mm"] = r.gap_spread_mm;
  out["flush_spread_mm"] = r.flush_spread_mm;
  out["verdict"] = ToString(r.verdict);
  out["distance_mm"] = JsonNumber(r.distance_mm);
  out["milliseconds"] = r.milliseconds;
  out["stripe_milliseconds"] = r.stripe_result.milliseconds;
  out["images_total"] = r.images_total;
  out["images_used"] = r.images_used;
  out["joint_direction"] = JsonVector(r.joint_direction);
  out["joint_direction_assumed"] = r.joint_direction_assumed;
  out["reference_normal"] = JsonVector(r.reference_surface.normal);
  out["measured_normal"] = JsonVector(r.measured_surface.normal);
  json stripes = json::array();
  for (const gapflush::StripeGapFlush& s : r.stripes) {
    json j{{"plane", s.plane}, {"gap_mm", JsonNumber(s.gap_mm)}, {"flush_mm", JsonNumber(s.flush_mm)}, {"used", s.used},
           {"reference_edge_mm", JsonVector(s.reference_edge)}, {"measured_edge_mm", JsonVector(s.measured_edge)},
           {"reference_edge_px", {s.reference_edge_px.x(), s.reference_edge_px.y()}},
           {"measured_edge_px", {s.measured_edge_px.x(), s.measured_edge_px.y()}}};
    if (!s.note.empty()) j["note"] = s.note;
    stripes.push_back(j);
  }
  out["stripes"] = stripes;
  return out;
}

std::string GapFlushSummary(const gapflush::GapFlushResult& r) {
  char text[512];
  int used = 0;
  for (const auto& s : r.stripes) used += s.used;
  if (!std::isfinite(r.gap_mm)) {
    std::snprintf(text, sizeof text, "no measurement: %s — %s", ToString(r.status), r.reason.c_str());
    return text;
  }
  std::snprintf(text, sizeof text, "gap %.3f mm  flush %+.3f mm  (sd %.3f / %.3f mm, %d of %zu stripes%s, %.0f mm away)  %s%s%s",
                r.gap_mm, r.flush_mm, r.gap_spread_mm, r.flush_spread_mm, used, r.stripes.size(),
                r.images_total > 1 ? (", " + std::to_string(r.images_used) + " of " + std::to_string(r.images_total) + " images").c_str() : "",
                r.distance_mm, ToString(r.status), r.verdict != gapflush::Verdict::kNone ? ", " : "",
                r.verdict != gapflush::Verdict::kNone ? ToString(r.verdict) : "");
  std::string out = text;
  if (r.status != gapflush::GapFlushStatus::kOk) out += " — " + r.reason;
  return out;
}

void DrawGapFlush(cv::Mat* canvas, const gapflush::GapFlushResult& r) {
  DrawStripes(canvas, r.stripe_result);
  const int thickness = std::max(1, canvas->cols / 800);
  const double scale = 0.4 * thickness;
  for (const gapflush::StripeGapFlush& s : r.stripes) {
    const cv::Scalar colour = s.used ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
    const cv::Point a(static_cast<int>(std::lround(s.reference_edge_px.x())), static_cast<int>(std::lround(s.reference_edge_px.y())));
    const cv::Point b(static_cast<int>(std::lround(s.measured_edge_px.x())), static_cast<int>(std::lround(s.measured_edge_px.y())));
    cv::drawMarker(*canvas, a, colour, cv::MARKER_TILTED_CROSS, 16 * thickness, thickness);
    cv::drawMarker(*canvas, b, colour, cv::MARKER_TILTED_CROSS, 16 * thickness, thickness);
    cv::line(*canvas, a, b, colour, thickness);
    char label[64];
    std::snprintf(label, sizeof label, "G %.3f F %+.3f", s.gap_mm, s.flush_mm);
    cv::putText(*canvas, label, cv::Point(b.x + 12 * thickness, b.y - 8 * thickness), cv::FONT_HERSHEY_SIMPLEX, scale, colour,
                thickness, cv::LINE_AA);
  }
  const std::string summary = GapFlushSummary(r);
  cv::rectangle(*canvas, cv::Rect(0, 0, canvas->cols, 34 * thickness), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(*canvas, summary.substr(0, 140), cv::Point(8 * thickness, 24 * thickness), cv::FONT_HERSHEY_SIMPLEX, scale * 1.2,
              r.status == gapflush::GapFlushStatus::kOk ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 255), thickness, cv::LINE_AA);
}

}  // namespace monosl::io
