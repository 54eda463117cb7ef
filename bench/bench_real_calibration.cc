// Calibration on public real photographs, read from where they were fetched
// (they are not part of this repository):
//   build/bench/bench_real_calibration --circles-set DIR --chessboard-set DIR
// --circles-set: zhaocongyang/structured_LineLight_calib (calib_picture/ and
//   light_picture/: 12 poses of a 7×7 circle grid of 37.5 mm pitch, laser off
//   and with a red line laser on; 1920×1080 JPEG). Its Parameters.xml holds
//   that project's own camera and plane, the reference here.
// --chessboard-set: hjamal3/Light-Stripe-Calibration (images/: 6 views of a
//   chessboard of 40 mm squares crossed by a green line laser, no laser-off
//   images, 640×480). Its calibrate.py holds the camera; there is no
//   published plane, so the fit's residual and its stability are reported.
#include <opencv2/core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "monosl/calib/intrinsics.h"
#include "monosl/calib/laser_calibration.h"
#include "monosl/core/geometry.h"
#include "monosl/core/image_file.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"

using namespace monosl;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> Sorted(const std::string& folder, const std::string& prefix) {
  std::vector<std::pair<int, std::string>> found;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || entry.path().extension() != ".jpg") continue;
    found.push_back({std::stoi(name.substr(prefix.size())), entry.path().string()});
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

// RMS distance (mm) of a view's stripe points on its target plane from a laser plane.
double ViewResidual(const PinholeCamera& camera, const calib::TargetView& view, const Plane& plane) {
  const Plane target = Plane::ThroughPoint(view.camera_from_target.linear().col(2), view.camera_from_target.translation());
  double sum2 = 0;
  int n = 0;
  for (const auto& line : view.lines) {
    for (const Eigen::Vector2d& pixel : line.pixels) {
      const auto q = PixelOnPlane(camera, pixel, target);
      if (!q) continue;
      sum2 += std::pow(plane.SignedDistance(*q), 2);
      ++n;
    }
  }
  return n ? std::sqrt(sum2 / n) : NAN;
}

struct Stability {
  double worst_turn_deg = 0, worst_shift_mm = 0;
  std::vector<double> left_out_rms_mm;
};

// Leaves each used view out in turn: how far the plane turns and moves, and
// how far the left-out view's points lie from the plane fitted without it.
template <typename Calibrate>
Stability LeaveOneOut(const PinholeCamera& camera, const calib::LaserCalibrationResult& all, size_t views, const Calibrate& calibrate) {
  Stability s;
  const Plane reference = all.sensor.laser_planes()[0];
  const Eigen::Vector3d centre = reference.Project(Eigen::Vector3d(0, 0, 400));
  for (size_t k = 0; k < views; ++k) {
    if (!all.views[k].used) continue;
    try {
      const calib::LaserCalibrationResult r = calibrate(k);
      const Plane plane = r.sensor.laser_planes()[0];
      s.worst_turn_deg = std::max(s.worst_turn_deg, AngleBetweenAxes(plane.normal, reference.normal) * kDegPerRad);
      s.worst_shift_mm = std::max(s.worst_shift_mm, std::abs(plane.SignedDistance(centre)));
      s.left_out_rms_mm.push_back(ViewResidual(camera, all.views[k], plane));
    } catch (const std::exception& e) {
      std::printf("    without view %zu: %s\n", k, e.what());
    }
  }
  return s;
}

void PrintPlane(const char* what, const calib::LaserCalibrationResult& r) {
  int used = 0;
  for (const auto& v : r.views) used += v.used;
  const Plane& p = r.sensor.laser_planes()[0];
  std::printf("  %s: %d of %zu views, plane %.5f·x %+.5f·y %+.5f·z %+.3f = 0, RMS %.3f mm / %.3f px\n", what, used, r.views.size(),
              p.normal.x(), p.normal.y(), p.normal.z(), p.offset, r.planes[0].rms_mm, r.planes[0].rms_px);
  for (const auto& v : r.views) {
    if (!v.used) std::printf("    %s not used: %s\n", v.name.c_str(), v.reason.c_str());
  }
}

void PrintStability(const Stability& s) {
  std::printf("    leave one view out: plane turns by at most %.3f°, moves by at most %.3f mm (at 400 mm); the left-out view lies "
              "%.3f mm RMS from the plane (median; worst %.3f mm)\n",
              s.worst_turn_deg, s.worst_shift_mm, Median(s.left_out_rms_mm),
              s.left_out_rms_mm.empty() ? NAN : *std::max_element(s.left_out_rms_mm.begin(), s.left_out_rms_mm.end()));
}

