// Built-in scenes of car body panels: a gap & flush specimen, and the
// thesis's five-step sample pattern (Fig. 5-15, Table 5-2).
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/json_values.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/specimen.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

SpecimenPlacement PlacementFrom(const ParameterValues& p) {
  SpecimenPlacement s;
  s.distance_mm = p.Number("distance");
  s.tilt_x_deg = p.Number("tilt_x");
  s.tilt_y_deg = p.Number("tilt_y");
  s.spin_deg = p.Number("spin");
  s.offset_x_mm = p.Number("offset_x");
  s.offset_y_mm = p.Number("offset_y");
  return s;
}

std::vector<SceneParameter> PlacementParameters(const std::string& distance) {
  return {
      {"distance", distance, "distance of the reference surface at the joint along laser Z (mm)"},
      {"tilt_x", "0", "specimen tilt about laser X: stripes at different depths (deg)"},
      {"tilt_y", "0", "specimen tilt about laser Y: depth changes along the stripes (deg)"},
      {"spin", "0", "rotation about the specimen normal: the joint leaves perpendicular to the stripes (deg)"},
      {"offset_x", "0", "joint position along laser X (mm)"},
      {"offset_y", "0", "specimen shift along laser Y (mm)"},
  };
}

// Where a laser plane (laser frame) crosses the line through `point` along
// `direction`; NaN where the edge runs in the plane (no single crossing).
Eigen::Vector3d PlaneCrossing(const Plane& plane, const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
  return LinePlaneIntersection(point, direction, plane).value_or(Eigen::Vector3d::Constant(NAN));
}

// Per-stripe truth for a joint whose reference edge line is at (u_ref, w_ref)
// and measured edge line at (u_meas, w_meas) in specimen coordinates.
json JointStripeTruth(const Sensor& sensor, const Eigen::Isometry3d& laser_from_specimen, double u_ref, double w_ref,
                      double u_meas, double w_meas, double gap, double flush) {
  json stripes = json::array();
  const Eigen::Vector3d along = laser_from_specimen.linear().col(1);
  for (int i = 0; i < sensor.plane_count(); ++i) {
    const Plane plane = sensor.PlaneInLaser(i);
    const Eigen::Vector3d ref = PlaneCrossing(plane, laser_from_specimen * Eigen::Vector3d(u_ref, 0, w_ref), along);
    const Eigen::Vector3d meas = PlaneCrossing(plane, laser_from_specimen * Eigen::Vector3d(u_meas, 0, w_meas), along);
    stripes.push_back({{"plane", i}, {"reference_edge_mm", JsonVector(ref)}, {"measured_edge_mm", JsonVector(meas)},
                       {"gap_mm", gap}, {"flush_mm", flush}});
  }
  return stripes;
}

void AddStraySpots(Scene* scene, const Sensor& sensor, int count, uint64_t seed) {
  for (int k = 0; k < count; ++k) {
    StraySpot spot;
    const double a = std::fmod(0.618034 * (k + 1) + 0.1 * seed, 1.0), b = std::fmod(0.381966 * (k + 3) + 0.37 * seed, 1.0);
    spot.pixel = Eigen::Vector2d(a * sensor.camera().width(), b * sensor.camera().height());
    spot.radius_px = 6.0 + 4.0 * k;
    spot.intensity = 0.9;
    spot.in_laser_off = k % 2 == 0;
    scene->stray_spots.push_back(spot);
  }
}

// Faint copies of the fan turned a little about the laser X axis: what a
// glossy panel reflects back into the scene, between the true lines.
void AddReflections(Scene* scene, const Sensor& sensor, double power) {
  if (power <= 0.0) return;
  const double spacing = sensor.plane_count() > 1
                             ? std::abs(sensor.plane_angles_rad().back() - sensor.plane_angles_rad().front()) / (sensor.plane_count() - 1)
                             : 0.05;
  for (int i = 0; i < sensor.plane_count(); ++i) {
    const double angle = sensor.plane_angles_rad()[i] + 0.45 * spacing;
    const Eigen::Vector3d normal(0.0, std::cos(angle), -std::sin(angle));  // laser frame, contains X
    scene->ghost_sheets.push_back({normal, 0.0, power});
  }
}

