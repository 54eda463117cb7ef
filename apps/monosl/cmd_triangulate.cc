// monosl triangulate — one stripe pixel to a 3D point.
#include <optional>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "monosl/core/error.h"
#include "monosl/core/units.h"
#include "monosl/triangulate/triangulate.h"

namespace monosl::cli {
namespace {

struct TriangulateOptions {
  std::string sensor = "thesis";
  std::string pixel;
  std::optional<int> plane;
  bool json = false;
};

}  // namespace

void AddTriangulateCommand(CLI::App& app) {
  auto options = std::make_shared<TriangulateOptions>();
  CLI::App* command = app.add_subcommand("triangulate", "Turn a stripe pixel into a 3D point on a laser plane");
  command->add_option("--sensor", options->sensor, "sensor.yaml or a built-in sensor name")->capture_default_str();
  command->add_option("pixel", options->pixel, "pixel as x,y (OpenCV convention: (0,0) is the top-left pixel's centre)")
      ->required();
  command->add_option("--plane", options->plane, "laser plane index, 0…(planes − 1) (default: every plane)");
  command->add_flag("--json", options->json, "Print JSON lines instead of text");
  command->callback([options] {
    const Sensor sensor = LoadSensorArgument(options->sensor);
    const std::vector<double> xy = ParseNumberList(options->pixel, "pixel", 2);
    const Eigen::Vector2d pixel(xy[0], xy[1]);
    if (!sensor.camera().Contains(pixel)) {
      throw Error("pixel (" + options->pixel + ") is outside the " + std::to_string(sensor.camera().width()) + "×" +
                  std::to_string(sensor.camera().height()) + " image");
    }
    const Triangulator triangulator(sensor);
    if (options->plane && (*options->plane < 0 || *options->plane >= sensor.plane_count())) {
      throw Error("--plane " + std::to_string(*options->plane) + " does not exist; the sensor's planes are 0…" +
                  std::to_string(sensor.plane_count() - 1));
    }
    const int first = options->plane.value_or(0);
    const int last = options->plane.value_or(sensor.plane_count() - 1);
    for (int plane = first; plane <= last; ++plane) {
      const TriangulatedPoint p = triangulator.Triangulate(pixel, plane);
      if (options->json) {
        nlohmann::json j{{"plane", plane}, {"status", p.ok ? "ok" : "no_intersection"}};
        if (p.ok) {
          j["camera_mm"] = {p.camera.x(), p.camera.y(), p.camera.z()};
          j["laser_mm"] = {p.laser.x(), p.laser.y(), p.laser.z()};
          j["ray_plane_angle_deg"] = p.ray_plane_angle_rad * kDegPerRad;
        }
        PrintJson(j);
      } else if (!p.ok) {
        std::printf("plane %d: the ray does not meet this plane in front of the camera\n", plane);
      } else {
        std::printf("plane %d: camera (%.4f, %.4f, %.4f) mm   laser (%.4f, %.4f, %.4f) mm   ray–plane angle %.2f°\n", plane,
                    p.camera.x(), p.camera.y(), p.camera.z(), p.laser.x(), p.laser.y(), p.laser.z(),
                    p.ray_plane_angle_rad * kDegPerRad);
      }
    }
  });
}

}  // namespace monosl::cli
