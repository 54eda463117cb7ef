// Height grids of fused scans against the simulator's truth, with both
// smoothing terms: box heights and the height error as a function of the
// distance from a step (next to the raw cloud's), smooth surfaces (a tilted
// plane, a sphere, a cylinder), the edge mask, and the time of 200×200 and
// 1000×1000 grids.
//   build/bench/bench_height_grid [--clouds DIR]
// Every scan is 11 frames of the thesis sensor swept 4 mm apart (speckle
// 0.2), gridded in the frame `monosl surface` uses (x, y along laser X, Y;
// height −Z) at its default 1 mm cell and stiffness 1. DIR keeps the scans'
// clouds and reuses them on the next run (rendering takes most of the time).
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>

#include "monosl/core/sensor_design.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/specimen.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/height_grid.h"
#include "monosl/surface/point_cloud.h"
#include "timing.h"

using namespace monosl;
using surface::GridSmoothing;

namespace {

constexpr double kBase = 225.0;  // mm along laser Z to the base plane
constexpr int kFrames = 11;
constexpr double kSweep = 40.0;  // 4 mm between frames

Eigen::Isometry3d PoseOf(const nlohmann::json& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m[r][c];
  return t;
}

// The fused cloud of a scan in the grid frame (x = laser X, y = laser Y, height = −Z), cached in `cache_dir`.
std::vector<Eigen::Vector3d> Scan(const Sensor& sensor, const sim::SimulationCase& scan, const std::string& name, const std::string& cache_dir) {
  const std::string cache = cache_dir.empty() ? "" : cache_dir + "/" + name + ".xyz";
  std::vector<Eigen::Vector3d> points;
  if (!cache.empty() && std::filesystem::exists(cache)) {
    std::ifstream in(cache, std::ios::binary);
    Eigen::Vector3d p;
    while (in.read(reinterpret_cast<char*>(p.data()), sizeof(double) * 3)) points.push_back(p);
    return points;
  }
  sim::RenderOptions rendering;
  rendering.camera.speckle_contrast = 0.2;
  const stripe::StripeExtractor extractor({}, &sensor);
  for (size_t k = 0; k < scan.views.size(); ++k) {
    cv::setNumThreads(2);
    const cv::Mat image = sim::Renderer(sensor, scan.views[k].scene, rendering).Render(500 + k).image;
    cv::setNumThreads(1);
    std::vector<surface::CloudPoint> cloud;
    surface::AddToCloud(surface::StripeCloud(sensor, extractor.Extract(image)), PoseOf(scan.views[k].truth["world_from_laser"]), &cloud);
    for (const auto& p : cloud) points.emplace_back(p.position.x(), p.position.y(), -p.position.z());
  }
  if (!cache.empty()) {
    std::filesystem::create_directories(cache_dir);
    std::ofstream out(cache, std::ios::binary);
    for (const Eigen::Vector3d& p : points) out.write(reinterpret_cast<const char*>(p.data()), sizeof(double) * 3);
  }
  return points;
}

// A square box's footprint in the grid frame and its height above the base.
struct Box {
  Eigen::Vector2d centre;
  double half = 0, angle = 0, height = 0;
  // Signed distance from the footprint's edge: negative inside.
  double SignedDistance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = Eigen::Rotation2Dd(-angle) * (p - centre);
    const Eigen::Vector2d q(std::abs(d.x()) - half, std::abs(d.y()) - half);
    const double outside = Eigen::Vector2d(std::max(q.x(), 0.0), std::max(q.y(), 0.0)).norm();
    return outside > 0 ? outside : std::max(q.x(), q.y());
  }
};

// The boxes of a `boxes` scene, specimen (u, v) → grid (x, y) = (u, −v): spins turn the other way.
std::vector<Box> BoxesOf(const sim::SimulationCase& scan) {
  std::vector<Box> boxes;
  for (const auto& b : scan.truth["boxes"]) {
    boxes.push_back({Eigen::Vector2d(b["centre_mm"][0].get<double>(), -b["centre_mm"][1].get<double>()), 0.5 * b["side_mm"].get<double>(),
                     -b["spin_deg"].get<double>() * kRadPerDeg, b["height_mm"].get<double>()});
  }
  return boxes;
}

