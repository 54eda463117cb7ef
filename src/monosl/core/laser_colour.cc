#include "monosl/core/laser_colour.h"

#include "monosl/core/error.h"

namespace monosl {

const char* ToString(LaserColour colour) {
  switch (colour) {
    case LaserColour::kAuto: return "auto";
    case LaserColour::kRed: return "red";
    case LaserColour::kGreen: return "green";
    case LaserColour::kBlue: return "blue";
    case LaserColour::kWhite: return "white";
  }
  return "?";
}

LaserColour LaserColourFromString(const std::string& name) {
  if (name == "auto") return LaserColour::kAuto;
  if (name == "red" || name == "r") return LaserColour::kRed;
  if (name == "green" || name == "g") return LaserColour::kGreen;
  if (name == "blue" || name == "b") return LaserColour::kBlue;
  if (name == "white" || name == "mono" || name == "grey" || name == "gray") return LaserColour::kWhite;
  throw Error("unknown laser colour '" + name + "'; choose auto, red, green, blue or white");
}

}  // namespace monosl
