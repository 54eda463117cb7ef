// gauge IMAGE: the gap and flush of a joint seen by the thesis's sensor.
#include <cstdio>

#include "monosl/core/image_file.h"
#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gauge IMAGE\n");
    return 2;
  }
  const monosl::Sensor sensor = monosl::BuiltinSensor("thesis");
  const monosl::gapflush::GapFlushGauge gauge(sensor, {});
  const monosl::gapflush::GapFlushResult r = gauge.Measure(monosl::ReadImage(argv[1]));
  if (r.status != monosl::gapflush::GapFlushStatus::kOk) {
    std::printf("not measured: %s\n", r.reason.c_str());
    return 1;
  }
  std::printf("gap %.3f mm, flush %.3f mm\n", r.gap_mm, r.flush_mm);
}
