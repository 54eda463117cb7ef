// monosl sensor show|list — what a sensor file describes.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/sensor_report.h"
#include "monosl/io/sensor_output.h"

namespace monosl::cli {
namespace {

struct ShowOptions {
  std::string sensor;
  bool json = false;
};

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}


void PrintReport(const std::string& name, const SensorReport& r) {
  std::cout << "sensor " << name << "\n";
  std::cout << "  image              " << r.width << " × " << r.height << " px";
  if (r.pixel_pitch_um) std::cout << ", pixel pitch " << Fixed(*r.pixel_pitch_um, 2) << " µm";
  std::cout << "\n  focal length       ";
  if (r.focal_length_mm) std::cout << Fixed(*r.focal_length_mm, 3) << " mm = ";
  std::cout << Fixed(r.fx, 2) << " px (fx), " << Fixed(r.fy, 2) << " px (fy)";
  if (!r.focal_length_mm) std::cout << " (no pixel_pitch_um in the file, so no value in mm)";
  std::cout << "\n  principal point    (" << Fixed(r.cx, 2) << ", " << Fixed(r.cy, 2) << ") px\n";
  std::cout << "  distortion         ";
  bool any = false;
  for (double d : r.distortion) any = any || d != 0.0;
  if (!any) {
    std::cout << "none";
  } else {
    const char* names[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4"};
    for (size_t i = 0; i < r.distortion.size(); ++i) std::cout << (i ? " " : "") << names[i] << "=" << r.distortion[i];
  }
  std::cout << "\n  laser              " << r.plane_count << (r.plane_count == 1 ? " plane" : " planes")
            << ", stripes " << ToString(r.stripe_direction) << " the image";
  if (r.line_spacing_deg) std::cout << ", " << Fixed(*r.line_spacing_deg, 3) << "° apart";
  if (r.fan_angle_deg) std::cout << ", fan " << Fixed(*r.fan_angle_deg, 1) << "°";
  std::cout << "\n  baseline           " << Fixed(r.baseline_mm, 2) << " mm, triangulation angle "
            << Fixed(r.triangulation_angle_deg, 2) << "° at " << Fixed(r.nominal_distance_mm, 1) << " mm\n";
  std::cout << "  working range      ";
  if (r.working_range) {
    std::cout << Fixed(r.working_range->min_mm, 1) << " – " << Fixed(r.working_range->max_mm, 1) << " mm along laser Z";
  } else {
    std::cout << "not given (nominal distance " << Fixed(r.nominal_distance_mm, 1) << " mm)";
  }
  std::cout << "\n  resolution         at " << Fixed(r.nominal_distance_mm, 1) << " mm: depth "
            << Fixed(r.depth_resolution_mm_per_px * 1000.0, 1) << " µm/px, lateral "
            << Fixed(r.lateral_resolution_mm_per_px * 1000.0, 1) << " µm/px, field of view "
            << Fixed(r.field_width_mm, 1) << " × " << Fixed(r.field_height_mm, 1) << " mm\n";
}

}  // namespace

void AddSensorCommand(CLI::App& app) {
  CLI::App* sensor = app.add_subcommand("sensor", "Inspect sensor files (camera + laser planes)");
  sensor->require_subcommand(1);

  auto options = std::make_shared<ShowOptions>();
  CLI::App* show = sensor->add_subcommand("show", "Print what a sensor file describes: optics, laser, baseline, resolution");
  show->add_option("sensor", options->sensor, "sensor.yaml, or a built-in sensor name (thesis, slip)")->required();
  show->add_flag("--json", options->json, "Print one JSON object instead of text");
  show->callback([options] {
    const Sensor sensor = LoadSensorArgument(options->sensor);
    const SensorReport report = DescribeSensor(sensor);
    if (options->json) {
      PrintJson(io::SensorReportToJson(report));
    } else {
      PrintReport(options->sensor, report);
    }
  });

  CLI::App* list = sensor->add_subcommand("list", "List the built-in sensors");
  list->callback([] {
    for (const std::string& name : BuiltinSensorNames()) std::cout << name << "\n";
  });
}

}  // namespace monosl::cli
