// Built-in calibration scenes: a dark rectangle on a white plane seen in
// laser-on/laser-off pairs (thesis 2.3), and a chessboard (thesis 2.2).
#include <cmath>

#include "monosl/core/error.h"
#include "monosl/core/json_values.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/random.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

json LaserTruth(const Sensor& sensor) {
  json planes = json::array();
  for (const Plane& p : sensor.laser_planes()) {
    planes.push_back({p.normal.x(), p.normal.y(), p.normal.z(), p.offset});
  }
  return {{"laser_planes", planes}, {"camera_from_laser", JsonPose(sensor.camera_from_laser())}};
}

// A target pose (camera frame, target Z pointing away from the camera, as
// OpenCV's board frames): fronto-parallel, turned by `tilt` about a random
// axis in its plane, centred near `centre`.
Eigen::Isometry3d TiltedPose(Random& random, const Eigen::Vector3d& centre, double tilt_rad) {
  const double axis_angle = 2.0 * M_PI * random.Uniform();
  const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(tilt_rad, axis).toRotationMatrix();
  t.translation() = centre;
  return t;
}

bool AllInside(const Sensor& sensor, const Eigen::Isometry3d& camera_from_target, const std::vector<Eigen::Vector3d>& points,
               double margin_px) {
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d pixel = sensor.camera().Project(camera_from_target * p);
    if (!pixel.allFinite() || pixel.x() < margin_px || pixel.y() < margin_px ||
        pixel.x() > sensor.camera().width() - 1 - margin_px || pixel.y() > sensor.camera().height() - 1 - margin_px) {
      return false;
    }
  }
  return true;
}

// A flat board in the target frame: [x0, x0 + width] × [y0, y0 + height] at z = 0.
Primitive Board(const std::string& name, const Eigen::Isometry3d& camera_from_target, double x0, double y0, double width,
                double height, Material material) {
  const Eigen::Isometry3d pose = camera_from_target * Eigen::Translation3d(x0 + 0.5 * width, y0 + 0.5 * height, 0.0);
  return Primitive::Rectangle(name, pose, width, height, material);
}

SimulationCase BuildRectangle(const Sensor& sensor, const ParameterValues& p) {
  const auto [width, height] = p.Pair("rectangle");
  const auto [board_w, board_h] = p.Pair("board");
  const int poses = p.Integer("poses");
  const double tilt = p.Number("tilt") * kRadPerDeg;
  if (poses < 1 || poses > 100) throw Error("scene calib_rectangle: --poses must be 1…100");
  if (width <= 0 || height <= 0 || board_w <= width || board_h <= height) {
    throw Error("scene calib_rectangle: --rectangle must be positive and smaller than --board");
  }
  Random random(static_cast<uint64_t>(p.Integer("pose_seed")), 77);
  const double distance = p.Number("distance");
  const int middle = sensor.plane_count() / 2;
  const Eigen::Vector3d aim = sensor.camera_from_laser() * Eigen::Vector3d(0.0, distance * std::tan(sensor.plane_angles_rad()[middle]), distance);
  const std::vector<Eigen::Vector3d> vertices{{0, 0, 0}, {width, 0, 0}, {width, height, 0}, {0, height, 0}};

  SimulationCase result;
  json poses_truth = json::array();
  for (int k = 0; k < poses; ++k) {
    Eigen::Isometry3d camera_from_target;
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      const double jitter = p.Number("jitter");
      // One draw per statement, so that a seed gives the same poses on every build.
      const double dz = random.Uniform() - 0.5, dy = random.Uniform() - 0.5, dx = random.Uniform() - 0.5;
      const Eigen::Vector3d centre = aim + jitter * Eigen::Vector3d(dx, dy, dz);
      const Eigen::Isometry3d centred = TiltedPose(random, centre, tilt);
      camera_from_target = centred * Eigen::Translation3d(-0.5 * width, -0.5 * height, 0.0);
      placed = AllInside(sensor, camera_from_target, vertices, 0.03 * sensor.camera().width());
    }
    if (!placed) throw Error("scene calib_rectangle: cannot place the rectangle in view at this tilt and distance; "
                             "use a smaller --rectangle, --tilt or a larger --distance");
    SimView view;
    char name[32];
    std::snprintf(name, sizeof name, "pose_%02d", k);
    view.name = name;
    view.laser_off_image = true;
    view.scene.frame = Scene::Frame::kCamera;
    ApplyLighting(p, &view.scene);
    Material white;
    white.albedo = Eigen::Vector3d::Constant(p.Number("albedo"));
    white.texture.kind = Texture::Kind::kRectangle;
    white.texture.albedo2 = Eigen::Vector3d::Constant(p.Number("rectangle_albedo"));
    const double x0 = 0.5 * (width - board_w), y0 = 0.5 * (height - board_h);
    white.texture.origin = Eigen::Vector2d(-x0, -y0);
    white.texture.size = Eigen::Vector2d(width, height);
    view.scene.primitives.push_back(Board("target", camera_from_target, x0, y0, board_w, board_h, white));
    json vertices_px = json::array();
    for (const Eigen::Vector3d& v : vertices) {
      const Eigen::Vector2d pixel = sensor.camera().Project(camera_from_target * v);
      vertices_px.push_back({pixel.x(), pixel.y()});
    }
    view.truth["camera_from_target"] = JsonPose(camera_from_target);
    view.truth["vertices_px"] = vertices_px;
    poses_truth.push_back({{"name", view.name}, {"camera_from_target", JsonPose(camera_from_target)}, {"vertices_px", vertices_px}});
    result.views.push_back(view);
  }
  result.truth = LaserTruth(sensor);
  result.truth["rectangle_mm"] = {width, height};
  result.truth["poses"] = poses_truth;
  result.truth["target_frame"] = "origin at the rectangle's first vertex, X along its width, Y along its height, Z away from the camera";
  return result;
}

