#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "monosl/track/tracker.h"

namespace monosl::io {

// One JSON line per frame (docs/formats.md "Tracking"): frame, mode, found,
// lost, and when found x, y, r, axis_ratio, angle_deg, pan_deg, tilt_deg,
// else the reason; always rho_colour and rho_shape.
nlohmann::json TrackStateToJson(const track::TrackState& state);

// "frame 12  track  (123.45, 67.89) r 14.02 px  axis ratio 0.97  rho colour 0.93 shape 0.88  pan 1.20° tilt −0.40°"
std::string TrackStateSummary(const track::TrackState& state);

// The target's outline (an ellipse when it is seen at a slant), the two cues' centres and the window, on a canvas.
void DrawTrackState(cv::Mat* canvas, const track::TrackState& state);

}  // namespace monosl::io