void CircleSet(const std::string& folder) {
  std::printf("\n== zhaocongyang/structured_LineLight_calib: 7×7 circle grid, 37.5 mm pitch, red line laser (%s)\n", folder.c_str());
  const std::vector<std::string> off_paths = Sorted(folder + "/calib_picture", "calib");
  const std::vector<std::string> on_paths = Sorted(folder + "/light_picture", "light");
  std::vector<cv::Mat> off, on;
  for (const auto& p : off_paths) off.push_back(ReadImage(p));
  for (const auto& p : on_paths) on.push_back(ReadImage(p));
  calib::IntrinsicsOptions intrinsics;
  intrinsics.target = calib::CalibrationTarget::Circles({7, 7}, 37.5);
  intrinsics.target.extent_mm = 37.5;  // the plate's white face ends a pitch beyond the outer circles, at its black frame
  const calib::IntrinsicsResult camera = calib::CalibrateIntrinsics(off, off_paths, intrinsics);
  // Parameters.xml of that project.
  const double fx = 1144.4393086789801, fy = 1142.4883309976474, cx = 916.05937324175795, cy = 522.04970408082136;
  auto share = [](double a, double b) { return 100.0 * (a - b) / b; };
  std::printf("  intrinsics (laser-off views): fx %.2f (%+.3f %%) fy %.2f (%+.3f %%) cx %.2f (%+.3f %%) cy %.2f (%+.3f %%), RMS %.3f px\n",
              camera.camera.fx(), share(camera.camera.fx(), fx), camera.camera.fy(), share(camera.camera.fy(), fy), camera.camera.cx(),
              share(camera.camera.cx(), cx), camera.camera.cy(), share(camera.camera.cy(), cy), camera.rms_px);
  std::printf("    target: within 0.2 %% of the published values\n");
  // Its plane: −0.13052·x − 6.39595·y + z + 304.919 = 0 (camera frame, mm).
  const Eigen::Vector3d published(-0.13051671468331907, -6.3959525011364002, 1.0);
  const double published_offset = 304.91858062622839;
  calib::LaserCalibrationOptions options;
  options.lines = 1;
  for (bool with_off : {true, false}) {
    auto run = [&](std::optional<size_t> without) {
      std::vector<cv::Mat> images, backgrounds;
      std::vector<std::string> names;
      for (size_t k = 0; k < on.size(); ++k) {
        if (without && *without == k) continue;
        images.push_back(on[k]);
        if (with_off) backgrounds.push_back(off[k]);
        names.push_back(fs::path(on_paths[k]).filename().string());
      }
      return calib::CalibrateLaserWithTarget(camera.camera, images, backgrounds, names, intrinsics.target, options);
    };
    const calib::LaserCalibrationResult r = run(std::nullopt);
    PrintPlane(with_off ? "laser plane with the laser-off views" : "laser plane from the laser-on views alone", r);
    const Plane& p = r.sensor.laser_planes()[0];
    const double turn = AngleBetweenAxes(p.normal, published.normalized()) * kDegPerRad;
    // The published plane's distance from the camera centre, against ours.
    std::printf("    against the published plane: normals %.3f° apart (target 1°); distance from the camera %.2f mm, published %.2f mm\n",
                turn, std::abs(p.offset), published_offset / published.norm());
    PrintStability(LeaveOneOut(camera.camera, r, on.size(), [&](size_t k) { return run(k); }));
  }
}

void ChessboardSet(const std::string& folder) {
  std::printf("\n== hjamal3/Light-Stripe-Calibration: chessboard of 40 mm squares, green line laser, no laser-off images (%s)\n",
              folder.c_str());
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(folder + "/images"))
    if (entry.path().extension() == ".jpg") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  std::vector<cv::Mat> images;
  for (const auto& p : paths) images.push_back(ReadImage(p));
  // calibrate.py's camera.
  Eigen::Matrix3d k;
  k << 514.41205, 0, 329.83671, 0, 685.92876, 237.71471, 0, 0, 1;
  const PinholeCamera camera(images[0].cols, images[0].rows, k, {-0.350373, 0.158447, 0.000735, -0.000231, 0.0});
  calib::LaserCalibrationOptions options;
  options.lines = 1;
  for (const calib::BoardSize board : {calib::BoardSize{6, 8}, calib::BoardSize{8, 6}}) {
    const calib::CalibrationTarget target = calib::CalibrationTarget::Chessboard(board, 40.0);
    auto run = [&](std::optional<size_t> without) {
      std::vector<cv::Mat> use;
      std::vector<std::string> names;
      for (size_t i = 0; i < images.size(); ++i) {
        if (without && *without == i) continue;
        use.push_back(images[i]);
        names.push_back(fs::path(paths[i]).filename().string());
      }
      return calib::CalibrateLaserWithTarget(camera, use, {}, names, target, options);
    };
    try {
      const calib::LaserCalibrationResult r = run(std::nullopt);
      std::printf("  %s:\n", target.Describe().c_str());
      PrintPlane("laser plane", r);
      PrintStability(LeaveOneOut(camera, r, images.size(), [&](size_t i) { return run(i); }));
      return;
    } catch (const std::exception& e) {
      std::printf("  %s: %s\n", target.Describe().c_str(), e.what());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string circles, chessboard;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--circles-set") circles = argv[i + 1];
    else if (k == "--chessboard-set") chessboard = argv[i + 1];
  }
  if (circles.empty() && chessboard.empty()) {
    std::fprintf(stderr, "usage: bench_real_calibration --circles-set DIR --chessboard-set DIR (the fetched repositories)\n");
    return 2;
  }
  try {
    if (!circles.empty()) CircleSet(circles);
    if (!chessboard.empty()) ChessboardSet(chessboard);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_real_calibration: %s\n", e.what());
    return 2;
  }
  return 0;
}
