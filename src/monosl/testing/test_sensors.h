#pragma once

#include "monosl/core/sensor_design.h"

namespace monosl::testing {

// A small five-line sensor with the thesis module's field of view (a quarter
// of its resolution), for tests that render many images.
inline Sensor SmallTestSensor(int lines = 5) {
  SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  design.line_count = lines;
  return DesignSensor(design);
}

}  // namespace monosl::testing