// Long lamps above the joint, placed where a panel's clear coat mirrors them
// into the camera: each band runs along the joint, across every stripe, on
// the reference panel `offset` mm from its edge or on the measured one.
// `band_mm` is the band's width on the panel.
void AddRoomLights(Scene* scene, const Sensor& sensor, const Eigen::Isometry3d& laser_from_specimen, int count, double gap,
                   double flush, double band_mm, double radiance) {
  const Eigen::Vector3d camera = sensor.camera_from_laser().inverse().translation();
  const Eigen::Vector3d up = laser_from_specimen.linear().col(2), along = laser_from_specimen.linear().col(1);
  constexpr double kBeyondMm = 400.0;  // from the panel to the lamp, along the mirrored view ray
  constexpr double kOffsetsMm[] = {-7.0, 9.0, -18.0, 20.0};
  for (int k = 0; k < count; ++k) {
    const double u = kOffsetsMm[k % 4] < 0 ? kOffsetsMm[k % 4] - 25.0 * (k / 4) : gap + kOffsetsMm[k % 4] + 25.0 * (k / 4);
    const Eigen::Vector3d on_panel = laser_from_specimen * Eigen::Vector3d(u, 0.0, u < 0 ? 0.0 : flush);
    const Eigen::Vector3d mirrored_camera = camera - 2.0 * (camera - on_panel).dot(up) * up;
    const double seen_from = (on_panel - mirrored_camera).norm();
    const Eigen::Vector3d centre = on_panel + kBeyondMm * (on_panel - mirrored_camera) / seen_from;
    RoomLight light;
    light.from = centre - 1000.0 * along;
    light.to = centre + 1000.0 * along;
    light.radius_mm = 0.5 * band_mm * (seen_from + kBeyondMm) / seen_from;
    light.radiance = radiance;
    scene->room_lights.push_back(light);
  }
}

SimulationCase BuildGapFlush(const Sensor& sensor, const ParameterValues& p) {
  const double gap = p.Number("gap"), flush = p.Number("flush");
  const double radius = p.Number("radius");
  const double radius_measured = p.Number("radius_measured") < 0 ? radius : p.Number("radius_measured");
  const double width = p.Number("width"), length = p.Number("length"), thickness = p.Number("thickness");
  if (!(gap > 0.0)) throw Error("scene gapflush: --gap must be positive");
  if (radius < 0.0 || radius >= thickness || radius_measured >= thickness) {
    throw Error("scene gapflush: --radius must be 0 (sharp) or positive and below --thickness");
  }
  const double coat = p.Number("coat"), coat_exponent = p.Number("coat_exponent");
  if (!(coat >= 0.0 && coat < 1.0)) throw Error("scene gapflush: --coat must be in [0, 1) (car paint 0.04–0.08; 0 = no clear coat)");
  if (!(coat_exponent >= 1.0)) throw Error("scene gapflush: --coat_exponent must be at least 1 (a polished coat 150–800)");
  if (!(p.Number("room_light_width") > 0.0)) throw Error("scene gapflush: --room_light_width must be positive (mm)");
  const SpecimenPlacement placement = PlacementFrom(p);
  const Eigen::Isometry3d pose = placement.LaserFromSpecimen();
  Material paint = Paint(p.Number("albedo"), p.Number("specular"), p.Number("texture"));
  paint.coat = coat;
  paint.coat_exponent = coat_exponent;

  SimView view;
  view.laser_off_image = p.Flag("laser_off");
  Scene& scene = view.scene;
  ApplyLighting(p, &scene);
  FlatFace reference{"reference", -width, 0.0, 0.0, length, 0.0, radius, thickness, paint};
  FlatFace measured{"measured", gap, gap + width, flush, length, radius_measured, 0.0, thickness, paint};
  AddFlatFace(&scene, pose, reference);
  AddFlatFace(&scene, pose, measured);
  const double floor_w = std::min(0.0, flush) - p.Number("floor_depth");
  Material floor = Paint(p.Number("floor_albedo"));
  floor.texture.kind = Texture::Kind::kNoise;
  floor.texture.amplitude = 0.3;
  AddSpecimenRectangle(&scene, pose, "floor", -width, gap + width, -0.5 * length, 0.5 * length, floor_w, floor);
  AddStraySpots(&scene, sensor, p.Integer("stray_spots"), 7);
  AddReflections(&scene, sensor, p.Number("reflections"));
  AddRoomLights(&scene, sensor, pose, p.Integer("room_lights"), gap, flush, p.Number("room_light_width"), p.Number("room_light"));

  SimulationCase result;
  result.views.push_back(view);
  json& truth = result.truth;
  truth["gap_mm"] = gap;
  truth["flush_mm"] = flush;
  truth["reference"] = "left";
  truth["edge_radius_mm"] = {radius, radius_measured};
  truth["laser_from_specimen"] = JsonPose(pose);
  truth["reference_normal"] = JsonVector(pose.linear().col(2));
  truth["stripes"] = JointStripeTruth(sensor, pose, 0.0, -radius, gap, flush - radius_measured, gap, flush);
  truth["definitions"] = "docs/gapflush.md";
  return result;
}