// Truth at (x, y): the height and the distance from the nearest box edge (signed: negative inside a box).
struct Truth {
  double height;
  double distance;
  int box;  // the box it lies in, −1 on the base
};
Truth TruthAt(const std::vector<Box>& boxes, const Eigen::Vector2d& p) {
  Truth t{-kBase, 1e9, -1};
  for (size_t k = 0; k < boxes.size(); ++k) {
    const double d = boxes[k].SignedDistance(p);
    if (std::abs(d) < std::abs(t.distance)) t.distance = d;
    if (d < 0) {
      t.height = -kBase + boxes[k].height;
      t.box = static_cast<int>(k);
    }
  }
  return t;
}

// The upper middle value for an even count (the figures in docs/benchmarks.md were made so).
double MedianOf(std::vector<double> v) { return Percentile(std::move(v), 0.5); }

surface::HeightGrid Grid(const std::vector<Eigen::Vector3d>& points, GridSmoothing smoothing, double* ms = nullptr) {
  surface::HeightGridOptions options;
  options.smoothing = smoothing;
  const auto start = std::chrono::steady_clock::now();
  surface::HeightGrid grid = surface::FitHeightGrid(points, options);
  if (ms) *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return grid;
}

template <typename F>
void ForEachSupportedNode(const surface::HeightGrid& g, F f) {
  for (int j = 0; j < g.rows(); ++j)
    for (int i = 0; i < g.cols(); ++i)
      if (g.support.at<uint8_t>(j, i)) f(Eigen::Vector2d(g.x0 + i * g.cell, g.y0 + j * g.cell), g.heights.at<float>(j, i), i, j);
}

// Box heights: the median inside, `inset` mm or more from the edge, less the median of the base in a ring
// `ring_from`…`ring_to` mm outside (at least `ring_from` from every box), for the cloud and each grid.
double BoxHeights(const std::vector<Box>& boxes, const std::vector<Eigen::Vector3d>& cloud, const surface::HeightGrid* grids[2],
                  double inset, double ring_from, double ring_to, bool print) {
  if (print) std::printf("  %-26s | %9s | %9s %9s\n", "box (height, side, spin)", "cloud", "quadratic", "robust");
  double worst[3] = {0, 0, 0};
  for (size_t k = 0; k < boxes.size(); ++k) {
    const Box& b = boxes[k];
    auto inside = [&](const Eigen::Vector2d& p) { return b.SignedDistance(p) <= -inset; };
    auto ring = [&](const Eigen::Vector2d& p) {
      const Truth t = TruthAt(boxes, p);
      const double d = b.SignedDistance(p);
      return t.box < 0 && d >= ring_from && d <= ring_to && t.distance >= ring_from;
    };
    double error[3];
    std::vector<double> top, base;
    for (const Eigen::Vector3d& p : cloud) {
      if (inside(p.head<2>())) top.push_back(p.z());
      if (ring(p.head<2>())) base.push_back(p.z());
    }
    error[0] = top.empty() || base.empty() ? NAN : MedianOf(top) - MedianOf(base) - b.height;
    for (int g = 0; g < 2; ++g) {
      top.clear();
      base.clear();
      ForEachSupportedNode(*grids[g], [&](const Eigen::Vector2d& p, double h, int, int) {
        if (inside(p)) top.push_back(h);
        if (ring(p)) base.push_back(h);
      });
      error[1 + g] = top.empty() || base.empty() ? NAN : MedianOf(top) - MedianOf(base) - b.height;
    }
    // A box too small for the inset has no points or nodes to measure: left out of the largest error.
    for (int m = 0; m < 3; ++m) worst[m] = std::isnan(error[m]) ? worst[m] : std::max(worst[m], std::abs(error[m]));
    char label[64], cells[3][16];
    std::snprintf(label, sizeof label, "%5.1f mm, %4.1f mm, %4.1f°", b.height, 2 * b.half, -b.angle * kDegPerRad);
    for (int m = 0; m < 3; ++m) {
      if (std::isnan(error[m])) std::snprintf(cells[m], sizeof cells[m], "%8s", "none");
      else std::snprintf(cells[m], sizeof cells[m], "%+8.4f", error[m]);
    }
    if (print) std::printf("  %-26s | %s  | %s  %s\n", label, cells[0], cells[1], cells[2]);
  }
  if (print) std::printf("  %-26s | %8.4f  | %8.4f  %8.4f  mm (boxes with points or nodes inside)\n", "largest |error|", worst[0], worst[1], worst[2]);
  return std::max(worst[1], worst[2]);
}

