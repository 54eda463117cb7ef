// gapflush: the overlay drawing of the results.
#include "monosl/io/gapflush_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"

namespace monosl::io {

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