// Thesis Table 5-2: gap and flush at positions S1…S3 of the sample pattern;
// S4 (F4–F5) is not in the thesis.
struct PatternJoint {
  double gap, flush;
};
constexpr PatternJoint kPatternJoints[] = {{10.164, 0.94}, {10.172, 2.13}, {10.188, 5.21}, {10.170, 1.55}};
constexpr double kPatternFaceWidth = 40.0;

SimulationCase BuildSamplePattern(const Sensor& sensor, const ParameterValues& p) {
  const std::string position = p.Text("position");
  int joint = -1;
  for (int k = 0; k < 4; ++k) {
    if (position == std::string("S").append(std::to_string(k + 1))) joint = k;
  }
  if (joint < 0) throw Error("scene sample_pattern: --position must be S1, S2, S3 or S4, got '" + position + "'");
  const SpecimenPlacement placement = PlacementFrom(p);
  const Eigen::Isometry3d pose = placement.LaserFromSpecimen();
  const Material paint = Paint(p.Number("albedo"), p.Number("specular"), p.Number("texture"));
  const double length = 120.0, wall = p.Number("floor_depth");

  // Faces F1…F5 left to right; heights accumulate the flushes. Place the
  // specimen so the chosen joint's reference edge is at u = 0, w = 0.
  double u = 0.0, height = 0.0;
  std::vector<FlatFace> faces;
  for (int k = 0; k < 5; ++k) {
    faces.push_back({std::string("F").append(std::to_string(k + 1)), u, u + kPatternFaceWidth, height, length, 0.0, 0.0, 0.0, paint});
    if (k < 4) {
      u += kPatternFaceWidth + kPatternJoints[k].gap;
      height += kPatternJoints[k].flush;
    }
  }
  const double shift_u = faces[joint].u1, shift_w = faces[joint].height;
  SimView view;
  view.laser_off_image = p.Flag("laser_off");
  ApplyLighting(p, &view.scene);
  const double floor_w = -wall - shift_w;
  for (FlatFace& f : faces) {
    f.u0 -= shift_u;
    f.u1 -= shift_u;
    f.height -= shift_w;
    f.wall_depth = f.height - floor_w;
    AddFlatFace(&view.scene, pose, f);
  }
  Material floor = Paint(p.Number("floor_albedo"));
  AddSpecimenRectangle(&view.scene, pose, "floor", faces.front().u0, faces.back().u1, -0.5 * length, 0.5 * length,
                       floor_w, floor);

  SimulationCase result;
  result.views.push_back(view);
  const PatternJoint& j = kPatternJoints[joint];
  result.truth["gap_mm"] = j.gap;
  result.truth["flush_mm"] = j.flush;
  result.truth["reference"] = "left";
  result.truth["position"] = position;
  result.truth["laser_from_specimen"] = JsonPose(pose);
  result.truth["stripes"] = JointStripeTruth(sensor, pose, 0.0, 0.0, j.gap, j.flush, j.gap, j.flush);
  result.truth["definitions"] = "docs/gapflush.md";
  return result;
}

