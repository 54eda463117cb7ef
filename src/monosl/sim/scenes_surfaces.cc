// Built-in scenes of surfaces: a tilted plane (thesis Table 6-1) and a
// stepped surface (thesis Fig. 6-2 … 6-4).
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/json_values.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/specimen.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

// A scan: the sensor steps along laser Y over `sweep` mm in `frames` views.
// The common (world) frame is the laser frame of the unmoved sensor; each
// view's truth holds its world_from_laser pose (written to poses.csv).
void SweepViews(SimulationCase* simulation, const ParameterValues& p) {
  const int frames = p.Integer("frames");
  const double sweep = p.Number("sweep");
  if (frames < 1 || frames > 200) throw Error("--frames must be 1…200");
  if (frames == 1) return;
  const SimView base = simulation->views.front();
  simulation->views.clear();
  for (int k = 0; k < frames; ++k) {
    const double offset = -0.5 * sweep + sweep * k / (frames - 1);
    SimView view = base;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%02d", k);
    view.name = name;
    const Eigen::Isometry3d laser_from_world(Eigen::Translation3d(0.0, -offset, 0.0));
    for (Primitive& primitive : view.scene.primitives) primitive.world_from_local = laser_from_world * primitive.world_from_local;
    view.truth["world_from_laser"] = JsonPose(laser_from_world.inverse());
    simulation->views.push_back(view);
  }
}

Material SurfaceMaterial(const ParameterValues& p) { return Paint(p.Number("albedo"), p.Number("specular"), p.Number("texture")); }

// A plane through (0, 0, distance) in the laser frame, turned by `angle`
// about an axis in the laser XY plane at `axis` degrees from X.
SimulationCase BuildPlane(const Sensor&, const ParameterValues& p) {
  const double angle = p.Number("angle") * kRadPerDeg, axis_angle = p.Number("axis") * kRadPerDeg, distance = p.Number("distance");
  if (std::abs(angle) >= 85.0 * kRadPerDeg) throw Error("scene plane: --angle must be within ±85°");
  if (!(distance > 0.0)) throw Error("scene plane: --distance must be positive");
  const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  Eigen::Matrix3d facing;  // the plane's own z towards the sensor (−Z)
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = turn * facing;
  pose.translation() = Eigen::Vector3d(0, 0, distance);

  SimView view;
  view.laser_off_image = p.Flag("laser_off");
  ApplyLighting(p, &view.scene);
  const double size = p.Number("size");
  view.scene.primitives.push_back(Primitive::Rectangle("plane", pose, size, size, SurfaceMaterial(p)));

  SimulationCase result;
  result.views.push_back(view);
  const Eigen::Vector3d normal = pose.linear().col(2);  // towards the sensor
  result.truth["normal"] = JsonVector(normal);
  result.truth["angle_deg"] = AngleBetween(normal, -Eigen::Vector3d::UnitZ()) * kDegPerRad;
  result.truth["distance_mm"] = std::abs(normal.dot(pose.translation()));
  result.truth["range_mm"] = distance;
  result.truth["laser_from_plane"] = JsonPose(pose);
  SweepViews(&result, p);
  return result;
}

// Blocks of given heights on a base plane: a grid of `cells` (columns along
// u, rows along v) of `cell` mm, heights taken in order from `heights`.
SimulationCase BuildSteps(const Sensor&, const ParameterValues& p) {
  SpecimenPlacement placement;
  placement.distance_mm = p.Number("distance");
  placement.tilt_x_deg = p.Number("tilt_x");
  placement.tilt_y_deg = p.Number("tilt_y");
  placement.spin_deg = p.Number("spin");
  const Eigen::Isometry3d pose = placement.LaserFromSpecimen();
  const std::vector<double> heights = p.Numbers("heights");
  const auto [columns, rows] = p.Pair("cells");
  const double cell = p.Number("cell");
  if (heights.empty()) throw Error("scene steps: --heights needs at least one height");
  if (columns < 1 || rows < 1 || columns * rows > 400) throw Error("scene steps: --cells must be between 1x1 and 20x20");
  const Material material = SurfaceMaterial(p);

  SimView view;
  view.laser_off_image = p.Flag("laser_off");
  ApplyLighting(p, &view.scene);
  const double u0 = -0.5 * columns * cell, v0 = -0.5 * rows * cell;
  const double margin = 60.0;
  AddSpecimenRectangle(&view.scene, pose, "base", u0 - margin, -u0 + margin, v0 - margin, -v0 + margin, 0.0, material);
  json cells = json::array();
  int k = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c, ++k) {
      const double h = heights[k % heights.size()];
      const double ua = u0 + c * cell, va = v0 + r * cell;
      if (h > 0.0) {
        const Eigen::Isometry3d box = pose * Eigen::Translation3d(ua + 0.5 * cell, va + 0.5 * cell, 0.5 * h);
        view.scene.primitives.push_back(
            Primitive::Box("step_" + std::to_string(k), box, Eigen::Vector3d(cell, cell, h), material));
      }
      cells.push_back({{"u_mm", {ua, ua + cell}}, {"v_mm", {va, va + cell}}, {"height_mm", std::max(0.0, h)}});
    }
  }
  SimulationCase result;
  result.views.push_back(view);
  result.truth["cells"] = cells;
  result.truth["laser_from_specimen"] = JsonPose(pose);
  result.truth["base_normal"] = JsonVector(pose.linear().col(2));
  SweepViews(&result, p);
  return result;
}

std::vector<SceneParameter> Common() {
  return {{"frames", "1", "views of a scan: the sensor steps along laser Y (poses in poses.csv)"},
          {"sweep", "0", "length of the scan along laser Y (mm)"},
          {"albedo", "0.7", "surface reflectance"},
          {"specular", "0", "strength of the laser glint"},
          {"texture", "0", "relative albedo variation of a noise texture (0 = plain)"},
          {"laser_off", "on", "also render a laser-off image"}};
}

std::vector<SceneParameter> Join(std::vector<SceneParameter> a, const std::vector<SceneParameter>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return WithLighting(std::move(a));
}

}  // namespace

std::vector<BuiltinScene> SurfaceScenes() {
  return {
      {"plane", "a flat surface at a given angle to the laser Z axis and distance along it",
       Join({{"angle", "30", "angle between the surface normal and laser Z (deg); 0 faces the sensor squarely"},
             {"axis", "0", "direction of the tilt axis in the laser XY plane, from X (deg)"},
             {"distance", "220", "where the surface crosses laser Z (mm)"},
             {"size", "400", "side of the square surface (mm)"}},
            Common()),
       BuildPlane},
      {"steps", "a stepped surface: blocks of known heights on a base plane",
       Join({{"heights", "0,2,5,3,8,1,4,6,2.5", "block heights above the base, row by row (mm)"},
             {"cells", "3x3", "blocks along u (laser X) × along v"},
             {"cell", "18", "block size (mm)"},
             {"distance", "230", "distance of the base plane along laser Z (mm)"},
             {"tilt_x", "0", "tilt about laser X (deg)"},
             {"tilt_y", "0", "tilt about laser Y (deg)"},
             {"spin", "0", "rotation about the base normal (deg)"}},
            Common()),
       BuildSteps},
  };
}

}  // namespace monosl::sim