// The height error against the truth by distance from the nearest edge (cells), for the cloud's points and both grids' nodes.
void ErrorByDistance(const std::vector<Box>& boxes, const std::vector<Eigen::Vector3d>& cloud, const surface::HeightGrid* grids[2]) {
  const double bins[] = {0, 0.5, 1, 1.5, 2, 2.5, 3, 4, 6, 1e9};
  constexpr int kBins = 9;
  std::vector<double> errors[3][kBins];
  auto bin_of = [&](double distance) {
    int k = 0;
    while (k + 1 < kBins && std::abs(distance) >= bins[k + 1]) ++k;
    return k;
  };
  for (const Eigen::Vector3d& p : cloud) {
    const Truth t = TruthAt(boxes, p.head<2>());
    errors[0][bin_of(t.distance / grids[0]->cell)].push_back(p.z() - t.height);
  }
  for (int g = 0; g < 2; ++g) {
    ForEachSupportedNode(*grids[g], [&](const Eigen::Vector2d& p, double h, int, int) {
      const Truth t = TruthAt(boxes, p);
      errors[1 + g][bin_of(t.distance / grids[g]->cell)].push_back(h - t.height);
    });
  }
  std::printf("  %-11s | %-23s | %-23s | %-23s\n", "from edge", "cloud: median  p95 |e|", "quadratic: median  p95", "robust: median  p95");
  for (int k = 0; k < kBins; ++k) {
    char range[32];
    if (k + 1 < kBins) std::snprintf(range, sizeof range, "%.1f–%.1f", bins[k], bins[k + 1]);
    else std::snprintf(range, sizeof range, "≥ %.0f", bins[k]);
    std::printf("  %-11s", range);
    for (int m = 0; m < 3; ++m) {
      std::vector<double> magnitude;
      for (double e : errors[m][k]) magnitude.push_back(std::abs(e));
      std::printf(" | %+8.4f  %7.4f mm", MedianOf(errors[m][k]), Percentile(magnitude, 0.95));
    }
    std::printf("   (%zu nodes)\n", errors[1][k].size());
  }
}

// The edge mask against the truth: the share of supported nodes within a cell of an edge that it marks, and of those 2 cells or more away.
void EdgeMask(const std::vector<Box>& boxes, const surface::HeightGrid* grids[2]) {
  for (int g = 0; g < 2; ++g) {
    int near = 0, near_marked = 0, far = 0, far_marked = 0;
    ForEachSupportedNode(*grids[g], [&](const Eigen::Vector2d& p, double, int i, int j) {
      const double d = std::abs(TruthAt(boxes, p).distance) / grids[g]->cell;
      const bool marked = grids[g]->edges.at<uint8_t>(j, i) != 0;
      if (d < 1) {
        ++near;
        near_marked += marked;
      } else if (d >= 2) {
        ++far;
        far_marked += marked;
      }
    });
    std::printf("  %-9s edge mask: %5.1f %% of the nodes within 1 cell of an edge, %4.1f %% of those 2 cells or more away (noise σ %.4f mm, %d solves)\n",
                ToString(grids[g]->smoothing), 100.0 * near_marked / std::max(1, near), 100.0 * far_marked / std::max(1, far),
                grids[g]->noise_mm, grids[g]->solves);
  }
}

void SteppedSpecimen(const Sensor& sensor, const std::string& title, const std::map<std::string, std::string>& parameters,
                     const std::string& name, const std::string& cache, bool judge_protocol) {
  std::map<std::string, std::string> p = parameters;
  p["frames"] = std::to_string(kFrames);
  p["sweep"] = std::to_string(kSweep);
  p["distance"] = std::to_string(kBase);
  const sim::SimulationCase scan = sim::BuildBuiltinScene("boxes", sensor, p);
  const std::vector<Eigen::Vector3d> cloud = Scan(sensor, scan, name, cache);
  const std::vector<Box> boxes = BoxesOf(scan);
  double ms[2];
  const surface::HeightGrid quadratic = Grid(cloud, GridSmoothing::kQuadratic, &ms[0]), robust = Grid(cloud, GridSmoothing::kRobust, &ms[1]);
  const surface::HeightGrid* grids[2] = {&quadratic, &robust};
  std::printf("%s: %zu points, %d×%d nodes; quadratic %.0f ms, robust %.0f ms\n", title.c_str(), cloud.size(), quadratic.cols(),
              quadratic.rows(), ms[0], ms[1]);
  if (judge_protocol) {
    std::printf(" box heights, inside inset 2.5 mm less a ring 3–7 mm outside:\n");
    BoxHeights(boxes, cloud, grids, 2.5, 3.0, 7.0, true);
  }
  std::printf(" box heights, 2 cells or more inside less a ring 2–6 cells outside:\n");
  BoxHeights(boxes, cloud, grids, 2.0, 2.0, 6.0, true);
  std::printf(" height error (measured − true) by distance from the nearest edge, in cells:\n");
  ErrorByDistance(boxes, cloud, grids);
  EdgeMask(boxes, grids);
  std::printf("\n");
}

