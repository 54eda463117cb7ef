// monosl calibrate intrinsics|laser — the camera, and the laser planes relative to it.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <unistd.h>

#include "cli_util.h"
#include "monosl/core/file_checks.h"
#include "monosl/calib/intrinsics.h"
#include "monosl/calib/laser_calibration.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_file.h"
#include "monosl/io/overlay.h"
#include "monosl/io/stripes_output.h"

namespace monosl::cli {
namespace {

namespace fs = std::filesystem;

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// The target options of both commands: a chessboard, or a circle grid.
struct TargetCli {
  std::string chessboard, circles, asymmetric;
  double square = 0, pitch = 0, circle_diameter = 0, extent = 0;

  void Add(CLI::App* command, const std::string& chessboard_flag, const std::string& chessboard_default) {
    chessboard = chessboard_default;
    command->add_option(chessboard_flag, chessboard, "a chessboard: inner corners COLSxROWS");
    command->add_option("--square", square, "chessboard square size, 0.01…10000 mm");
    command->add_option("--circles", circles, "a symmetric grid of dark circles: COLSxROWS circles");
    command->add_option("--asymmetric-circles", asymmetric, "an asymmetric circle grid (OpenCV's layout): COLSxROWS circles");
    command->add_option("--pitch", pitch, "circle grid: distance between neighbouring circle centres, 0.01…10000 mm");
    command->add_option("--circle-diameter", circle_diameter, "circle grid: circle diameter, less than the pitch (mm; default half the pitch)");
    command->add_option("--target-extent", extent, "how far the target's flat face reaches beyond its outermost corners or circles, 0…100000 mm (default two pitches)");
  }

  calib::CalibrationTarget Target() const {
    const int given = !circles.empty() + !asymmetric.empty();
    if (given > 1) throw Error("give --circles or --asymmetric-circles, not both");
    calib::CalibrationTarget t;
    if (given == 1) {
      if (pitch == 0) throw Error("give the circle grid's pitch with --pitch (mm between circle centres)");
      t = calib::CalibrationTarget::Circles(calib::ParseBoardSize(circles.empty() ? asymmetric : circles), pitch, !asymmetric.empty());
      t.circle_diameter_mm = circle_diameter;
    } else {
      if (chessboard.empty()) throw Error("give the target: --chessboard COLSxROWS --square S, or --circles COLSxROWS --pitch P");
      if (square == 0) throw Error("give the chessboard's square size with --square (mm)");
      t = calib::CalibrationTarget::Chessboard(calib::ParseBoardSize(chessboard), square);
    }
    t.extent_mm = extent;
    t.Check();
    return t;
  }
};

struct IntrinsicsCli {
  std::vector<std::string> images;
  TargetCli target;
  std::string output = "camera.yaml";
  std::string overlay;
  std::string fix_k3 = "auto";
};

void RunIntrinsics(const IntrinsicsCli& o) {
  RequireOutputPath(o.output, o.images, "-o");
  if (!o.overlay.empty()) PrepareOutputFolder(o.overlay, "--overlay");
  calib::IntrinsicsOptions options;
  options.target = o.target.Target();
  options.fix_k3 = calib::FixK3FromString(o.fix_k3);
  std::vector<cv::Mat> images;
  for (const std::string& p : o.images) images.push_back(ReadImage(p));
  if (isatty(STDERR_FILENO)) {
    // A board search takes up to a second or two a view: say how far it has got.
    options.on_view = [](size_t k, size_t n, const calib::ViewReport& v) {
      std::fprintf(stderr, "  view %zu of %zu  %-30s %s in %.2f s\n", k + 1, n, v.name.c_str(),
                   v.used ? ("found (" + v.detector + ")").c_str() : ("not used: " + v.reason).c_str(), v.search_s);
    };
  }
  const calib::IntrinsicsResult r = calib::CalibrateIntrinsics(images, o.images, options);
  calib::SaveIntrinsics(r, options, o.output);
  std::printf("camera: fx %.3f fy %.3f cx %.3f cy %.3f px, RMS %.3f px%s\n", r.camera.fx(), r.camera.fy(), r.camera.cx(),
              r.camera.cy(), r.rms_px, r.k3_fixed ? " (k3 fixed at 0)" : "");
  std::printf("  distortion:");
  for (double d : r.camera.distortion()) std::printf(" %.6g", d);
  std::printf("\n  corners cover %.0f%% of the image; board tilt range %.0f°\n", 100.0 * r.coverage, r.tilt_range_deg);
  for (const calib::ViewReport& v : r.views) {
    if (v.used) std::printf("  %-30s %.3f px  (%s)\n", v.name.c_str(), v.rms_px, v.detector.c_str());
    else std::printf("  %-30s not used: %s\n", v.name.c_str(), v.reason.c_str());
  }
  for (const std::string& w : r.warnings) std::fprintf(stderr, "monosl: warning: %s\n", w.c_str());
  if (!o.overlay.empty()) {
    for (size_t k = 0; k < images.size(); ++k) {
      const calib::TargetDetection d = calib::DetectTarget(images[k], options.target);
      cv::Mat canvas = io::OverlayCanvas(images[k]);
      if (d.found) cv::drawChessboardCorners(canvas, cv::Size(options.target.size.columns, options.target.size.rows), d.points, true);
      WriteImage((fs::path(o.overlay) / (Stem(o.images[k]) + "_corners.png")).string(), canvas);
    }
  }
  std::printf("wrote %s\n", o.output.c_str());
}

struct LaserCli {
  std::string camera;
  std::string rectangle;
  std::vector<std::string> pairs;
  TargetCli target;
  std::vector<std::string> images, backgrounds;
  std::string output = "sensor.yaml";
  std::string overlay;
  std::string working_range;
  std::string direction;
  int lines = 0;
  std::optional<double> line_spacing;
  bool no_refine = false;
};

void WriteReport(const calib::LaserCalibrationResult& r, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::APPEND);
  fs << "report" << "{";
  fs << "tilt_spread_deg" << r.tilt_spread_deg;
  int used = 0;
  for (const auto& v : r.views) used += v.used;
  fs << "poses_used" << used;
  fs << "planes" << "[";
  for (const calib::PlaneReport& p : r.planes) {
    fs << "{" << "plane" << p.plane << "points" << p.points << "rms_mm" << p.rms_mm << "rms_px" << p.rms_px
       << "angle_to_next_deg" << p.angle_to_next_deg << "}";
  }
  fs << "]" << "}";
}

void DrawLaserView(const calib::TargetView& v, const cv::Mat& image, const std::string& path) {
  cv::Mat canvas = io::OverlayCanvas(image);
  const int t = std::max(1, canvas.cols / 1000);
  for (const auto& side : v.edge_points) {
    for (const auto& p : side) cv::circle(canvas, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), t, cv::Scalar(0, 255, 255), -1);
  }
  for (const auto& c : v.corners) cv::drawMarker(canvas, cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y())), cv::Scalar(0, 255, 255), cv::MARKER_CROSS, 8 * t, t);
  for (size_t g = 0; g < v.lines.size(); ++g) {
    const int plane = g < v.line_plane.size() ? v.line_plane[g] : -1;
    const cv::Scalar colour = io::PlaneColour(plane);
    for (const auto& p : v.lines[g].pixels) cv::circle(canvas, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), t, colour, -1);
    const auto& mid = v.lines[g].pixels[v.lines[g].pixels.size() / 2];
    cv::putText(canvas, plane >= 0 ? std::to_string(plane) : "?", cv::Point(static_cast<int>(mid.x()), static_cast<int>(mid.y()) - 8 * t),
                cv::FONT_HERSHEY_SIMPLEX, 0.6 * t, colour, t);
  }
  cv::putText(canvas, v.used ? v.name : v.name + ": " + v.reason, cv::Point(10 * t, 30 * t), cv::FONT_HERSHEY_SIMPLEX, 0.5 * t,
              v.used ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 255), t);
  WriteImage(path, canvas);
}

