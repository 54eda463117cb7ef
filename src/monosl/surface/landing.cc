#include "monosl/surface/landing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "monosl/core/error.h"
#include "monosl/core/fitting.h"
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/units.h"

namespace monosl::surface {

void LandingOptions::Check() const {
  const OptionCheck check("landing options");
  check.Rule(footprint_mm > 0 && std::isfinite(footprint_mm), "footprint_mm", footprint_mm, "positive");
  check.Rule(max_slope_deg > 0 && max_slope_deg < 90, "max_slope_deg", max_slope_deg, "in (0, 90)°");
  check.Rule(max_roughness_mm > 0, "max_roughness_mm", max_roughness_mm, "positive");
  check.Rule(max_step_mm > 0, "max_step_mm", max_step_mm, "positive");
  check.Rule(step_window_mm > 0, "step_window_mm", step_window_mm, "positive");
  check.Rule(reach_mm >= 0, "reach_mm", reach_mm, "≥ 0");
  check.Rule(min_coverage > 0 && min_coverage <= 1, "min_coverage", min_coverage, "in (0, 1]");
  check.Rule(up.allFinite() && up.norm() > 0, "up", "a finite, non-zero direction");
}

namespace {

// The footprint's cells, [i0, i1] × [j0, j1], clipped to the grid.
struct Footprint {
  int i0, i1, j0, j1;  // unclipped, for the footprint's full cell count
  int ia, ib, ja, jb;  // clipped to the grid
  int Total() const { return std::max(0, i1 - i0 + 1) * std::max(0, j1 - j0 + 1); }
};

Footprint FootprintOn(const HeightGrid& grid, const LandingOptions& options) {
  const Eigen::Vector2d centre = options.centre.value_or(
      Eigen::Vector2d(grid.x0 + 0.5 * (grid.cols() - 1) * grid.cell, grid.y0 + 0.5 * (grid.rows() - 1) * grid.cell));
  const double half = 0.5 * options.footprint_mm;
  Footprint f;
  f.i0 = static_cast<int>(std::ceil((centre.x() - half - grid.x0) / grid.cell));
  f.i1 = static_cast<int>(std::floor((centre.x() + half - grid.x0) / grid.cell));
  f.j0 = static_cast<int>(std::ceil((centre.y() - half - grid.y0) / grid.cell));
  f.j1 = static_cast<int>(std::floor((centre.y() + half - grid.y0) / grid.cell));
  f.ia = std::max(0, f.i0);
  f.ib = std::min(grid.cols() - 1, f.i1);
  f.ja = std::max(0, f.j0);
  f.jb = std::min(grid.rows() - 1, f.j1);
  return f;
}

// The largest height difference between two seen cells of the footprint within the step window.
double LargestStep(const HeightGrid& grid, const cv::Mat& seen, const Footprint& f, double step_window_mm) {
  double step = 0;
  const int half_window = std::max(1, static_cast<int>(std::round(0.5 * step_window_mm / grid.cell)));
  for (int j = f.ja; j <= f.jb; ++j) {
    for (int i = f.ia; i <= f.ib; ++i) {
      if (!seen.at<uint8_t>(j, i)) continue;
      const float h = grid.heights.at<float>(j, i);
      // Pairs within the window, each once: look right and down.
      for (int dj = 0; dj <= half_window && j + dj <= f.jb; ++dj) {
        for (int di = dj == 0 ? 1 : -half_window; di <= half_window; ++di) {
          const int jj = j + dj, ii = i + di;
          if (ii < f.ia || ii > f.ib || !seen.at<uint8_t>(jj, ii)) continue;
          step = std::max(step, std::abs(static_cast<double>(grid.heights.at<float>(jj, ii) - h)));
        }
      }
    }
  }
  return step;
}

// Safe when slope, roughness and step are all within their limits; else unsafe, naming each one beyond.
void Judge(const LandingOptions& options, LandingAssessment* out) {
  char text[256];
  std::vector<std::string> problems;
  if (out->slope_deg > options.max_slope_deg) {
    std::snprintf(text, sizeof text, "slope %.1f° above %.1f°", out->slope_deg, options.max_slope_deg);
    problems.push_back(text);
  }
  if (out->roughness_mm > options.max_roughness_mm) {
    std::snprintf(text, sizeof text, "roughness %.1f mm above %.1f mm", out->roughness_mm, options.max_roughness_mm);
    problems.push_back(text);
  }
  if (out->largest_step_mm > options.max_step_mm) {
    std::snprintf(text, sizeof text, "a step of %.1f mm, above %.1f mm", out->largest_step_mm, options.max_step_mm);
    problems.push_back(text);
  }
  if (problems.empty()) {
    out->verdict = LandingVerdict::kSafe;
    std::snprintf(text, sizeof text, "slope %.1f°, roughness %.2f mm, largest step %.1f mm: within limits", out->slope_deg,
                  out->roughness_mm, out->largest_step_mm);
    out->reason = text;
  } else {
    out->verdict = LandingVerdict::kUnsafe;
    for (size_t k = 0; k < problems.size(); ++k) out->reason += (k ? "; " : "") + problems[k];
  }
}

}  // namespace

LandingAssessment AssessLanding(const HeightGrid& grid, const LandingOptions& options) {
  options.Check();
  LandingAssessment out;
  const Footprint f = FootprintOn(grid, options);
  // Cells near measured ones count as seen: stripes sample the ground in lines.
  cv::Mat seen;
  const int reach = std::max(0, static_cast<int>(std::round(options.reach_mm / grid.cell)));
  cv::dilate(grid.support, seen, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * reach + 1, 2 * reach + 1)));
  std::vector<Eigen::Vector3d> ground;
  for (int j = f.ja; j <= f.jb; ++j) {
    for (int i = f.ia; i <= f.ib; ++i) {
      if (seen.at<uint8_t>(j, i)) ground.emplace_back(grid.x0 + i * grid.cell, grid.y0 + j * grid.cell, grid.heights.at<float>(j, i));
    }
  }
  const int total = f.Total();
  out.coverage = total > 0 ? static_cast<double>(ground.size()) / total : 0.0;
  if (out.coverage < options.min_coverage || ground.size() < 3) {
    char text[256];
    std::snprintf(text, sizeof text, "only %.0f%% of the %.0f mm footprint is measured (%.0f%% needed); scan more of it",
                  100.0 * out.coverage, options.footprint_mm, 100.0 * options.min_coverage);
    out.reason = text;
    return out;
  }
  const PlaneFit plane = FitPlane(ground);
  if (!plane.ok) {
    out.reason = "the measured cells do not span an area";
    return out;
  }
  out.slope_deg = AngleBetweenAxes(plane.plane.normal, options.up) * kDegPerRad;
  out.roughness_mm = plane.rms_mm;
  out.largest_step_mm = LargestStep(grid, seen, f, options.step_window_mm);
  Judge(options, &out);
  return out;
}

}  // namespace monosl::surface
