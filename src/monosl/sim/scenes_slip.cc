// Built-in slip scene (thesis chapter 4): a grasped object whose face
// carries a rectangular label, one edge of it out of view, a single laser
// line across the face, slipping by programmed steps over a sequence.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/core/json_values.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

// The face frame in the camera frame: x along the label's visible edge, y
// along its sides towards the hidden edge, z into the face (away from the
// camera). The visible end edge lies between the laser line and the image
// border on the visible side, at `visible` of the way to the border; its
// sides run on past the other border.
Eigen::Isometry3d PlaceFace(const Sensor& sensor, const ParameterValues& p) {
  const PinholeCamera& camera = sensor.camera();
  const double distance = p.Number("distance");
  // The label's sides must cross the laser line, so its hidden edge lies
  // beyond one of the image borders the line runs along.
  const bool across = sensor.stripe_direction() == StripeDirection::kAcross;
  const std::string hidden = p.Text("hidden");
  const std::vector<std::string> sides = across ? std::vector<std::string>{"bottom", "top"} : std::vector<std::string>{"right", "left"};
  if (hidden != sides[0] && hidden != sides[1]) {
    throw Error("scene slip_sequence: --hidden must be " + sides[0] + " or " + sides[1] + " for a sensor whose laser line runs " +
                (across ? "across" : "down") + " the image");
  }
  const double sign = hidden == sides[0] ? 1.0 : -1.0;
  // Positions across the laser line: image rows for a line across the image, columns for one down it.
  const double laser_at = across ? sensor.StripePixelAt(0, distance).y() : sensor.StripePixelAt(0, distance).x();
  const double extent = across ? camera.height() : camera.width();
  if (laser_at < 0.1 * extent || laser_at > 0.9 * extent) {
    throw Error("scene slip_sequence: at this distance the laser line is near the image border; choose a --distance inside the working range");
  }
  const double mm_per_px = distance / (across ? camera.fy() : camera.fx());
  const double room_px = sign > 0 ? laser_at : extent - laser_at;
  const double visible = p.Number("visible");
  if (visible < 0.1 || visible > 0.95) throw Error("scene slip_sequence: --visible must be 0.1…0.95");
  const double edge_at = laser_at - sign * visible * room_px;
  // Unturned, y points down the image for a hidden bottom edge, up for top, right, left.
  const double towards_hidden = hidden == "bottom" ? 0.0 : hidden == "top" ? M_PI : hidden == "right" ? -0.5 * M_PI : 0.5 * M_PI;
  Eigen::Isometry3d camera_from_face = Eigen::Isometry3d::Identity();
  camera_from_face.linear() = (Eigen::AngleAxisd(p.Number("tilt_x") * kRadPerDeg, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(p.Number("tilt_y") * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(p.Number("spin") * kRadPerDeg + towards_hidden, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  // The label's visible edge centred along the laser line, at `edge_at` across it.
  const double offset_mm = (edge_at - (across ? camera.cy() : camera.cx())) * mm_per_px;
  camera_from_face.translation() = across ? Eigen::Vector3d(0.0, offset_mm, distance) : Eigen::Vector3d(offset_mm, 0.0, distance);
  return camera_from_face;
}

struct FaceSize {
  double label_h = 0.0;    // the label's length along its sides
  double half_span = 0.0;  // half the face's width that fills the view
};

// The label runs on past the hidden image border (its far edge must stay
// out of view even after the object has slipped), so its length follows
// from where the border's rays meet the face. Both ends of the visible edge
// must be in the image, clear of its borders.
FaceSize SizeFace(const Sensor& sensor, const Eigen::Isometry3d& camera_from_face, double label_w) {
  const PinholeCamera& camera = sensor.camera();
  const Eigen::Isometry3d face_from_camera = camera_from_face.inverse();
  FaceSize size;
  for (double column : {-0.2 * camera.width(), 1.2 * camera.width()}) {
    for (double row : {-0.2 * camera.height(), 1.2 * camera.height()}) {
      const std::optional<Eigen::Vector3d> ray = camera.PixelToRay(Eigen::Vector2d(column, row));
      if (!ray) continue;
      const Eigen::Vector3d direction = face_from_camera.linear() * ray->normalized();
      const Eigen::Vector3d origin = face_from_camera.translation();
      if (direction.z() <= 1e-6) {
        throw Error("scene slip_sequence: the face is tilted too far to be seen to the image border; reduce --tilt-x/--tilt-y");
      }
      const Eigen::Vector3d on_face = origin + direction * (-origin.z() / direction.z());
      size.label_h = std::max(size.label_h, on_face.y() + 20.0);
      size.half_span = std::max(size.half_span, std::abs(on_face.x()));
    }
  }
  const bool across = sensor.stripe_direction() == StripeDirection::kAcross;
  for (double u : {-0.5 * label_w, 0.5 * label_w}) {
    const Eigen::Vector2d corner = camera.Project(camera_from_face * Eigen::Vector3d(u, 0, 0));
    const double along = across ? corner.x() : corner.y(), length = across ? camera.width() : camera.height();
    if (!(along >= 0.03 * length && along <= 0.97 * length)) {
      throw Error("scene slip_sequence: the label's visible corners fall outside the image; use a narrower --label-width or a larger --distance");
    }
  }
  return size;
}

// The face rectangle with its label, in the face frame.
struct FaceLayout {
  double width = 0, height = 0, u0 = 0, v0 = 0;  // the rectangle's size and where its (u, v) corner lies
  double label_w = 0, label_h = 0;
  Material material;
  Eigen::Isometry3d Centre() const { return Eigen::Isometry3d(Eigen::Translation3d(u0 + 0.5 * width, v0 + 0.5 * height, 0.0)); }
};

FaceLayout LayFace(const ParameterValues& p, const FaceSize& size) {
  FaceLayout face;
  face.label_w = p.Number("label_width");
  // The face fills the view unless a width is given (then its side edges may show).
  face.width = p.Number("face_width") > 0 ? p.Number("face_width") : 2.0 * size.half_span;
  face.height = 2.0 * size.label_h + 60.0;
  // A given length may end the label in view: then all four edges show.
  face.label_h = p.Number("label_length") > 0 ? p.Number("label_length") : size.label_h;
  if (face.width < face.label_w + 10.0) throw Error("scene slip_sequence: --face-width must exceed --label-width by at least 10 mm");
  face.material.albedo = Eigen::Vector3d::Constant(p.Number("albedo"));
  face.material.texture.kind = Texture::Kind::kRectangle;
  face.material.texture.albedo2 = Eigen::Vector3d::Constant(p.Number("label_albedo"));
  face.material.texture.grain = p.Number("texture");
  face.material.texture.scale_mm = 4.0;
  // The face rectangle's (u, v) runs from its corner: put the label's visible edge at the face frame's origin.
  face.u0 = -0.5 * face.width;
  face.v0 = -0.5 * face.height + 0.5 * face.label_h - 30.0;
  face.material.texture.origin = Eigen::Vector2d(-0.5 * face.label_w - face.u0, 0.0 - face.v0);
  face.material.texture.size = Eigen::Vector2d(face.label_w, face.label_h);
  return face;
}

Material BackgroundMaterial(const ParameterValues& p) {
  Material background;
  background.albedo = Eigen::Vector3d::Constant(p.Number("background_albedo"));
  background.texture.kind = Texture::Kind::kNoise;
  background.texture.amplitude = p.Number("background_texture");
  background.texture.scale_mm = 20.0;
  return background;
}

SimulationCase BuildSlipSequence(const Sensor& sensor, const ParameterValues& p) {
  const int frames = p.Integer("frames");
  const std::vector<double> event_frames = p.Numbers("event_frames"), slips = p.Numbers("slips"), turns = p.Numbers("rotations");
  if (frames < 2 || frames > 2000) throw Error("scene slip_sequence: --frames must be 2…2000");
  if (event_frames.size() != slips.size() || slips.size() != turns.size()) {
    throw Error("scene slip_sequence: --event-frames, --slips and --rotations must list as many values each");
  }
  const double distance = p.Number("distance");
  const Eigen::Isometry3d camera_from_face = PlaceFace(sensor, p);
  const FaceLayout face = LayFace(p, SizeFace(sensor, camera_from_face, p.Number("label_width")));
  const Material background = BackgroundMaterial(p);
  const Eigen::Vector3d pivot(0.0, p.Number("pivot"), 0.0);  // where the gripper holds the object: rotations turn about it

  SimulationCase result;
  json frames_truth = json::array();
  double cumulative = 0.0, turn = 0.0;
  Eigen::Vector3d first_reference = Eigen::Vector3d::Zero(), previous_reference = Eigen::Vector3d::Zero();
  for (int k = 0; k < frames; ++k) {
    for (size_t e = 0; e < event_frames.size(); ++e) {
      if (static_cast<int>(event_frames[e]) != k) continue;
      cumulative += slips[e];
      turn += turns[e];
    }
    // The object slides along its sides (out of the gripper) and turns about its face normal.
    const Eigen::Isometry3d motion = Eigen::Translation3d(0.0, cumulative, 0.0) * Eigen::Translation3d(pivot) *
                                     Eigen::AngleAxisd(turn * kRadPerDeg, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-pivot);
    const Eigen::Isometry3d camera_from_object = camera_from_face * motion;
    SimView view;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d", k);
    view.name = name;
    view.scene.frame = Scene::Frame::kCamera;
    ApplyLighting(p, &view.scene);
    view.scene.primitives.push_back(Primitive::Rectangle("face", camera_from_object * face.Centre(), face.width, face.height, face.material));
    view.scene.primitives.push_back(Primitive::Rectangle(
        "background", Eigen::Isometry3d(Eigen::Translation3d(0, 0, distance + 400.0)), 4000, 4000, background));
    // The reference point: the middle of the label's visible edge.
    const Eigen::Vector3d reference = camera_from_object * Eigen::Vector3d(0, 0, 0);
    if (k == 0) first_reference = previous_reference = reference;
    const double slip = (reference - first_reference).norm(), increment = (reference - previous_reference).norm();
    previous_reference = reference;
    view.truth = {{"camera_from_object", JsonPose(camera_from_object)}, {"reference_mm", JsonVector(reference)},
                  {"slip_mm", slip}, {"increment_mm", increment}, {"rotation_deg", turn}};
    frames_truth.push_back({{"frame", k}, {"slip_mm", slip}, {"increment_mm", increment}, {"rotation_deg", turn},
                            {"event", increment > p.Number("threshold")}});
    result.views.push_back(view);
  }
  result.truth["frames"] = frames_truth;
  result.truth["label_mm"] = {face.label_w, face.label_h};
  result.truth["visible_edge_mm"] = face.label_w;
  result.truth["frame_rate_hz"] = 30;
  result.truth["reference"] = "the middle of the label's visible end edge (P1P2)";
  return result;
}

}  // namespace

std::vector<BuiltinScene> SlipScenes() {
  return {{"slip_sequence",
           "a grasped object's face with a rectangular label, one edge out of view, crossed by one laser line, slipping by "
           "programmed steps (30 frames/s)",
           WithLighting({{"distance", "500", "distance of the face (mm)"},
            {"label_width", "100", "width of the label, the length of its visible edge (mm); its sides run on out of view"},
            {"visible", "0.6", "where the label's visible edge lies, as a share of the way from the laser line to the image border, 0.1…0.95"},
            {"label_length", "0", "length of the label's sides (mm); 0 = they run on out of view (the thesis's case)"},
            {"hidden", "bottom", "which label edge is out of view: bottom or top (right or left for a laser line down the image)"},
            {"face_width", "0", "width of the object's face (mm); 0 = it fills the view"},
            {"tilt_x", "8", "tilt of the face about camera X (deg)"},
            {"tilt_y", "-6", "tilt of the face about camera Y (deg)"},
            {"spin", "4", "rotation of the label in the image (deg)"},
            {"albedo", "0.75", "face reflectance"},
            {"label_albedo", "0.08", "label reflectance"},
            {"texture", "0", "relative albedo variation over the face and label (a printed or grainy surface; 0 = plain)"},
            {"background_albedo", "0.04", "reflectance of what lies behind the object (seen when --face-width is given)"},
            {"background_texture", "0", "relative albedo variation of the background"},
            {"frames", "60", "frames in the sequence"},
            {"event_frames", "10,20,30,40", "frames at which the object slips"},
            {"slips", "0.2,0.6,0.4,1.0", "how far it slips each time (mm)"},
            {"rotations", "1,0,1,0", "how far it turns about its face normal each time (deg)"},
            {"pivot", "10", "the object turns about a point this far from the visible edge, along the label's centre line (mm)"},
            {"threshold", "0.5", "a step above this is a slip event in the truth (mm)"}}, "0.35"),
           BuildSlipSequence}};
}

}  // namespace monosl::sim