// A scan of a smooth scene given in the laser frame, the grid's RMS against `height(x, y)` over the nodes whose
// 5×5 neighbourhood all has data.
void SmoothSurface(const Sensor& sensor, const std::string& title, const sim::Scene& scene, const std::function<double(double, double)>& height,
                   const std::string& name, const std::string& cache) {
  sim::SimulationCase scan;
  for (int k = 0; k < kFrames; ++k) {
    const double offset = -0.5 * kSweep + kSweep * k / (kFrames - 1);
    sim::SimView view;
    view.scene = scene;
    const Eigen::Isometry3d laser_from_world(Eigen::Translation3d(0.0, -offset, 0.0));
    for (sim::Primitive& primitive : view.scene.primitives) primitive.world_from_local = laser_from_world * primitive.world_from_local;
    Eigen::Matrix4d m = laser_from_world.inverse().matrix();
    nlohmann::json pose = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) pose.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    view.truth["world_from_laser"] = pose;
    scan.views.push_back(view);
  }
  const std::vector<Eigen::Vector3d> cloud = Scan(sensor, scan, name, cache);
  double cloud_sum = 0;
  for (const Eigen::Vector3d& p : cloud) cloud_sum += std::pow(p.z() - height(p.x(), p.y()), 2);
  std::printf("  %-34s %7zu points | cloud %.4f", title.c_str(), cloud.size(), std::sqrt(cloud_sum / cloud.size()));
  for (GridSmoothing smoothing : {GridSmoothing::kQuadratic, GridSmoothing::kRobust}) {
    const surface::HeightGrid g = Grid(cloud, smoothing);
    cv::Mat eroded;
    cv::erode(g.support, eroded, cv::Mat::ones(5, 5, CV_8U));
    double sum = 0;
    int n = 0, marked = 0;
    for (int j = 0; j < g.rows(); ++j) {
      for (int i = 0; i < g.cols(); ++i) {
        if (!eroded.at<uint8_t>(j, i)) continue;
        const double x = g.x0 + i * g.cell, y = g.y0 + j * g.cell;
        const double gx = (height(x + 0.01, y) - height(x - 0.01, y)) / 0.02, gy = (height(x, y + 0.01) - height(x, y - 0.01)) / 0.02;
        if (!(std::hypot(gx, gy) <= 1.0)) continue;  // slopes up to 45°
        sum += std::pow(g.heights.at<float>(j, i) - height(x, y), 2);
        ++n;
        marked += g.edges.at<uint8_t>(j, i) != 0;
      }
    }
    std::printf(" | %-9s %.4f (%4.1f %% marked)", ToString(smoothing), std::sqrt(sum / n), 100.0 * marked / n);
  }
  std::printf("  RMS mm\n");
}

void SmoothSurfaces(const Sensor& sensor, const std::string& cache) {
  std::printf("smooth surfaces: RMS of the grid against the truth (nodes 2 cells or more inside the data, slopes up to 45°):\n");
  const sim::Material paint = sim::Paint(0.7);
  {
    sim::Scene scene;
    const double tilt = 30 * kRadPerDeg;
    Eigen::Matrix3d facing;
    facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * facing;
    pose.translation() = Eigen::Vector3d(0, 0, kBase);
    scene.primitives.push_back(sim::Primitive::Rectangle("plane", pose, 300, 300, paint));
    // The plane through (0, 0, kBase) with normal n: Z(x, y) = kBase − (n_x x + n_y y)/n_z.
    const Eigen::Vector3d n = pose.linear().col(2);
    SmoothSurface(sensor, "plane tilted 30° about laser X", scene,
                  [n](double x, double y) { return -(kBase - (n.x() * x + n.y() * y) / n.z()); }, "plane30", cache);
  }
  {
    sim::Scene scene;
    const double radius = 40, proud = 12;
    const Eigen::Vector3d centre(0, 0, kBase - proud + radius);
    scene.primitives.push_back(sim::Primitive::Sphere("sphere", centre, radius, paint));
    SmoothSurface(sensor, "sphere, radius 40 mm", scene,
                  [centre, radius](double x, double y) {
                    const double r2 = (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y());
                    return r2 >= radius * radius ? NAN : -(centre.z() - std::sqrt(radius * radius - r2));
                  },
                  "sphere40", cache);
  }
  {
    sim::Scene scene;
    const double radius = 30, proud = 10;
    // Axis along laser Y (the scan direction): local x → Y.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    pose.translation() = Eigen::Vector3d(0, 0, kBase - proud + radius);
    scene.primitives.push_back(sim::Primitive::Cylinder("cylinder", pose, radius, 200, -M_PI, M_PI, paint));
    const double zc = pose.translation().z();
    SmoothSurface(sensor, "cylinder, radius 30 mm, along Y", scene,
                  [zc, radius](double x, double) { return std::abs(x) >= radius ? NAN : -(zc - std::sqrt(radius * radius - x * x)); },
                  "cylinder30", cache);
  }
  std::printf("\n");
}

