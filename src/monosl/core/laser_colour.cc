#include "monosl/core/laser_colour.h"

#include "monosl/core/enum_names.h"

namespace monosl {
namespace {

constexpr std::initializer_list<EnumName<LaserColour>> kNames = {
    {LaserColour::kAuto, "auto"}, {LaserColour::kRed, "red"}, {LaserColour::kGreen, "green"},
    {LaserColour::kBlue, "blue"}, {LaserColour::kWhite, "white"}};

}  // namespace

const char* ToString(LaserColour colour) { return NameOf(kNames, colour); }

LaserColour LaserColourFromString(const std::string& name) {
  return ValueNamed(kNames, "laser colour", name,
                    {{LaserColour::kRed, "r"}, {LaserColour::kGreen, "g"}, {LaserColour::kBlue, "b"},
                     {LaserColour::kWhite, "mono"}, {LaserColour::kWhite, "grey"}, {LaserColour::kWhite, "gray"}});
}

}  // namespace monosl
