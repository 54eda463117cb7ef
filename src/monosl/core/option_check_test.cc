#include "monosl/core/option_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "monosl/core/error.h"
#include "monosl/testing/error_message.h"
#include "monosl/core/sensor_design.h"

namespace monosl {
namespace {

TEST(OptionCheck, NamesTheOwnerTheFieldItsRangeAndTheValue) {
  const OptionCheck check("stripe options");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Range("max_jump_px", 70, 0.5, 50, "px"); }), "stripe options: max_jump_px must be 0.5…50 px, got 70");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Range("noise_factor", NAN, 1, 50); }), "stripe options: noise_factor must be 1…50, got nan");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Rule(false, "update_rate", 0, "in (0, 1]"); }), "stripe options: update_rate must be in (0, 1], got 0");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Rule(false, "up", "a finite, non-zero direction"); }), "stripe options: up must be a finite, non-zero direction");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Range("bins", 4, 4, 180); }), "");
  EXPECT_EQ(testing::ErrorMessageOf([&] { check.Rule(true, "x", 1, "anything"); }), "");
}

TEST(OptionCheck, SensorDesignDefaultsPassAndABadFieldIsNamed) {
  SensorDesign design;
  EXPECT_NO_THROW(design.Check());
  design.focal_length_mm = 0.1;
  EXPECT_EQ(testing::ErrorMessageOf([&] { design.Check(); }), "sensor design: focal_length_mm must be 0.5…1000 mm, got 0.1");
}

}  // namespace
}  // namespace monosl