struct BoardLayout {
  int columns = 0, rows = 0;
  double square = 0;
  double margin = 1;  // the white border, in squares
  bool circles = false;
};

// A random pose of the board in view: anywhere in the field (a good
// calibration sees the board reach the image's corners), tilted by a third
// of the largest tilt or more; with the laser on, where the laser's middle
// line crosses the field.
Eigen::Isometry3d PlaceBoard(const Sensor& sensor, const BoardLayout& b, double tilt, double distance, bool laser, Random& random) {
  const PinholeCamera& camera = sensor.camera();
  // Inner corners at (i·s, j·s); the squares run one square beyond them.
  const std::vector<Eigen::Vector3d> outer{{-b.square, -b.square, 0}, {b.columns * b.square, -b.square, 0},
                                           {b.columns * b.square, b.rows * b.square, 0}, {-b.square, b.rows * b.square, 0}};
  for (int attempt = 0; attempt < 500; ++attempt) {
    const double z = distance * (0.85 + 0.3 * random.Uniform());
    // One draw per statement, so that a seed gives the same poses on every build.
    const double across_y = random.Uniform() - 0.5, across_x = random.Uniform() - 0.5;
    Eigen::Vector3d centre(z * across_x * camera.width() / camera.fx() * 0.9, z * across_y * camera.height() / camera.fy() * 0.9, z);
    if (laser) {
      const int middle = sensor.plane_count() / 2;
      const Eigen::Vector3d on_line = sensor.camera_from_laser() * Eigen::Vector3d(0.0, z * std::tan(sensor.plane_angles_rad()[middle]), z);
      centre = on_line + 0.2 * (centre - Eigen::Vector3d(0, 0, z));
    }
    const Eigen::Isometry3d centred = TiltedPose(random, centre, tilt * (1.0 + 2.0 * random.Uniform()) / 3.0);
    const Eigen::Isometry3d camera_from_board =
        centred * Eigen::Translation3d(-0.5 * (b.columns - 1) * b.square, -0.5 * (b.rows - 1) * b.square, 0.0);
    if (AllInside(sensor, camera_from_board, outer, 4.0)) return camera_from_board;
  }
  throw Error("scene calib_chessboard: cannot place the board in view; use a smaller --square or a larger --distance");
}

// The board with a white border of `margin` squares around its squares (or circles).
Primitive BoardPrimitive(const ParameterValues& p, const BoardLayout& b, const Eigen::Isometry3d& camera_from_board) {
  Material m;
  m.albedo = Eigen::Vector3d::Constant(p.Number("albedo"));
  m.texture.albedo2 = Eigen::Vector3d::Constant(p.Number("black_albedo"));
  m.texture.square_mm = b.square;
  const double margin = b.margin * b.square;
  const double x0 = -b.square - margin, y0 = -b.square - margin;
  const double board_w = (b.columns + 1) * b.square + 2 * margin, board_h = (b.rows + 1) * b.square + 2 * margin;
  if (b.circles) {
    // The texture's coordinates start at the board's corner: the first circle is at (−x0, −y0).
    m.texture.kind = Texture::Kind::kCircles;
    m.texture.origin = Eigen::Vector2d(-x0, -y0);
    m.texture.size = Eigen::Vector2d((b.columns - 1) * b.square, (b.rows - 1) * b.square);
    m.texture.radius_mm = 0.5 * p.Number("circle_diameter") * b.square;
  } else {
    m.texture.kind = Texture::Kind::kChecker;
    m.texture.origin = Eigen::Vector2d(margin, margin);
    m.texture.size = Eigen::Vector2d((b.columns + 1) * b.square, (b.rows + 1) * b.square);
  }
  return Board("board", camera_from_board, x0, y0, board_w, board_h, m);
}

// A wall facing the camera at `depth` (mm), wide enough to fill any field of view.
Primitive Wall(double albedo, double depth) {
  Material m;
  m.albedo = Eigen::Vector3d::Constant(albedo);
  Eigen::Isometry3d camera_from_wall = Eigen::Isometry3d::Identity();
  camera_from_wall.translation() = Eigen::Vector3d(0, 0, depth);
  return Primitive::Rectangle("wall", camera_from_wall, 20 * depth, 20 * depth, m);
}