std::vector<SceneParameter> WithPlacement(std::vector<SceneParameter> own, const std::string& distance) {
  for (SceneParameter& p : PlacementParameters(distance)) own.push_back(p);
  return WithLighting(std::move(own));
}

}  // namespace

std::vector<BuiltinScene> PanelScenes() {
  return {
      {"gapflush",
       "two painted panels with a gap and flush, sharp or rounded edges, side walls and a dark floor behind the gap",
       WithPlacement({{"gap", "4.0", "gap between the panels' walls, perpendicular to the joint (mm)"},
                      {"flush", "0.5", "height of the measured (right) panel above the reference (left) one (mm)"},
                      {"radius", "0", "edge radius of both panels; 0 = sharp (mm)"},
                      {"radius_measured", "-1", "edge radius of the measured panel if different; -1 = same (mm)"},
                      {"albedo", "0.6", "paint reflectance; black paint is below 0.1"},
                      {"specular", "0", "strength of the laser glint on the paint"},
                      {"thickness", "3", "depth of the panel side walls (mm)"},
                      {"floor_depth", "15", "depth of the dark floor below the lower panel (mm)"},
                      {"floor_albedo", "0.05", "floor reflectance"},
                      {"width", "60", "width of each panel across the joint (mm)"},
                      {"length", "120", "length of the panels along the joint (mm)"},
                      {"texture", "0", "relative albedo variation of a noise texture on the panels (0 = plain)"},
                      {"stray_spots", "0", "number of stray light spots in the image"},
                      {"reflections", "0", "power of faint reflected laser lines between the true ones (0 = none)"},
                      {"coat", "0", "clear coat reflectance at normal incidence: highlights, mirrored lamps, a mirror bounce of the laser (0 = none; car paint 0.04–0.08)"},
                      {"coat_exponent", "400", "Blinn-Phong exponent of the clear coat's highlight (150–800)"},
                      {"room_lights", "0", "number of lamps mirrored in the clear coat as bands along the joint, across the stripes"},
                      {"room_light_width", "3", "width of each mirrored lamp's band on the panel (mm)"},
                      {"room_light", "30", "lamp radiance relative to full scale at gain 1 (the coat shows its reflectance times this)"},
                      {"laser_off", "on", "also render a laser-off image"}},
                     "220"),
       BuildGapFlush},
      {"sample_pattern",
       "the thesis's sample pattern: five flat steps F1…F5 with the gaps and flushes of Table 5-2, measured at S1…S4",
       WithPlacement({{"position", "S1", "joint to measure: S1 (F1–F2), S2 (F2–F3), S3 (F3–F4) or S4 (F4–F5)"},
                      {"albedo", "0.6", "surface reflectance"},
                      {"specular", "0", "strength of the laser glint"},
                      {"floor_depth", "20", "slot depth below the reference face (mm)"},
                      {"floor_albedo", "0.05", "reflectance of the slot floors"},
                      {"texture", "0", "relative albedo variation of a noise texture on the faces (0 = plain)"},
                      {"laser_off", "on", "also render a laser-off image"}},
                     "220"),
       BuildSamplePattern},
  };
}

}  // namespace monosl::sim
