#pragma once

#include <string>

namespace monosl {

// The colour of the laser light, for colour and Bayer cameras: which
// channel carries it. kWhite takes the brightness of all channels (a white
// or infrared laser, or a camera whose channels all see it); kAuto detects
// the colour from each frame.
enum class LaserColour { kAuto, kRed, kGreen, kBlue, kWhite };

const char* ToString(LaserColour colour);
// "auto", "red", "green", "blue", "white" ("mono" and "grey" mean white);
// throws monosl::Error("laser colour must be auto, red, green, blue or white, got 'x'").
LaserColour LaserColourFromString(const std::string& name);

}  // namespace monosl
