// Sensor files (OpenCV YAML or JSON): every input is a sensor or one
// monosl::Error; anything else (a crash, another exception, a sanitizer
// report) is a defect.
#include "fuzz_input_file.h"
#include "monosl/core/error.h"
#include "monosl/core/sensor_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool json = size > 0 && data[0] == '{';
  const std::string path = monosl::fuzz::WriteInput(data, size, json ? ".json" : ".yaml");
  try {
    std::vector<std::string> warnings;
    const monosl::Sensor sensor = monosl::LoadSensor(path, &warnings);
    if (sensor.plane_count() < 1 || sensor.camera().width() < 1) __builtin_trap();  // a sensor that loads is whole
  } catch (const monosl::Error&) {
  }
  return 0;
}