void RunLaser(const LaserCli& o) {
  std::vector<std::string> inputs = o.images;
  inputs.insert(inputs.end(), o.backgrounds.begin(), o.backgrounds.end());
  inputs.insert(inputs.end(), o.pairs.begin(), o.pairs.end());
  if (!o.camera.empty()) inputs.push_back(o.camera);
  RequireOutputPath(o.output, inputs, "-o");
  if (!o.overlay.empty()) PrepareOutputFolder(o.overlay, "--overlay");
  if (o.camera.empty()) throw Error("give the camera calibration with --camera camera.yaml (monosl calibrate intrinsics writes it)");
  const PinholeCamera camera = LoadCamera(o.camera);
  calib::LaserCalibrationOptions options;
  options.lines = o.lines;
  options.line_spacing_deg = o.line_spacing;
  options.refine = !o.no_refine;
  if (!o.working_range.empty()) {
    const auto r = ParseNumberList(o.working_range, "--working-range", 2);
    options.working_range = WorkingRange{r[0], r[1]};
  }
  if (!o.direction.empty()) options.stripes.direction = StripeDirectionFromString(o.direction);

  calib::LaserCalibrationResult result;
  std::vector<cv::Mat> shown;  // the image each view's overlay is drawn on
  std::vector<std::string> names;
  if (!o.rectangle.empty()) {
    if (!o.target.chessboard.empty() || !o.target.circles.empty() || !o.target.asymmetric.empty()) {
      throw Error("give --rectangle, or a chessboard or circle grid, not both");
    }
    if (o.pairs.empty()) throw Error("give the laser-on/laser-off images as --pair ON OFF, one per target pose");
    if (o.pairs.size() % 2 != 0) {
      throw Error("--pair takes two images, the laser-on and the laser-off view of one pose: " + o.pairs.back() +
                  " has no laser-off image after it");
    }
    std::string text = o.rectangle;
    std::replace(text.begin(), text.end(), 'x', ',');
    const auto size = ParseNumberList(text, "--rectangle (WxH in mm)", 2);
    std::vector<std::pair<cv::Mat, cv::Mat>> pairs;
    for (size_t k = 0; k + 1 < o.pairs.size(); k += 2) {
      pairs.push_back({ReadImage(o.pairs[k]), ReadImage(o.pairs[k + 1])});
      shown.push_back(pairs.back().first);
      names.push_back(o.pairs[k]);
    }
    result = calib::CalibrateLaserWithRectangle(camera, pairs, names, size[0], size[1], options);
  } else if (!o.target.chessboard.empty() || !o.target.circles.empty() || !o.target.asymmetric.empty()) {
    const calib::CalibrationTarget target = o.target.Target();
    if (o.images.empty()) throw Error("give the target's images with the laser stripes on them");
    std::vector<cv::Mat> images, off;
    for (const auto& p : o.images) images.push_back(ReadImage(p));
    for (const auto& p : o.backgrounds) off.push_back(ReadImage(p));
    shown = images;
    names = o.images;
    result = calib::CalibrateLaserWithTarget(camera, images, off, names, target, options);
  } else {
    throw Error("give the target: --rectangle WxH with --pair ON OFF …, --chessboard COLSxROWS --square S, or --circles COLSxROWS --pitch P, with images");
  }
  SaveSensor(result.sensor, o.output);
  WriteReport(result, o.output);
  std::printf("laser: %d plane(s), target tilt spread %.1f°\n", result.sensor.plane_count(), result.tilt_spread_deg);
  for (const calib::PlaneReport& p : result.planes) {
    std::printf("  plane %d: %6d points, RMS %.4f mm / %.3f px", p.plane, p.points, p.rms_mm, p.rms_px);
    if (p.plane + 1 < static_cast<int>(result.planes.size())) std::printf(", %.3f° to the next", p.angle_to_next_deg);
    std::printf("\n");
  }
  for (const calib::TargetView& v : result.views) {
    if (!v.used) std::printf("  %s not used: %s\n", v.name.c_str(), v.reason.c_str());
  }
  for (const std::string& w : result.warnings) std::fprintf(stderr, "monosl: warning: %s\n", w.c_str());
  if (!o.overlay.empty()) {
    for (size_t k = 0; k < result.views.size(); ++k) {
      DrawLaserView(result.views[k], shown[k], (fs::path(o.overlay) / (Stem(names[k]) + "_laser.png")).string());
    }
  }
  std::printf("wrote %s (monosl sensor show %s)\n", o.output.c_str(), o.output.c_str());
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "Calibrate the camera (chessboard or circle grid) and the laser planes (rectangle, chessboard or circle grid)");
  calibrate->require_subcommand(1);

  auto i = std::make_shared<IntrinsicsCli>();
  CLI::App* intrinsics = calibrate->add_subcommand("intrinsics", "Camera intrinsics from views of a chessboard or circle grid (writes camera.yaml, OpenCV's keys)");
  intrinsics->add_option("images", i->images, "images of the target")->required();
  i->target.Add(intrinsics, "--board", "");
  intrinsics->add_option("-o,--output", i->output, "camera file to write")->capture_default_str();
  intrinsics->add_option("--fix-k3", i->fix_k3, "auto (when the corners miss the image corners), yes or no")->capture_default_str();
  intrinsics->add_option("--overlay", i->overlay, "folder for images with the detected corners");
  intrinsics->callback([i] { RunIntrinsics(*i); });

  auto l = std::make_shared<LaserCli>();
  CLI::App* laser = calibrate->add_subcommand("laser", "Laser planes and camera_from_laser from a target seen with the laser (writes sensor.yaml)");
  laser->add_option("--camera", l->camera, "camera.yaml (from monosl calibrate intrinsics, or OpenCV's)");
  laser->add_option("--rectangle", l->rectangle, "a dark rectangle on a light plane, WxH in mm");
  laser->add_option("--pair", l->pairs, "laser-on and laser-off image of one pose (repeat per pose)")->expected(2)->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  l->target.Add(laser, "--chessboard", "");
  laser->add_option("images", l->images, "images of the chessboard or circle grid with the stripes on it");
  laser->add_option("--background", l->backgrounds, "laser-off image per image, repeated in their order (optional)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  laser->add_option("-o,--output", l->output, "sensor file to write")->capture_default_str();
  laser->add_option("--lines", l->lines, "number of laser lines, 1…99 (default: the count most poses show)");
  laser->add_option("--line-spacing", l->line_spacing, "the lines' angular spacing from the laser's datasheet, held fixed, in (0, 45)°");
  laser->add_option("--working-range", l->working_range, "working range along laser Z, min,max (mm), for the sensor file");
  laser->add_option("--direction", l->direction, "stripes run across or down the image (default: detected)");
  laser->add_flag("--no-refine", l->no_refine, "skip the joint refinement (plane fits only)");
  laser->add_option("--overlay", l->overlay, "folder for images with the detections");
  laser->callback([l] { RunLaser(*l); });
}

}  // namespace monosl::cli
