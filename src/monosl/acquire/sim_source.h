#pragma once

#include <memory>
#include <string>

#include "monosl/acquire/frame_source.h"

namespace monosl::acquire {

// The virtual sensor as a stream: `SCENE[?key=value&…]` (the part of a sim:
// URI after the colon) renders a built-in scene frame by frame. Settings:
// sensor (a built-in sensor or a sensor file; default thesis), frames (1…100000,
// default 10), sweep (mm the specimen moves along laser Y over the frames,
// default 10; for scenes with an offset_y), supersampling (default 1), seed;
// every other key is a parameter of the scene (`monosl simulate --list`).
// A scene of several views (slip_sequence, calibration scenes) streams its
// views instead.
std::unique_ptr<FrameSource> OpenSimulation(const std::string& scene_and_settings);

}  // namespace monosl::acquire
