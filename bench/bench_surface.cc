// Surface measurement on the simulator: the thesis's Table 6-1 protocol
// (planes at 0.5°, 30.55°, 60.05° and a sweep 0–60°, ten measurements each
// with fresh noise, tilted about laser X and about laser Y), step heights of
// the stepped surface from the height grid of a fused scan, and speed.
//   build/bench/bench_surface [repeats=10]
#include <opencv2/core/utility.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "monosl/core/sensor_design.h"
#include "monosl/io/status_names.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/stripe/extractor.h"
#include "monosl/surface/height_grid.h"
#include "monosl/surface/plane_estimate.h"
#include "monosl/surface/point_cloud.h"
#include "monosl/core/fitting.h"
#include "timing.h"

using namespace monosl;

namespace {

sim::RenderOptions Rendering() {
  sim::RenderOptions o;
  o.camera.speckle_contrast = 0.2;
  return o;
}

cv::Mat Render(const Sensor& sensor, const sim::SimView& view, uint64_t seed) {
  cv::setNumThreads(2);
  cv::Mat image = sim::Renderer(sensor, view.scene, Rendering()).Render(seed).image;
  cv::setNumThreads(1);
  return image;
}

Eigen::Isometry3d PoseOf(const nlohmann::json& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m[r][c];
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 10;
  const Sensor sensor = BuiltinSensor("thesis");
  const stripe::StripeExtractor extractor({}, &sensor);
  std::printf("plane angle and distance (thesis module, speckle 0.2, one frame per measurement, %d each)\n", repeats);
  std::printf("%-8s %-6s | %9s %9s | %9s %9s | %s\n", "angle", "axis", "mean err", "max err", "dist mean", "dist max", "status");
  double all_sum = 0, all_max = 0, dist_max_all = 0;
  int all_n = 0;
  for (const char* axis : {"0", "90"}) {
    for (const double angle : {0.5, 10.0, 20.0, 30.55, 40.0, 50.0, 60.05}) {
      const sim::SimulationCase plane =
          sim::BuildBuiltinScene("plane", sensor, {{"angle", std::to_string(angle)}, {"axis", axis}});
      double sum = 0, worst = 0, dist_sum = 0, dist_worst = 0;
      int ok = 0;
      std::string status;
      for (int i = 0; i < repeats; ++i) {
        const cv::Mat image = Render(sensor, plane.views[0], 100 + i);
        const surface::PlaneEstimate e = surface::EstimatePlane(surface::StripeCloud(sensor, extractor.Extract(image)));
        if (e.status != surface::PlaneStatus::kOk) {
          status = io::ToString(e.status);
          continue;
        }
        ++ok;
        const double error = std::abs(e.angle_deg - plane.truth["angle_deg"].get<double>());
        const double distance_error = std::abs(e.distance_mm - plane.truth["distance_mm"].get<double>());
        sum += error;
        worst = std::max(worst, error);
        dist_sum += distance_error;
        dist_worst = std::max(dist_worst, distance_error);
      }
      all_sum += sum;
      all_n += ok;
      all_max = std::max(all_max, worst);
      dist_max_all = std::max(dist_max_all, dist_worst);
      std::printf("%-8.2f %-6s | %8.4f° %8.4f° | %7.4f mm %7.4f mm | %d ok %s\n", angle, axis[0] == '0' ? "X" : "Y", sum / ok,
                  worst, dist_sum / ok, dist_worst, ok, status.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("all planes: mean angle error %.4f°, max %.4f°, max distance error %.4f mm (targets 0.02°, 0.05°, 0.02 mm)\n\n",
              all_sum / all_n, all_max, dist_max_all);

  // Step heights from the height grid of a fused scan.
  const sim::SimulationCase steps = sim::BuildBuiltinScene("steps", sensor, {{"frames", "11"}, {"sweep", "50"}});
  std::vector<Eigen::Vector3d> points;
  for (size_t k = 0; k < steps.views.size(); ++k) {
    std::vector<surface::CloudPoint> cloud;
    surface::AddToCloud(surface::StripeCloud(sensor, extractor.Extract(Render(sensor, steps.views[k], 300 + k))),
                        PoseOf(steps.views[k].truth["world_from_laser"]), &cloud);
    for (const auto& p : cloud) points.push_back(p.position);
  }
  // Grid in the specimen's own frame: heights above the base.
  const Eigen::Isometry3d specimen_from_world = PoseOf(steps.truth["laser_from_specimen"]).inverse();
  for (Eigen::Vector3d& p : points) p = specimen_from_world * p;
  surface::HeightGridOptions grid_options;
  grid_options.cell_mm = 0.5;
  const surface::HeightGrid grid = surface::FitHeightGrid(points, grid_options);
  std::printf("step heights from the grid (%zu points, %d×%d nodes, cell 0.5 mm, %s smoothing), block centres (inset 3 mm):\n", points.size(),
              grid.cols(), grid.rows(), surface::ToString(grid.smoothing));
  double step_worst = 0;
  for (const auto& cell : steps.truth["cells"]) {
    std::vector<double> h;
    for (double v = cell["v_mm"][0].get<double>() + 3; v <= cell["v_mm"][1].get<double>() - 3; v += 0.5) {
      for (double u = cell["u_mm"][0].get<double>() + 3; u <= cell["u_mm"][1].get<double>() - 3; u += 0.5) {
        const int i = static_cast<int>(std::lround((u - grid.x0) / grid.cell)), j = static_cast<int>(std::lround((v - grid.y0) / grid.cell));
        if (i >= 0 && j >= 0 && i < grid.cols() && j < grid.rows() && grid.support.at<uint8_t>(j, i)) h.push_back(grid.heights.at<float>(j, i));
      }
    }
    std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
    const double measured = h[h.size() / 2], truth = cell["height_mm"];
    step_worst = std::max(step_worst, std::abs(measured - truth));
    std::printf("  block %4.1f mm: measured %7.4f mm, error %+.4f mm\n", truth, measured, measured - truth);
  }
  std::printf("  largest step-height error %.4f mm (target 0.02 mm)\n\n", step_worst);

  // Speed.
  const sim::SimulationCase plane = sim::BuildBuiltinScene("plane", sensor, {{"angle", "30.55"}});
  const cv::Mat image = Render(sensor, plane.views[0], 7);
  const stripe::StripeResult stripes = extractor.Extract(image);
  const std::vector<surface::CloudPoint> cloud = surface::StripeCloud(sensor, stripes);
  const double fit_ms = bench::MedianMs([&] { bench::KeepAlive(surface::EstimatePlane(cloud)); }, 21);
  const double cloud_ms = bench::MedianMs([&] { bench::KeepAlive(surface::StripeCloud(sensor, stripes)); }, 21);
  const double frame_ms = bench::MedianMs([&] {
    bench::KeepAlive(surface::EstimatePlane(surface::StripeCloud(sensor, extractor.Extract(image))));
  }, 21);
  // Baseline: plain least squares on all points, no RANSAC.
  std::vector<Eigen::Vector3d> xyz;
  for (const auto& p : cloud) xyz.push_back(p.position);
  const double plain_ms = bench::MedianMs([&] { bench::KeepAlive(FitPlane(xyz)); }, 21);
  std::printf("speed (one thread, median of 21):\n");
  std::printf("  plane estimate, %zu points     %6.2f ms  (target ≤ 2 ms; plain least squares %.2f ms, ratio %.1f×)\n",
              cloud.size(), fit_ms, plain_ms, fit_ms / plain_ms);
  std::printf("  triangulating the cloud         %6.2f ms\n", cloud_ms);
  std::printf("  whole frame: stripes + cloud + plane %6.2f ms\n", frame_ms);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> u(0.0, 199.0);
  std::vector<Eigen::Vector3d> grid_points;
  for (int i = 0; i < 50000; ++i) {
    const double x = u(random), y = u(random);
    grid_points.emplace_back(x, y, 5.0 * std::sin(x / 20.0) + 0.02 * y);
  }
  surface::HeightGridOptions speed_options;
  speed_options.cell_mm = 1.0;
  speed_options.smoothing = surface::GridSmoothing::kQuadratic;  // one solve: the solver's speed (robust grids: bench_height_grid)
  int nodes = 0;
  const double grid_ms = bench::MedianMs([&] {
    const auto g = surface::FitHeightGrid(grid_points, speed_options);
    nodes = g.cols() * g.rows();
  }, 5);
  surface::HeightGridOptions factorised = speed_options;
  factorised.always_factorise = true;
  const double factorised_ms = bench::MedianMs([&] { surface::FitHeightGrid(grid_points, factorised); }, 5);
  std::printf("  quadratic height grid, 50 000 points, %d nodes (200×200)  %6.1f ms  (target ≤ 200 ms; sparse Cholesky of the same system %.1f ms, ratio %.2f)\n",
              nodes, grid_ms, factorised_ms, grid_ms / factorised_ms);
  return 0;
}
