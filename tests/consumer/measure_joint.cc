// A user's program on the installed monosl: renders a joint and a tilted
// plane with the virtual sensor, measures them, and compares the results with
// the scenes' truth. Exit code 0 when both are within a few hundredths of a
// millimetre (and of a degree), 1 otherwise.
#include <cmath>
#include <cstdio>

#include "monosl/core/sensor_design.h"
#include "monosl/core/version.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/surface/surface_measurement.h"

namespace {

// The thesis module's field of view with a quarter of its pixels, so that rendering takes a moment.
monosl::Sensor SmallSensor() {
  monosl::SensorDesign design;
  design.image_width = 648;
  design.image_height = 486;
  design.pixel_pitch_um = 2.2 * 2590.0 / 648.0;
  return monosl::DesignSensor(design);
}

monosl::sim::RenderedFrame Render(const monosl::Sensor& sensor, const monosl::sim::SimulationCase& simulation) {
  monosl::sim::RenderOptions options;
  options.camera.supersampling = 3;
  options.camera.jitter = true;
  options.laser.sheet_sigma_mm = 0.15;
  return monosl::sim::Renderer(sensor, simulation.views[0].scene, options).Render(1);
}

bool Near(const char* what, double measured, double truth, double tolerance) {
  const bool ok = std::abs(measured - truth) <= tolerance;
  std::printf("%-10s %9.4f  truth %9.4f  %s\n", what, measured, truth, ok ? "ok" : "too far");
  return ok;
}

}  // namespace

int main() {
  std::printf("monosl %s\n", monosl::kVersion);
  const monosl::Sensor sensor = SmallSensor();

  const auto joint = monosl::sim::BuildBuiltinScene("gapflush", sensor, {{"gap", "4.2"}, {"flush", "0.7"}});
  const monosl::gapflush::GapFlushGauge gauge(sensor, {});
  const monosl::gapflush::GapFlushResult gapflush = gauge.Measure(Render(sensor, joint).image);
  if (gapflush.status != monosl::gapflush::GapFlushStatus::kOk) {
    std::printf("gap & flush not measured: %s\n", gapflush.reason.c_str());
    return 1;
  }
  bool ok = Near("gap mm", gapflush.gap_mm, joint.truth["gap_mm"].get<double>(), 0.03);
  ok = Near("flush mm", gapflush.flush_mm, joint.truth["flush_mm"].get<double>(), 0.03) && ok;

  const auto plane = monosl::sim::BuildBuiltinScene("plane", sensor, {{"angle", "20"}});
  const monosl::surface::SurfaceMeasurement surface =
      monosl::surface::MeasureSurface(sensor, {Render(sensor, plane).image}, {}, {}, {});
  if (surface.plane.status != monosl::surface::PlaneStatus::kOk) {
    std::printf("plane not measured: %s\n", surface.plane.reason.c_str());
    return 1;
  }
  ok = Near("angle deg", surface.plane.angle_deg, plane.truth["angle_deg"].get<double>(), 0.1) && ok;
  return ok ? 0 : 1;
}
