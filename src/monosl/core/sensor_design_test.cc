#include "monosl/core/sensor_design.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/core/sensor_report.h"

namespace monosl {
namespace {

TEST(SensorDesign, ThesisModuleHasTheThesisOptics) {
  const Sensor sensor = BuiltinSensor("thesis");
  EXPECT_EQ(sensor.camera().width(), 2590);
  EXPECT_EQ(sensor.camera().height(), 1942);
  EXPECT_NEAR(sensor.camera().fx(), 16.0 / 0.0022, 1e-9);
  EXPECT_EQ(sensor.plane_count(), 5);
  ASSERT_TRUE(sensor.working_range().has_value());
  EXPECT_DOUBLE_EQ(sensor.working_range()->min_mm, 172.0);
  EXPECT_DOUBLE_EQ(sensor.working_range()->max_mm, 268.0);
  EXPECT_EQ(sensor.stripe_direction(), StripeDirection::kAcross);
  const SensorReport report = DescribeSensor(sensor);
  ASSERT_TRUE(report.focal_length_mm.has_value());
  EXPECT_NEAR(*report.focal_length_mm, 16.0, 1e-9);
  EXPECT_GT(report.baseline_mm, 5.0);
  EXPECT_GT(report.triangulation_angle_deg, 1.0);
  // Lateral sampling at 220 mm: 2.2 µm · 220 / 16 ≈ 30 µm per pixel.
  EXPECT_NEAR(report.lateral_resolution_mm_per_px, 0.0022 * 220.0 / 16.0, 0.002);
}

// Every line must stay inside the image and inside its own band over the
// whole working range, so each stripe's laser line follows from where it lies.
TEST(SensorDesign, DefaultLinesAreUnambiguousOverTheWorkingRange) {
  const Sensor sensor = DesignSensor(SensorDesign{});  // the automatic baseline
  double previous_bottom = -1e9;
  for (int i = 0; i < sensor.plane_count(); ++i) {
    const double top = sensor.StripePixelAt(i, sensor.working_range()->min_mm).y();
    const double bottom = sensor.StripePixelAt(i, sensor.working_range()->max_mm).y();
    EXPECT_LT(top, bottom) << "plane " << i << ": nearer surfaces put the stripe higher";
    EXPECT_GT(top, 0.0);
    EXPECT_LT(bottom, sensor.camera().height() - 1.0);
    EXPECT_GT(top, previous_bottom + 20.0) << "plane " << i << " overlaps plane " << i - 1;
    previous_bottom = bottom;
  }
}

// The thesis module trades unambiguous bands for depth resolution: its
// lines' bands overlap, but every line stays in view over the range.
TEST(SensorDesign, ThesisLinesStayInViewOverTheWorkingRange) {
  const Sensor sensor = BuiltinSensor("thesis");
  for (int i = 0; i < sensor.plane_count(); ++i) {
    EXPECT_GT(sensor.StripePixelAt(i, 172.0).y(), 0.0);
    EXPECT_LT(sensor.StripePixelAt(i, 268.0).y(), sensor.camera().height() - 1.0);
  }
  EXPECT_LT(sensor.StripePixelAt(1, 172.0).y(), sensor.StripePixelAt(0, 268.0).y()) << "bands overlap";
  EXPECT_NEAR(DescribeSensor(sensor).baseline_mm, 40.0, 1e-9);
}

TEST(SensorDesign, SingleLineSlipPreset) {
  const Sensor sensor = BuiltinSensor("slip");
  EXPECT_EQ(sensor.camera().width(), 1280);
  EXPECT_EQ(sensor.plane_count(), 1);
  EXPECT_NEAR(sensor.camera().fx(), 8.0 / 0.00375, 1e-9);
  const double near = sensor.StripePixelAt(0, 300.0).y();
  const double far = sensor.StripePixelAt(0, 1000.0).y();
  EXPECT_GT(near, 0.0);
  EXPECT_LT(far, 959.0);
}

TEST(SensorDesign, StripesDownTheImage) {
  SensorDesign design;
  design.direction = StripeDirection::kDown;
  design.line_count = 3;
  const Sensor sensor = DesignSensor(design);
  EXPECT_EQ(sensor.stripe_direction(), StripeDirection::kDown);
  EXPECT_LT(sensor.StripePixelAt(0, 220).x(), sensor.StripePixelAt(2, 220).x());
}

TEST(SensorDesign, RejectsOutOfRangeFields) {
  SensorDesign design;
  design.line_count = 0;
  EXPECT_THROW(DesignSensor(design), Error);
  design = SensorDesign{};
  design.working_half_range_mm = 300;
  EXPECT_THROW(DesignSensor(design), Error);
  EXPECT_THROW(BuiltinSensor("nonesuch"), Error);
}

}  // namespace
}  // namespace monosl