void Speed() {
  std::printf("speed (one thread, median of 5):\n");
  std::printf("  %-58s | %9s | %9s | %s\n", "grid", "quadratic", "robust", "ratio");
  auto run = [](const std::string& title, const std::vector<Eigen::Vector3d>& points, int repeats) {
    double ms[2];
    int solves = 0;
    for (int m = 0; m < 2; ++m) {
      surface::HeightGridOptions options;
      options.smoothing = m == 0 ? GridSmoothing::kQuadratic : GridSmoothing::kRobust;
      ms[m] = bench::MedianMs([&] { solves = surface::FitHeightGrid(points, options).solves; }, repeats);
    }
    std::printf("  %-58s | %6.1f ms | %6.1f ms | %.2f (%d solves)\n", title.c_str(), ms[0], ms[1], ms[1] / ms[0], solves);
  };
  std::mt19937 random(5);
  auto sine = [&](double side, int count) {
    std::uniform_real_distribution<double> u(0.0, side);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < count; ++i) {
      const double x = u(random), y = u(random);
      points.emplace_back(x, y, 5.0 * std::sin(x / 20.0) + 0.02 * y);
    }
    return points;
  };
  auto stepped = [&](double side, int count) {
    std::uniform_real_distribution<double> u(0.0, side);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < count; ++i) {
      const double x = u(random), y = u(random);
      const bool box = std::fmod(x, 25.0) > 10.0 && std::fmod(y + 0.3 * x, 25.0) > 12.0;
      points.emplace_back(x, y, (box ? 4.0 : 0.0) + noise(random));
    }
    return points;
  };
  run("200×200, 50 000 points of a smooth surface (sin)", sine(199.0, 50000), 5);
  run("200×200, 50 000 points, 10 µm noise, 4 mm boxes at an angle", stepped(199.0, 50000), 5);
  run("1000×1000, 1 250 000 points of a smooth surface (sin)", sine(999.0, 1250000), 3);
  run("1000×1000, 1 250 000 points, 10 µm noise, 4 mm boxes", stepped(999.0, 1250000), 3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string cache;
  std::set<std::string> parts;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--clouds" && k + 1 < argc) {
      cache = argv[++k];
    } else if (a == "steps" || a == "smooth" || a == "speed") {
      parts.insert(a);
    } else {
      std::fprintf(stderr, "usage: bench_height_grid [--clouds DIR] [steps] [smooth] [speed]\n");
      return 2;
    }
  }
  setvbuf(stdout, nullptr, _IOLBF, 0);
  const Sensor sensor = BuiltinSensor("thesis");
  if (parts.empty() || parts.count("steps")) {
    SteppedSpecimen(sensor, "four boxes (1.2, 2.5, 4, 6 mm; 15 mm square, square to the grid)", {}, "boxes4", cache, true);
    SteppedSpecimen(sensor, "twelve boxes (0.2–10 mm; sides 5, 7, 10 mm; spun 0, 17, 30, 45°)",
                    {{"heights", "0.2,0.5,1,1.5,2,3,4,5,6,7.5,9,10"}, {"sides", "5,7,10"}, {"spins", "0,17,30,45"}, {"columns", "4"}, {"pitch", "19"}},
                    "boxes12", cache, false);
    SteppedSpecimen(sensor, "twelve boxes, rearranged (10–0.2 mm; sides 7, 10, 5 mm; spun 8, 25, 38, 60°)",
                    {{"heights", "10,9,7.5,6,5,4,3,2,1.5,1,0.5,0.2"}, {"sides", "7,10,5"}, {"spins", "8,25,38,60"}, {"columns", "4"}, {"pitch", "19.5"}},
                    "boxes12b", cache, false);
  }
  if (parts.empty() || parts.count("smooth")) SmoothSurfaces(sensor, cache);
  if (parts.empty() || parts.count("speed")) Speed();
  return 0;
}
