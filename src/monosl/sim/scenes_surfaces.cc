// Built-in scenes of surfaces: a tilted plane (thesis Table 6-1), a
// stepped surface (thesis Fig. 6-2 … 6-4) and boxes standing on a plane.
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

// Square boxes of known heights, sides and spins standing on a base plane,
// `columns` to a row at `pitch` mm, the layout centred on the specimen origin.
// Each box's truth: its centre (u, v), side, spin and height in the specimen frame.
SimulationCase BuildBoxes(const Sensor&, const ParameterValues& p) {
  SpecimenPlacement placement;
  placement.distance_mm = p.Number("distance");
  placement.tilt_x_deg = p.Number("tilt_x");
  placement.tilt_y_deg = p.Number("tilt_y");
  const Eigen::Isometry3d pose = placement.LaserFromSpecimen();
  const std::vector<double> heights = p.Numbers("heights"), sides = p.Numbers("sides"), spins = p.Numbers("spins");
  const int columns = p.Integer("columns");
  const double pitch = p.Number("pitch");
  if (heights.empty() || heights.size() > 100) throw Error("scene boxes: --heights needs 1…100 heights");
  if (sides.empty() || spins.empty()) throw Error("scene boxes: --sides and --spins need at least one value each");
  if (columns < 1 || columns > 100) throw Error("scene boxes: --columns must be 1…100");
  if (!(pitch > 0.0 && pitch <= 1000.0)) throw Error("scene boxes: --pitch must be in (0, 1000] mm");
  const int count = static_cast<int>(heights.size()), rows = (count + columns - 1) / columns;
  const Material material = SurfaceMaterial(p);

  SimView view;
  view.laser_off_image = p.Flag("laser_off");
  ApplyLighting(p, &view.scene);
  json boxes = json::array();
  std::vector<Eigen::Vector4d> extents;  // u0, u1, v0, v1 of each box's footprint
  for (int k = 0; k < count; ++k) {
    const double h = heights[k], side = sides[k % sides.size()], spin = spins[k % spins.size()] * kRadPerDeg;
    if (!(h > 0.0 && h <= 200.0)) throw Error("scene boxes: every height must be in (0, 200] mm, got " + std::to_string(h));
    if (!(side > 0.0 && side <= 500.0)) throw Error("scene boxes: every side must be in (0, 500] mm, got " + std::to_string(side));
    const double u = (k % columns - 0.5 * (columns - 1)) * pitch, v = (k / columns - 0.5 * (rows - 1)) * pitch;
    const double reach = 0.5 * side * (std::abs(std::cos(spin)) + std::abs(std::sin(spin)));
    const Eigen::Vector4d extent(u - reach, u + reach, v - reach, v + reach);
    for (const Eigen::Vector4d& other : extents) {
      if (extent[0] < other[1] && other[0] < extent[1] && extent[2] < other[3] && other[2] < extent[3]) {
        throw Error("scene boxes: box " + std::to_string(k) + " touches another; use a larger --pitch");
      }
    }
    extents.push_back(extent);
    const Eigen::Isometry3d box = pose * Eigen::Translation3d(u, v, 0.5 * h) * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ());
    view.scene.primitives.push_back(Primitive::Box("box_" + std::to_string(k), box, Eigen::Vector3d(side, side, h), material));
    boxes.push_back({{"centre_mm", {u, v}}, {"side_mm", side}, {"spin_deg", spins[k % spins.size()]}, {"height_mm", h}});
  }
  const double half_u = 0.5 * (columns - 1) * pitch + 60.0, half_v = 0.5 * (rows - 1) * pitch + 60.0;
  AddSpecimenRectangle(&view.scene, pose, "base", -half_u, half_u, -half_v, half_v, 0.0, material);
  SimulationCase result;
  result.views.push_back(view);
  result.truth["boxes"] = boxes;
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
      {"boxes", "square boxes of known heights, sides and spins standing on a base plane",
       Join({{"heights", "1.2,2.5,4,6", "box heights above the base (mm), one box each"},
             {"sides", "15", "box sides (mm), taken in turn"},
             {"spins", "0", "box rotations about the base normal (deg), taken in turn"},
             {"columns", "2", "boxes to a row (along u, laser X)"},
             {"pitch", "28", "distance between box centres (mm)"},
             {"distance", "225", "distance of the base plane along laser Z (mm)"},
             {"tilt_x", "0", "tilt about laser X (deg)"},
             {"tilt_y", "0", "tilt about laser Y (deg)"}},
            Common()),
       BuildBoxes},
  };
}

}  // namespace monosl::sim