BoardLayout ReadBoardLayout(const ParameterValues& p) {
  const auto [columns_f, rows_f] = p.Pair("board");
  BoardLayout b;
  b.columns = static_cast<int>(columns_f);
  b.rows = static_cast<int>(rows_f);
  b.square = p.Number("square");
  const std::string pattern = p.Text("pattern");
  if (pattern != "chessboard" && pattern != "circles") throw Error("scene calib_chessboard: --pattern must be chessboard or circles");
  b.circles = pattern == "circles";
  if (b.columns < 2 || b.rows < 2 || b.columns != columns_f || b.rows != rows_f) {
    throw Error("scene calib_chessboard: --board must be the inner corner (or circle) count as COLSxROWS, e.g. 9x6");
  }
  if (!(b.square > 0)) throw Error("scene calib_chessboard: --square must be positive");
  b.margin = p.Number("margin");
  if (!(b.margin >= 0 && b.margin <= 5)) throw Error("scene calib_chessboard: --margin must be 0…5 squares");
  if (!(p.Number("background") >= 0 && p.Number("background") <= 1)) throw Error("scene calib_chessboard: --background must be 0…1");
  return b;
}

SimulationCase BuildChessboard(const Sensor& sensor, const ParameterValues& p) {
  const BoardLayout b = ReadBoardLayout(p);
  const int poses = p.Integer("poses");
  if (poses < 1 || poses > 100) throw Error("scene calib_chessboard: --poses must be 1…100");
  const double tilt = p.Number("tilt") * kRadPerDeg, distance = p.Number("distance");
  const bool laser = p.Flag("laser");
  Random random(static_cast<uint64_t>(p.Integer("pose_seed")), 91);

  SimulationCase result;
  json poses_truth = json::array();
  for (int k = 0; k < poses; ++k) {
    const Eigen::Isometry3d camera_from_board = PlaceBoard(sensor, b, tilt, distance, laser, random);
    SimView view;
    char name[32];
    std::snprintf(name, sizeof name, "board_%02d", k);
    view.name = name;
    view.laser_on = laser;
    view.laser_off_image = laser && p.Flag("laser_off");
    view.scene.frame = Scene::Frame::kCamera;
    ApplyLighting(p, &view.scene);
    view.scene.primitives.push_back(BoardPrimitive(p, b, camera_from_board));
    if (p.Number("background") > 0) view.scene.primitives.push_back(Wall(p.Number("background"), 3 * distance));
    view.truth["camera_from_board"] = JsonPose(camera_from_board);
    poses_truth.push_back({{"name", view.name}, {"camera_from_board", JsonPose(camera_from_board)}});
    result.views.push_back(view);
  }
  result.truth = LaserTruth(sensor);
  result.truth["board_inner_corners"] = {b.columns, b.rows};
  result.truth["square_mm"] = b.square;
  result.truth["poses"] = poses_truth;
  result.truth["board_frame"] = "origin at the first inner corner, X along the columns, Y along the rows, Z away from the camera";
  return result;
}

}  // namespace

std::vector<BuiltinScene> CalibrationScenes() {
  return {
      {"calib_rectangle", "a dark rectangle of known size on a white plane, in laser-on/laser-off pairs at several poses",
       WithLighting({{"rectangle", "30x20", "rectangle size WxH (mm)"},
        {"board", "110x90", "size of the white plane around it (mm)"},
        {"poses", "8", "number of poses (pairs of images)"},
        {"tilt", "40", "tilt of every pose from fronto-parallel, about a random axis (deg)"},
        {"distance", "220", "distance of the target centre along laser Z (mm)"},
        {"jitter", "10", "random shift of the target centre (mm)"},
        {"albedo", "0.85", "reflectance of the white plane"},
        {"rectangle_albedo", "0.04", "reflectance of the rectangle"},
        {"pose_seed", "1", "seed of the random poses"}}, "0.3"),
       BuildRectangle},
      {"calib_chessboard", "a chessboard at random poses, optionally with the laser stripes on it",
       WithLighting({{"board", "9x6", "inner corners COLSxROWS"},
        {"square", "4", "square size (mm)"},
        {"poses", "12", "number of views"},
        {"tilt", "40", "largest tilt from fronto-parallel (deg)"},
        {"distance", "220", "typical board distance (mm)"},
        {"albedo", "0.85", "reflectance of the white squares"},
        {"black_albedo", "0.04", "reflectance of the black squares or circles (printed boards: 0.05…0.15)"},
        {"margin", "1", "white border around the squares (or circles), in squares; 0: the squares run to the board's edge"},
        {"background", "0", "reflectance of a wall behind the board (0: none)"},
        {"pattern", "chessboard", "chessboard, or circles: a symmetric grid of dark circles, COLSxROWS of them at --square pitch"},
        {"circle_diameter", "0.5", "circles: the circles' diameter as a share of the pitch"},
        {"laser", "off", "show the laser stripes on the board"},
        {"laser_off", "off", "with --laser on, also render laser-off images"},
        {"pose_seed", "1", "seed of the random poses"}}, "0.35"),
       BuildChessboard},
  };
}

}  // namespace monosl::sim
