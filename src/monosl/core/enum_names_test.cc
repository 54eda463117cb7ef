#include "monosl/core/enum_names.h"

#include <gtest/gtest.h>

#include "monosl/core/bayer.h"
#include "monosl/core/error.h"
#include "monosl/core/laser_colour.h"
#include "monosl/core/laser_fan.h"

namespace monosl {
namespace {

template <typename F>
std::string MessageOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EnumNames, AWrongNameGetsOneMessageListingTheNames) {
  EXPECT_EQ(MessageOf([] { StripeDirectionFromString("sideways"); }), "stripe direction must be across or down, got 'sideways'");
  EXPECT_EQ(MessageOf([] { LaserColourFromString("purple"); }), "laser colour must be auto, red, green, blue or white, got 'purple'");
  // Bayer names are read in any case; the message shows the name as given.
  EXPECT_EQ(MessageOf([] { BayerPatternFromString("rgbw"); }), "Bayer pattern must be RGGB, GRBG, GBRG, BGGR or none, got 'rgbw'");
  EXPECT_EQ(MessageOf([] { StripeDirectionFromString(""); }), "stripe direction must be across or down, got ''");
}

TEST(EnumNames, EveryNameReadsBackAsItsValueAndAliasesAreAccepted) {
  for (StripeDirection d : {StripeDirection::kAcross, StripeDirection::kDown}) EXPECT_EQ(StripeDirectionFromString(ToString(d)), d);
  for (LaserColour c : {LaserColour::kAuto, LaserColour::kRed, LaserColour::kGreen, LaserColour::kBlue, LaserColour::kWhite}) {
    EXPECT_EQ(LaserColourFromString(ToString(c)), c);
  }
  for (BayerPattern p : {BayerPattern::kNone, BayerPattern::kRGGB, BayerPattern::kGRBG, BayerPattern::kGBRG, BayerPattern::kBGGR}) {
    EXPECT_EQ(BayerPatternFromString(ToString(p)), p);
  }
  EXPECT_EQ(LaserColourFromString("grey"), LaserColour::kWhite);
  EXPECT_EQ(BayerPatternFromString("BayerGB8"), BayerPattern::kGBRG);
  EXPECT_STREQ(ToString(static_cast<StripeDirection>(9)), "?");
}

TEST(EnumNames, OneOfJoinsWithCommasAndOr) {
  EXPECT_EQ(OneOf({"a"}), "a");
  EXPECT_EQ(OneOf({"a", "b"}), "a or b");
  EXPECT_EQ(OneOf({"a", "b", "c"}), "a, b or c");
}

}  // namespace
}  // namespace monosl
