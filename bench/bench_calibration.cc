// Camera–laser calibration accuracy after the thesis's simulation study
// (Fig. 2-6 … 2-9): image points with 0.5 px Gaussian noise, error against
// the target tilt (10°–80°, 8 poses) and against the number of poses (3–12,
// 60° tilt), 50 trials each — on the simulator's rectangle scenes, whose
// exact edge and stripe points are taken and perturbed. Then the full
// pipeline on rendered images, and an end-to-end check: a camera and laser
// calibrated from rendered images measure as the true sensor does. Then the
// board search at 1280×960: each view's time, with and without a white
// margin, on a mid-grey wall, against each detector alone; the corners'
// error against the truth; a 14-view calibration from borderless boards.
//   build/bench/bench_calibration [trials=50]
//   build/bench/bench_calibration boards [--classic]   the board search alone (--classic: also time the
//                                                       classic detector on the borderless boards, 15–50 s a view)
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <random>
#include <string>

#include "monosl/calib/chessboard.h"
#include "monosl/calib/intrinsics.h"
#include "monosl/calib/laser_calibration.h"
#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/grey_image.h"
#include "monosl/core/statistics.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/units.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/stripe_truth.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"

using namespace monosl;

namespace {

struct Errors {
  double normal_deg = 0, position_mm = 0, rotation_deg = 0, translation_mm = 0;
};

Errors Compare(const Sensor& truth, const Sensor& estimate) {
  Errors e;
  for (int i = 0; i < truth.plane_count(); ++i) {
    e.normal_deg = std::max(e.normal_deg, AngleBetweenAxes(truth.laser_planes()[i].normal, estimate.laser_planes()[i].normal) * kDegPerRad);
    const Eigen::Vector3d p = truth.camera_from_laser() * Eigen::Vector3d(0, 220 * std::tan(truth.plane_angles_rad()[i]), 220);
    e.position_mm = std::max(e.position_mm, std::abs(estimate.laser_planes()[i].SignedDistance(p)));
  }
  e.rotation_deg = Eigen::AngleAxisd(truth.camera_from_laser().linear().transpose() * estimate.camera_from_laser().linear()).angle() * kDegPerRad;
  e.translation_mm = (truth.camera_from_laser().translation() - estimate.camera_from_laser().translation()).norm();
  return e;
}

Eigen::Isometry3d PoseOf(const nlohmann::json& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m[r][c];
  return t;
}

// One trial of the thesis's study: exact points from the scene geometry, 0.5 px noise, calibrate.
Errors GeometricTrial(const Sensor& sensor, int poses, double tilt, uint64_t seed) {
  const sim::SimulationCase scene = sim::BuildBuiltinScene(
      "calib_rectangle", sensor, {{"poses", std::to_string(poses)}, {"tilt", std::to_string(tilt)}, {"pose_seed", std::to_string(seed)}});
  std::mt19937_64 random(seed * 7919);
  std::normal_distribution<double> noise(0.0, 0.5);
  const double w = 30, h = 20;
  const std::array<Eigen::Vector3d, 4> corners{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(w, 0, 0), Eigen::Vector3d(w, h, 0), Eigen::Vector3d(0, h, 0)};
  const PinholeCamera& camera = sensor.camera();
  std::vector<calib::TargetView> views;
  for (const sim::SimView& view : scene.views) {
    const Eigen::Isometry3d camera_from_target = PoseOf(view.truth["camera_from_target"]);
    calib::RectangleDetection d;
    d.found = true;
    d.contrast = 1;
    for (int k = 0; k < 4; ++k) {
      d.vertices[k] = camera.Project(camera_from_target * corners[k]) + Eigen::Vector2d(noise(random), noise(random));
      for (double s = 0.12; s <= 0.88; s += 0.002) {
        const Eigen::Vector3d q = corners[k] + s * (corners[(k + 1) % 4] - corners[k]);
        d.edges[k].push_back(camera.Project(camera_from_target * q) + Eigen::Vector2d(noise(random), noise(random)));
      }
    }
    const calib::RectanglePose pose = calib::EstimateRectanglePose(d, camera, w, h);
    calib::TargetView v;
    v.name = view.name;
    v.used = pose.ok;
    v.camera_from_target = pose.camera_from_target;
    const Eigen::Isometry3d target_from_camera = pose.camera_from_target.inverse();
    for (int k = 0; k < 4; ++k) {
      // The side's ends in the estimated target frame, nearest the true corners.
      auto nearest = [&](const Eigen::Vector3d& c) {
        const Eigen::Vector3d q = target_from_camera * (camera_from_target * c);
        int best = 0;
        for (int j = 1; j < 4; ++j) if ((corners[j] - q).norm() < (corners[best] - q).norm()) best = j;
        return corners[best];
      };
      v.edge_sides.push_back({nearest(corners[k]), nearest(corners[(k + 1) % 4])});
      v.edge_points.push_back(d.edges[k]);
    }
    for (const sim::TruthPiece& piece : sim::TraceStripes(sensor, view.scene, 1.0)) {
      calib::LineGroup line;
      for (const sim::TruthPoint& p : piece.points) line.pixels.push_back(p.pixel + Eigen::Vector2d(noise(random), noise(random)));
      line.across = piece.plane;  // pieces of one plane share it; merged below
      bool merged = false;
      for (calib::LineGroup& g : v.lines) {
        if (g.across == line.across) {
          g.pixels.insert(g.pixels.end(), line.pixels.begin(), line.pixels.end());
          merged = true;
        }
      }
      if (!merged) v.lines.push_back(line);
    }
    std::sort(v.lines.begin(), v.lines.end(), [](const calib::LineGroup& a, const calib::LineGroup& b) { return a.across < b.across; });
    views.push_back(v);
  }
  calib::LaserCalibrationOptions options;
  options.working_range = WorkingRange{172, 268};
  options.min_poses = 3;
  options.min_tilt_spread_deg = 0;
  options.lines = sensor.plane_count();
  return Compare(sensor, calib::CalibrateLaserFromViews(camera, views, options).sensor);
}

void PrintRow(const char* label, const std::vector<Errors>& trials, int refused = 0) {
  Errors mean, worst;
  for (const Errors& e : trials) {
    mean.normal_deg += e.normal_deg / trials.size();
    mean.position_mm += e.position_mm / trials.size();
    mean.rotation_deg += e.rotation_deg / trials.size();
    mean.translation_mm += e.translation_mm / trials.size();
    worst.normal_deg = std::max(worst.normal_deg, e.normal_deg);
    worst.position_mm = std::max(worst.position_mm, e.position_mm);
    worst.rotation_deg = std::max(worst.rotation_deg, e.rotation_deg);
    worst.translation_mm = std::max(worst.translation_mm, e.translation_mm);
  }
  std::printf("%-12s | %8.4f° %8.4f° | %8.4f %8.4f mm | %8.4f° %8.4f° | %7.4f %7.4f mm", label, mean.normal_deg, worst.normal_deg,
              mean.position_mm, worst.position_mm, mean.rotation_deg, worst.rotation_deg, mean.translation_mm, worst.translation_mm);
  if (refused > 0) std::printf("  (%d trials refused: too few poses show every line)", refused);
  std::printf("\n");
  std::fflush(stdout);
}

cv::Mat Render(const Sensor& sensor, const sim::Scene& scene, const sim::RenderOptions& o, uint64_t seed, cv::Mat* off = nullptr) {
  cv::setNumThreads(2);
  const sim::RenderedFrame f = sim::Renderer(sensor, scene, o).Render(seed, off != nullptr);
  if (off) *off = f.laser_off;
  return f.image;
}


double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// CPU time of this thread (s): on a machine shared with other work, what a search costs.
double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

Eigen::Isometry3d PoseFromJson(const nlohmann::json& rows) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) t(r, c) = rows[r][c].get<double>();
  return t;
}

