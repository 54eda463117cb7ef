#include "condition_sweep.h"

#include "sweep_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_file.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/stripe_truth.h"

namespace monosl::bench {
namespace {

using nlohmann::json;

constexpr int kWidth = 1280, kHeight = 960;
constexpr double kMinVisiblePx = 64.0;  // a line counts as in view when this much of it (5 % of the image) is seen on the specimen
// Bump when the drawing changes, so cached frames are rendered again.
constexpr int kFormatVersion = 6;
constexpr int kPhotoFormatVersion = 2;
constexpr double kMinLineSpacingPx = 30.0;  // a multi-line design's lines lie at least this far apart in the image

// Field of view along the image width at a distance (mm).
double FieldWidth(const DrawnSensor& s, double distance) {
  return s.design.image_width * s.design.pixel_pitch_um * 1e-3 * distance / s.design.focal_length_mm;
}

// A distance along laser Z: inside the working range (away from its ends), or beyond it.
double DrawDistance(const WorkingRange& range, Draw& d, bool* in_range) {
  const double span = range.max_mm - range.min_mm;
  *in_range = d.Chance(0.78);
  if (*in_range) return d.Uniform(range.min_mm + 0.04 * span, range.max_mm - 0.04 * span);
  return d.Chance(0.5) ? d.Uniform(range.min_mm - 0.3 * span, range.min_mm - 0.06 * span)
                       : d.Uniform(range.max_mm + 0.06 * span, range.max_mm + 0.35 * span);
}

// Camera and laser conditions: speckle, blur, noise, room light, laser power.
void DrawRendering(const DrawnSensor& s, Draw& d, DrawnFrame* frame, double albedo) {
  sim::RenderOptions& o = frame->render;
  o.camera.supersampling = 2;
  o.camera.jitter = true;
  o.camera.speckle_contrast = d.Uniform(0.1, 0.4);
  o.camera.blur_sigma_px = d.Uniform(0.5, 1.5);
  o.camera.bits = s.bits;
  o.camera.colour = s.colour;
  o.laser.colour = s.laser_rgb;
  o.laser.sheet_sigma_mm = d.Uniform(0.04, 0.12);
  // The stripe's peak on the paint at 0.3…0.8 of full scale: an exposure a user would set.
  o.laser.power = d.Uniform(0.3, 0.8) / std::max(0.1, albedo);
  if (albedo < 0.12) o.camera.gain = d.Uniform(2.0, 5.0);
  frame->laser_off = d.Chance(s.colour ? 0.25 : 0.5);
  char text[200];
  std::snprintf(text, sizeof text, "speckle %.2f blur %.2f albedo %.2f%s%s", o.camera.speckle_contrast, o.camera.blur_sigma_px,
                albedo, frame->laser_off ? " +off" : "", s.colour ? " room-light" : "");
  frame->conditions = text;
}

// The class of a simulator frame: its hardest condition.
std::string SimulatorClass(const DrawnSensor& s, const DrawnFrame& f, double albedo) {
  if (albedo < 0.12) return "dark paint";
  if (f.scene.count("stray_spots") && f.scene.at("stray_spots") != "0") return "stray spots";
  if (s.colour) return f.laser_off ? "colour, laser-off" : "colour, room light";
  return f.laser_off ? "mono, laser-off" : "mono";
}

void DrawLighting(const DrawnSensor& s, Draw& d, DrawnFrame* frame) {
  if (s.colour) {
    frame->scene["ambient"] = Number(d.Uniform(0.2, 0.5));
    frame->scene["ambient_colour"] = "1," + Number(d.Uniform(0.8, 0.95)) + "," + Number(d.Uniform(0.6, 0.85));
  } else {
    frame->scene["ambient"] = Number(d.Uniform(0.05, 0.3));
  }
}

DrawnFrame DrawGapFlush(const DrawnSensor& s, uint64_t seed, uint64_t stream) {
  Draw d(seed, stream);
  DrawnFrame f;
  f.kind = "gapflush";
  f.sensor = s.index;
  f.seed = seed * 1000003 + stream;
  bool in_range;
  const double distance = DrawDistance(*s.sensor.working_range(), d, &in_range);
  const double field = FieldWidth(s, distance);
  const double field_height = field * s.design.image_height / s.design.image_width;
  f.scene["distance"] = Number(distance);
  // A one-line gauge is held square to the joint (it cannot see the joint's direction); others at any angle.
  const bool square = s.design.line_count == 1;
  f.scene["tilt_x"] = Number(square ? d.Uniform(-1, 1) : d.Uniform(-12, 12));
  f.scene["tilt_y"] = Number(d.Uniform(-12, 12));
  f.scene["spin"] = Number(square ? d.Uniform(-1, 1) : d.Uniform(-8, 8));
  f.scene["offset_x"] = Number(d.Uniform(-0.35, 0.35) * field);
  f.scene["offset_y"] = Number(d.Uniform(-0.12, 0.12) * field_height);
  f.scene["gap"] = Number(d.Uniform(1.0, 5.0));
  f.scene["flush"] = Number(d.Uniform(-1.0, 1.0));
  f.scene["width"] = Number(0.8 * field);
  f.scene["length"] = Number(2.0 * field_height + 40.0);
  const double albedo = d.Chance(0.1) ? d.Uniform(0.05, 0.1) : d.Uniform(0.15, 0.8);
  f.scene["albedo"] = Number(albedo);
  f.scene["texture"] = Number(d.Uniform(0.0, 0.15));
  f.scene["stray_spots"] = std::to_string(d.Integer(0, 3));
  DrawLighting(s, d, &f);
  DrawRendering(s, d, &f, albedo);
  f.scene["laser_off"] = f.laser_off ? "on" : "off";
  f.condition_class = SimulatorClass(s, f, albedo);
  return f;
}

DrawnFrame DrawPlane(const DrawnSensor& s, uint64_t seed, uint64_t stream) {
  Draw d(seed, stream);
  DrawnFrame f;
  f.kind = "plane";
  f.sensor = s.index;
  f.seed = seed * 1000003 + stream;
  bool in_range;
  const double distance = DrawDistance(*s.sensor.working_range(), d, &in_range);
  const double field = FieldWidth(s, distance);
  f.scene["distance"] = Number(distance);
  f.scene["angle"] = Number(d.Uniform(0.0, 35.0));
  f.scene["axis"] = Number(d.Uniform(0.0, 360.0));
  f.scene["size"] = Number(d.Chance(0.7) ? 3.0 * field : d.Uniform(0.7, 1.2) * field);
  const double albedo = d.Uniform(0.15, 0.8);
  f.scene["albedo"] = Number(albedo);
  f.scene["texture"] = Number(d.Uniform(0.0, 0.15));
  DrawLighting(s, d, &f);
  DrawRendering(s, d, &f, albedo);
  f.scene["laser_off"] = f.laser_off ? "on" : "off";
  f.condition_class = SimulatorClass(s, f, albedo);
  return f;
}

// A gap & flush frame on glossy paint: a clear coat of reflectance 0.04–0.08
// at normal incidence (Blinn-Phong exponent 150–800), half of them held
// near the bisector of laser and camera (about laser X, by half the
// triangulation angle ± 25 %, either way: one way lights the highlight),
// 0–2 lamps mirrored in the coat as bands 30–90 px wide near the joint,
// rounded edges on a third, the paint from black to white; a laser-off
// frame on 70 % of them.
DrawnFrame DrawGlossyGapFlush(const DrawnSensor& s, uint64_t seed, uint64_t stream) {
  DrawnFrame f = DrawGapFlush(s, seed, stream);
  Draw d(seed, stream + 4242);
  f.scene["coat"] = Number(d.Uniform(0.04, 0.08));
  f.scene["coat_exponent"] = Number(d.Uniform(150.0, 800.0));
  const double triangulation_deg = std::atan(s.design.baseline_mm / s.design.working_distance_mm) * kDegPerRad;
  if (d.Chance(0.5)) f.scene["tilt_x"] = Number((d.Chance(0.5) ? 1 : -1) * 0.5 * triangulation_deg * d.Uniform(0.75, 1.25));
  const double mm_per_px = FieldWidth(s, std::stod(f.scene["distance"])) / s.design.image_width;
  f.scene["room_lights"] = std::to_string(d.Integer(0, 2));
  f.scene["room_light_width"] = Number(d.Uniform(30.0, 90.0) * mm_per_px);
  f.scene["room_light"] = Number(d.Uniform(15.0, 40.0));
  if (d.Chance(0.33)) f.scene["radius"] = Number(d.Uniform(0.5, 2.0));
  const double albedo = d.Chance(0.4) ? d.Uniform(0.04, 0.12) : d.Uniform(0.15, 0.7);
  f.scene["albedo"] = Number(albedo);
  f.scene["texture"] = "0";
  DrawRendering(s, d, &f, albedo);
  if (albedo < 0.12) f.render.camera.gain = d.Uniform(3.0, 7.0);
  f.laser_off = d.Chance(0.7);
  f.scene["laser_off"] = f.laser_off ? "on" : "off";
  f.condition_class = "glossy clear coat";
  f.conditions += " coat " + f.scene["coat"] + " lamps " + f.scene["room_lights"];
  return f;
}

// A frame of the photo model from a simulator frame's scene.
void MakePhotoFrame(const DrawnSensor& s, const std::vector<std::string>& photographs, DrawnFrame* f) {
  f->model = ImageModel::kPhotographs;
  f->photo = DrawPhotoConditions(s, f->seed, photographs);
  Draw d(f->seed, 515151);
  if (f->kind == "plane") f->scene["angle"] = Number(d.Uniform(0.0, 45.0));
  if (std::isfinite(f->photo.albedo)) f->scene["albedo"] = Number(f->photo.albedo);
  f->scene["texture"] = "0";
  if (f->kind == "gapflush") f->scene["stray_spots"] = "0";
  f->laser_off = f->photo.laser_off;
  f->scene["laser_off"] = f->laser_off ? "on" : "off";
  const bool glossy = f->condition_class == "glossy clear coat";
  // The photograph stands for everything but the laser's light, lamps mirrored in the coat too.
  if (glossy) f->scene["room_lights"] = "0";
  f->condition_class = glossy ? f->condition_class : ToString(f->photo.condition);
  f->conditions = f->photo.Describe() + (glossy ? " glossy coat " + f->scene["coat"] : "") + (f->laser_off ? " +off" : "");
}

DrawnFrame DrawIdentityPlane(const DrawnSensor& s, uint64_t seed, uint64_t stream) {
  DrawnFrame f = DrawPlane(s, seed, stream);
  Draw d(seed, stream + 7777);
  const WorkingRange& range = *s.sensor.working_range();
  const double span = range.max_mm - range.min_mm;
  const double distance = d.Chance(0.5) ? d.Uniform(range.min_mm - 0.9 * span, range.min_mm - 0.05 * span)
                                        : d.Uniform(range.max_mm + 0.05 * span, range.max_mm + 0.9 * span);
  f.scene["distance"] = Number(distance);
  f.scene["size"] = Number(4.0 * FieldWidth(s, distance));
  f.scene["angle"] = Number(d.Uniform(0.0, 30.0));
  return f;
}

// Planes whose stripe is seen over at least kMinVisiblePx on a primitive whose name passes `on`.
std::set<int> VisiblePlanes(const std::vector<sim::TruthPiece>& truth, const sim::Scene& scene,
                            const std::function<bool(const std::string&)>& on) {
  std::map<int, double> seen;
  for (const sim::TruthPiece& piece : truth) {
    for (size_t i = 1; i < piece.points.size(); ++i) {
      const sim::TruthPoint& a = piece.points[i - 1];
      const sim::TruthPoint& b = piece.points[i];
      if (a.primitive < 0 || a.primitive != b.primitive || !on(scene.primitives[a.primitive].name)) continue;
      seen[piece.plane] += (b.pixel - a.pixel).norm();
    }
  }
  std::set<int> planes;
  for (const auto& [plane, length] : seen) {
    if (length >= kMinVisiblePx) planes.insert(plane);
  }
  return planes;
}

json Planes(const std::set<int>& planes) { return json(std::vector<int>(planes.begin(), planes.end())); }

}  // namespace

const char* ToString(ImageModel model) { return model == ImageModel::kSimulator ? "simulator" : "photographs"; }

const char* ToString(Expected expected) {
  switch (expected) {
    case Expected::kMeasure: return "measure";
    case Expected::kOutOfRange: return "out_of_range";
    case Expected::kUndecided: return "undecided";
    case Expected::kNoAnswer: return "no_answer";
  }
  return "?";
}

std::vector<DrawnSensor> DrawSensors(int count, uint64_t seed) {
  std::vector<DrawnSensor> sensors;
  // Line counts cycle through 1…7; the rest is drawn until the design fits.
  for (int i = 0; static_cast<int>(sensors.size()) < count; ++i) {
    Draw d(seed, 1000 + i);
    DrawnSensor s;
    const int lines = 1 + static_cast<int>(sensors.size()) % 7;
    s.index = static_cast<int>(sensors.size());
    SensorDesign& g = s.design;
    g.image_width = kWidth;
    g.image_height = kHeight;
    g.pixel_pitch_um = d.Uniform(3.45, 5.5);
    g.focal_length_mm = d.Uniform(8.0, 25.0);
    g.line_count = lines;
    const double field = d.Uniform(40.0, 110.0);  // along the stripes at the working distance (mm): a gauge's view
    g.working_distance_mm = g.focal_length_mm * field / (g.image_width * g.pixel_pitch_um * 1e-3);
    g.working_half_range_mm = g.working_distance_mm * d.Uniform(0.1, 0.25);
    g.baseline_mm = d.Uniform(20.0, 120.0);
    const double triangulation_deg = std::atan(g.baseline_mm / g.working_distance_mm) * kDegPerRad;
    if (triangulation_deg < 5.0 || triangulation_deg > 35.0) continue;  // no plant gauge is built so
    g.distortion = {d.Uniform(-0.15, 0.03), d.Uniform(-0.02, 0.05), 0.0, 0.0, 0.0};
    const double format = d.Uniform(0.0, 1.0);
    s.colour = format < 0.4;
    s.bits = format > 0.75 ? 12 : 8;
    if (s.colour && d.Chance(0.25)) s.laser_rgb = Eigen::Vector3d(0.06, 1.0, 0.12);  // a green laser
    try {
      s.sensor = DesignSensor(g);
    } catch (const Error&) {
      continue;  // the lines' bands do not fit the image: draw again
    }
    // Lines a few pixels apart merge into one band: no one builds a sensor so.
    const double focal_px = g.focal_length_mm / (g.pixel_pitch_um * 1e-3);
    if (lines > 1 && focal_px * std::tan(*s.sensor.line_spacing_deg() * kRadPerDeg) < kMinLineSpacingPx) continue;
    char text[240];
    std::snprintf(text, sizeof text, "%d line%s, f %.1f mm, baseline %.0f mm, %.0f±%.0f mm, k1 %+.3f, %s", g.line_count,
                  g.line_count == 1 ? "" : "s", g.focal_length_mm, g.baseline_mm, g.working_distance_mm,
                  g.working_half_range_mm, g.distortion[0],
                  s.colour ? (s.laser_rgb.y() > 0.5 ? "RGB green laser" : "RGB red laser") : (s.bits == 8 ? "mono8" : "mono16"));
    s.summary = text;
    sensors.push_back(std::move(s));
  }
  return sensors;
}

std::vector<DrawnFrame> DrawFrames(const std::vector<DrawnSensor>& sensors, int gapflush_per_sensor, int planes_per_sensor,
                                   uint64_t seed) {
  std::vector<DrawnFrame> frames;
  for (const DrawnSensor& s : sensors) {
    for (int k = 0; k < gapflush_per_sensor; ++k) frames.push_back(DrawGapFlush(s, seed, 100000 * s.index + k));
    for (int k = 0; k < planes_per_sensor; ++k) frames.push_back(DrawPlane(s, seed, 100000 * s.index + 50000 + k));
  }
  return frames;
}

std::vector<DrawnFrame> DrawGlossyFrames(const std::vector<DrawnSensor>& sensors, int per_sensor, uint64_t seed) {
  std::vector<DrawnFrame> frames;
  for (const DrawnSensor& s : sensors) {
    for (int k = 0; k < per_sensor; ++k) frames.push_back(DrawGlossyGapFlush(s, seed, 100000 * s.index + 80000 + k));
  }
  return frames;
}

std::vector<DrawnFrame> DrawPhotoFrames(const std::vector<DrawnSensor>& sensors, int gapflush_per_sensor, int planes_per_sensor,
                                        int glossy_per_sensor, uint64_t seed, const std::vector<std::string>& photographs) {
  std::vector<DrawnFrame> frames = DrawFrames(sensors, gapflush_per_sensor, planes_per_sensor, seed);
  for (DrawnFrame& f : DrawGlossyFrames(sensors, glossy_per_sensor, seed)) frames.push_back(f);
  for (DrawnFrame& f : frames) MakePhotoFrame(sensors[f.sensor], photographs, &f);
  return frames;
}

std::vector<DrawnFrame> DrawIdentityFrames(const std::vector<DrawnSensor>& sensors, int per_sensor, uint64_t seed) {
  std::vector<DrawnFrame> frames;
  for (const DrawnSensor& s : sensors) {
    if (s.design.line_count < 4) continue;
    for (int k = 0; k < per_sensor; ++k) frames.push_back(DrawIdentityPlane(s, seed, 100000 * s.index + 70000 + k));
  }
  return frames;
}

void RenderFrame(const DrawnSensor& s, const DrawnFrame& frame, const std::string& folder) {
  const int version = frame.model == ImageModel::kSimulator ? kFormatVersion : kPhotoFormatVersion;
  if (IsCached(folder, version, frame.seed)) return;
  FreshFolder(folder);
  const sim::SimulationCase simulation = sim::BuildBuiltinScene(frame.kind, s.sensor, frame.scene);
  const sim::SimView& view = simulation.views.front();
  if (frame.model == ImageModel::kSimulator) {
    const sim::Renderer renderer(s.sensor, view.scene, frame.render);
    const sim::RenderedFrame rendered = renderer.Render(frame.seed, frame.laser_off);
    WriteImage(folder + "/image.png", rendered.image);
    if (frame.laser_off) WriteImage(folder + "/image_off.png", rendered.laser_off);
  } else {
    // Only the laser's light on the specimen comes from the simulator, as one grey radiance.
    sim::RenderOptions options = frame.render;
    options.camera.colour = false;
    const sim::Renderer renderer(s.sensor, view.scene, options);
    cv::Mat ambient, laser, on, off;
    renderer.RenderRadiance(frame.seed, &ambient, &laser);
    ComposePhotoFrames(s, laser, frame.photo, frame.seed, &on, frame.laser_off ? &off : nullptr);
    WriteImage(folder + "/image.png", on);
    if (frame.laser_off) WriteImage(folder + "/image_off.png", off);
  }
  SaveSensor(s.sensor, folder + "/sensor.yaml");

  const std::vector<sim::TruthPiece> stripes = sim::TraceStripes(s.sensor, view.scene);
  json truth = simulation.truth;
  truth["format_version"] = version;
  truth["image_model"] = ToString(frame.model);
  truth["condition_class"] = frame.condition_class;
  truth["frame_seed"] = frame.seed;
  truth["kind"] = frame.kind;
  truth["sensor_index"] = s.index;
  truth["sensor_summary"] = s.summary;
  truth["conditions"] = frame.conditions;
  truth["scene_parameters"] = frame.scene;
  const WorkingRange range = *s.sensor.working_range();
  const int planes = s.sensor.plane_count();
  Expected expected;
  if (frame.kind == "gapflush") {
    auto top = [](const std::string& name) { return name.size() > 4 && name.compare(name.size() - 4, 4, "_top") == 0; };
    const std::set<int> visible = VisiblePlanes(stripes, view.scene, top);
    const std::set<int> on_reference = VisiblePlanes(stripes, view.scene, [](const std::string& n) { return n == "reference_top"; });
    const std::set<int> on_measured = VisiblePlanes(stripes, view.scene, [](const std::string& n) { return n == "measured_top"; });
    std::set<int> crossing;
    std::set_intersection(on_reference.begin(), on_reference.end(), on_measured.begin(), on_measured.end(),
                          std::inserter(crossing, crossing.begin()));
    std::vector<double> depths;
    for (const json& stripe : truth["stripes"]) {
      if (crossing.count(stripe["plane"].get<int>())) depths.push_back(stripe["reference_edge_mm"][2].get<double>());
    }
    const double depth = Mean(depths);
    const bool in_range = range.Contains(depth);
    const int needed = planes == 1 ? 1 : 2;
    if (static_cast<int>(crossing.size()) < needed) {
      expected = Expected::kNoAnswer;
    } else if (static_cast<int>(visible.size()) == planes) {
      expected = in_range ? Expected::kMeasure : Expected::kOutOfRange;
    } else {
      expected = Expected::kUndecided;
    }
    truth["visible_planes"] = Planes(visible);
    truth["crossing_planes"] = Planes(crossing);
    truth["depth_mm"] = depth;
    truth["in_range"] = in_range;
  } else {
    const std::set<int> visible = VisiblePlanes(stripes, view.scene, [](const std::string& n) { return n == "plane"; });
    std::vector<double> depths;
    for (const sim::TruthPiece& piece : stripes) {
      for (const sim::TruthPoint& p : piece.points) depths.push_back(p.laser.z());
    }
    const double depth = Median(depths);
    const bool in_range = range.Contains(depth);
    if (visible.size() < 2) {
      expected = Expected::kNoAnswer;
    } else if (static_cast<int>(visible.size()) == planes) {
      expected = in_range ? Expected::kMeasure : Expected::kOutOfRange;
    } else {
      expected = Expected::kUndecided;
    }
    truth["visible_planes"] = Planes(visible);
    truth["depth_mm"] = depth;
    truth["in_range"] = in_range;
  }
  truth["expected"] = ToString(expected);
  std::ofstream out(folder + "/truth.json");
  out << truth.dump(1) << "\n";
}

}  // namespace monosl::bench
