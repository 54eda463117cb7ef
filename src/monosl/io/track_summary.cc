// track: the one-line summary of the results.
#include "monosl/io/track_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"

namespace monosl::io {

std::string TrackStateSummary(const track::TrackState& s) {
  char text[320];
  if (s.found) {
    std::snprintf(text, sizeof text, "frame %4d  %-6s  (%8.2f, %8.2f) r %6.2f px  axis ratio %.2f  rho colour %.2f shape %.2f  pan %+6.2f° tilt %+6.2f°",
                  s.frame, track::ToString(s.mode), s.centre.x(), s.centre.y(), s.radius, s.axis_ratio, s.rho_colour, s.rho_shape, s.pan_deg,
                  s.tilt_deg);
  } else {
    std::snprintf(text, sizeof text, "frame %4d  %-6s  %s: %s", s.frame, track::ToString(s.mode), s.lost ? "target lost" : "no target",
                  s.reason.c_str());
  }
  return text;
}

}  // namespace monosl::io