// RMS and largest distance of found corners from the truth (px). The
// detectors may start from the opposite corner of the board: either order.
std::pair<double, double> CornerErrors(const std::vector<cv::Point2f>& found, const std::vector<Eigen::Vector2d>& truth) {
  const size_t n = found.size();
  const bool reversed = (Eigen::Vector2d(found[0].x, found[0].y) - truth[n - 1]).norm() < (Eigen::Vector2d(found[0].x, found[0].y) - truth[0]).norm();
  double sum = 0, worst = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = (Eigen::Vector2d(found[i].x, found[i].y) - truth[reversed ? n - 1 - i : i]).norm();
    sum += d * d;
    worst = std::max(worst, d);
  }
  return {std::sqrt(sum / found.size()), worst};
}

// One way of finding the board: its corners or nothing.
struct Finder {
  const char* name;
  std::function<bool(const cv::Mat& grey, std::vector<cv::Point2f>* corners)> find;
};

void BoardSearchStudy(bool classic_on_borderless) {
  cv::setNumThreads(1);
  const Sensor sensor = BuiltinSensor("slip");  // 1280×960
  const calib::BoardSize board{9, 6};
  const cv::Size pattern(board.columns, board.rows);
  const int sb_flags = cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE;
  // The sector-based detector on a half-size copy, its corners scaled back.
  auto sb_half = [&](const cv::Mat& g, std::vector<cv::Point2f>* c) {
    cv::Mat half;
    cv::pyrDown(g, half);
    if (!cv::findChessboardCornersSB(half, pattern, *c, sb_flags)) return false;
    for (cv::Point2f& p : *c) p = (p + cv::Point2f(0.5f, 0.5f)) * 2.0f - cv::Point2f(0.5f, 0.5f);
    return true;
  };
  const std::vector<Finder> finders = {
      {"monosl DetectChessboard", [&](const cv::Mat& g, std::vector<cv::Point2f>* c) {
         const calib::ChessboardDetection d = calib::DetectChessboard(g, board);
         *c = d.corners;
         return d.found;
       }},
      {"SB at half size, no cornerSubPix", sb_half},
      {"SB, CALIB_CB_ACCURACY, full size", [&](const cv::Mat& g, std::vector<cv::Point2f>* c) {
         return cv::findChessboardCornersSB(g, pattern, *c, sb_flags | cv::CALIB_CB_ACCURACY);
       }},
      {"findChessboardCorners + cornerSubPix", [&](const cv::Mat& g, std::vector<cv::Point2f>* c) {
         if (!cv::findChessboardCorners(g, pattern, *c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) return false;
         calib::RefineCorners(g, board, c);
         return true;
       }},
  };
  sim::RenderOptions render;
  render.camera.supersampling = 3;
  render.laser.on = false;
  std::printf("\nboard search: 14 rendered 1280×960 views of a 9×6 chessboard (30 mm squares, 450–700 mm, tilted up to 50°) on a wall of\n"
              "reflectance 0.45, one thread; SB: findChessboardCornersSB; time per view as elapsed and as CPU time; corner error against the truth (px)\n");
  std::printf("%-10s %-38s | %5s | %-19s | %-19s | %-15s\n", "board", "method", "found", "elapsed median/max", "CPU median/max", "corners RMS/max");
  for (const double margin : {1.0, 0.0}) {
    const sim::SimulationCase boards = sim::BuildBuiltinScene(
        "calib_chessboard", sensor,
        {{"poses", "14"}, {"square", "30"}, {"board", "9x6"}, {"tilt", "50"}, {"distance", "560"}, {"margin", std::to_string(margin)}, {"background", "0.45"}});
    std::vector<cv::Mat> images;
    std::vector<std::string> names;
    std::vector<std::vector<Eigen::Vector2d>> truth;
    for (size_t k = 0; k < boards.views.size(); ++k) {
      images.push_back(Grey8(Render(sensor, boards.views[k].scene, render, 900 + k)));
      names.push_back(boards.views[k].name);
      const Eigen::Isometry3d camera_from_board = PoseFromJson(boards.views[k].truth["camera_from_board"]);
      std::vector<Eigen::Vector2d> t;
      for (const cv::Point3f& p : calib::BoardPoints(board, 30)) t.push_back(sensor.camera().Project(camera_from_board * Eigen::Vector3d(p.x, p.y, p.z)));
      truth.push_back(t);
    }
    cv::setNumThreads(1);
    const char* label = margin > 0 ? "margin" : "no margin";
    for (const Finder& f : finders) {
      const bool classic = std::strstr(f.name, "findChessboardCorners +") != nullptr;
      const size_t views = classic && margin == 0 && !classic_on_borderless ? 0 : images.size();
      if (views == 0) {
        std::printf("%-10s %-38s | (not run: 15–50 s a view; `boards --classic`)\n", label, f.name);
        continue;
      }
      std::vector<double> times, cpu, rms;
      double worst_time = 0, worst_cpu = 0, worst = 0;
      int found = 0;
      for (size_t k = 0; k < views; ++k) {
        std::vector<cv::Point2f> corners;
        const auto start = std::chrono::steady_clock::now();
        const double cpu_start = ThreadSeconds();
        const bool ok = f.find(images[k], &corners);
        cpu.push_back(ThreadSeconds() - cpu_start);
        times.push_back(Seconds(start));
        worst_time = std::max(worst_time, times.back());
        worst_cpu = std::max(worst_cpu, cpu.back());
        if (!ok) continue;
        ++found;
        const auto [r, m] = CornerErrors(corners, truth[k]);
        rms.push_back(r);
        worst = std::max(worst, m);
      }
      double rms_all = 0;
      for (double r : rms) rms_all += r * r;
      rms_all = rms.empty() ? 0 : std::sqrt(rms_all / rms.size());
      std::printf("%-10s %-38s | %2d/%-2zu | %6.2f s / %6.2f s | %6.2f s / %6.2f s | %.3f / %.3f\n", label, f.name, found, views, Median(times),
                  worst_time, Median(cpu), worst_cpu, rms_all, worst);
      std::fflush(stdout);
    }
    calib::IntrinsicsOptions options;
    options.target = calib::CalibrationTarget::Chessboard(board, 30);
    options.fix_k3 = calib::FixK3::kYes;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ThreadSeconds();
    const calib::IntrinsicsResult r = calib::CalibrateIntrinsics(images, names, options);
    const double total = Seconds(start), total_cpu = ThreadSeconds() - cpu_start;
    const PinholeCamera& c = sensor.camera();
    std::printf("%-10s calibrate intrinsics, 14 views: %.1f s in all (CPU %.1f s); fx %+.3f %%, fy %+.3f %%, cx %+.2f px, cy %+.2f px off the truth, RMS %.3f px\n",
                label, total, total_cpu, 100 * (r.camera.fx() / c.fx() - 1), 100 * (r.camera.fy() / c.fy() - 1), r.camera.cx() - c.cx(),
                r.camera.cy() - c.cy(), r.rms_px);
  }
  // Frames without a board: mid-grey noise, and a photograph-like clutter of rectangles.
  cv::Mat noise(960, 1280, CV_8U);
  cv::randn(noise, 115, 25);
  cv::Mat clutter(960, 1280, CV_8U, cv::Scalar(110));
  cv::RNG rng(5);
  for (int i = 0; i < 60; ++i) {
    const cv::Point a(rng.uniform(0, 1280), rng.uniform(0, 960));
    cv::rectangle(clutter, a, a + cv::Point(rng.uniform(20, 200), rng.uniform(20, 200)), cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
  }
  for (const auto& [name, image] : {std::pair<const char*, cv::Mat>{"noise", noise}, {"rectangles", clutter}}) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ThreadSeconds();
    const bool found = calib::DetectChessboard(image, board).found;
    const double cpu = ThreadSeconds() - cpu_start;
    std::printf("no board (%s): DetectChessboard %s in %.2f s (CPU %.2f s)\n", name, found ? "FOUND ONE" : "rejects it", Seconds(start), cpu);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "boards") {
    BoardSearchStudy(argc > 2 && std::string(argv[2]) == "--classic");
    return 0;
  }
  const int trials = argc > 1 ? std::atoi(argv[1]) : 50;
  const Sensor sensor = BuiltinSensor("thesis");
  std::printf("thesis simulation study: %d trials per row, 0.5 px noise on every image point (max over the five planes)\n", trials);
  std::printf("%-12s | %19s | %22s | %19s | %18s\n", "", "plane normal mean/max", "position at 220 mm", "camera_from_laser rot", "… translation");
  for (double tilt = 10; tilt <= 80; tilt += 10) {
    std::vector<Errors> rows;
    for (int t = 0; t < trials; ++t) rows.push_back(GeometricTrial(sensor, 8, tilt, 1 + t));
    char label[32];
    std::snprintf(label, sizeof label, "tilt %.0f°", tilt);
    PrintRow(label, rows);
  }
  for (int poses = 3; poses <= 12; ++poses) {
    std::vector<Errors> rows;
    int refused = 0;
    for (int t = 0; t < trials; ++t) {
      try {
        rows.push_back(GeometricTrial(sensor, poses, 60, 100 + t));
      } catch (const Error&) {
        ++refused;  // the calibration says why; a user would add poses
      }
    }
    char label[32];
    std::snprintf(label, sizeof label, "%d poses", poses);
    PrintRow(label, rows, refused);
  }

  // The full pipeline on rendered pairs (8 poses, tilt 40°).
  sim::RenderOptions render;
  render.camera.supersampling = 3;
  render.camera.speckle_contrast = 0.2;
  std::vector<Errors> rendered;
  for (int t = 0; t < 3; ++t) {
    const sim::SimulationCase scene = sim::BuildBuiltinScene("calib_rectangle", sensor, {{"poses", "8"}, {"tilt", "40"}, {"pose_seed", std::to_string(200 + t)}});
    std::vector<std::pair<cv::Mat, cv::Mat>> pairs;
    std::vector<std::string> names;
    for (size_t k = 0; k < scene.views.size(); ++k) {
      cv::Mat off;
      const cv::Mat on = Render(sensor, scene.views[k].scene, render, 300 + 10 * t + k, &off);
      pairs.push_back({on, off});
      names.push_back(scene.views[k].name);
    }
    calib::LaserCalibrationOptions options;
    options.working_range = WorkingRange{172, 268};
    rendered.push_back(Compare(sensor, calib::CalibrateLaserWithRectangle(sensor.camera(), pairs, names, 30, 20, options).sensor));
  }
  std::printf("\nrendered images, the whole pipeline (8 poses, 40°, speckle 0.2), 3 trials:\n");
  PrintRow("rendered", rendered);

  // End to end: intrinsics from rendered chessboards, the laser from rendered pairs, then measure.
  sim::RenderOptions dark = render;
  dark.laser.on = false;
  const sim::SimulationCase boards = sim::BuildBuiltinScene("calib_chessboard", sensor, {{"poses", "24"}, {"square", "4"}, {"board", "11x8"}, {"tilt", "50"}});
  std::vector<cv::Mat> board_images;
  std::vector<std::string> board_names;
  for (size_t k = 0; k < boards.views.size(); ++k) {
    board_images.push_back(Render(sensor, boards.views[k].scene, dark, 500 + k));
    board_names.push_back(boards.views[k].name);
  }
  calib::IntrinsicsOptions intrinsics;
  intrinsics.target = calib::CalibrationTarget::Chessboard({11, 8}, 4);
  intrinsics.fix_k3 = calib::FixK3::kYes;
  const calib::IntrinsicsResult camera = calib::CalibrateIntrinsics(board_images, board_names, intrinsics);
  const sim::SimulationCase rectangles = sim::BuildBuiltinScene("calib_rectangle", sensor, {{"poses", "8"}, {"tilt", "40"}});
  std::vector<std::pair<cv::Mat, cv::Mat>> pairs;
  std::vector<std::string> names;
  for (size_t k = 0; k < rectangles.views.size(); ++k) {
    cv::Mat off;
    const cv::Mat on = Render(sensor, rectangles.views[k].scene, render, 600 + k, &off);
    pairs.push_back({on, off});
    names.push_back(rectangles.views[k].name);
  }
  calib::LaserCalibrationOptions options;
  options.working_range = WorkingRange{172, 268};
  const Sensor calibrated = calib::CalibrateLaserWithRectangle(camera.camera, pairs, names, 30, 20, options).sensor;
  std::printf("\nend to end: camera from 24 rendered chessboard views (RMS %.3f px; fx %+.2f px, cx %+.2f px, cy %+.2f px off),\n"
              "laser from 8 rendered pairs; the same images measured with the calibrated and the true sensor:\n",
              camera.rms_px, camera.camera.fx() - sensor.camera().fx(), camera.camera.cx() - sensor.camera().cx(),
              camera.camera.cy() - sensor.camera().cy());
  for (const char* position : {"S1", "S2", "S3"}) {
    const sim::SimulationCase s = sim::BuildBuiltinScene("sample_pattern", sensor, {{"position", position}});
    const cv::Mat image = Render(sensor, s.views[0].scene, render, 700);
    cv::setNumThreads(1);
    const auto a = gapflush::GapFlushGauge(sensor, {}).Measure(image), b = gapflush::GapFlushGauge(calibrated, {}).Measure(image);
    std::printf("  sample pattern %s: gap %.4f vs %.4f (%+.1f µm), flush %.4f vs %.4f (%+.1f µm)\n", position, b.gap_mm, a.gap_mm,
                1000 * (b.gap_mm - a.gap_mm), b.flush_mm, a.flush_mm, 1000 * (b.flush_mm - a.flush_mm));
  }
  for (const char* angle : {"0.5", "30.55", "60.05"}) {
    const sim::SimulationCase s = sim::BuildBuiltinScene("plane", sensor, {{"angle", angle}});
    const cv::Mat image = Render(sensor, s.views[0].scene, render, 800);
    auto estimate = [&](const Sensor& with) {
      return surface::EstimatePlane(surface::StripeCloud(with, stripe::StripeExtractor({}, &with).Extract(image)));
    };
    const auto a = estimate(sensor), b = estimate(calibrated);
    std::printf("  plane at %5s°: angle %+.4f°, distance %+.1f µm, range %+.1f µm (calibrated − true sensor)\n", angle,
                b.angle_deg - a.angle_deg, 1000 * (b.distance_mm - a.distance_mm), 1000 * (b.range_mm - a.range_mm));
  }
  BoardSearchStudy(false);
  return 0;
}
