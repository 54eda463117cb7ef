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

LandingAssessment AssessLanding(const HeightGrid& grid, const LandingOptions& options) {
  options.Check();
  LandingAssessment out;
  const Eigen::Vector2d centre = options.centre.value_or(
      Eigen::Vector2d(grid.x0 + 0.5 * (grid.cols() - 1) * grid.cell, grid.y0 + 0.5 * (grid.rows() - 1) * grid.cell));
  const double half = 0.5 * options.footprint_mm;
  const int i0 = static_cast<int>(std::ceil((centre.x() - half - grid.x0) / grid.cell));
  const int i1 = static_cast<int>(std::floor((centre.x() + half - grid.x0) / grid.cell));
  const int j0 = static_cast<int>(std::ceil((centre.y() - half - grid.y0) / grid.cell));
  const int j1 = static_cast<int>(std::floor((centre.y() + half - grid.y0) / grid.cell));
  const int total = std::max(0, i1 - i0 + 1) * std::max(0, j1 - j0 + 1);
  // Cells near measured ones count as seen: stripes sample the ground in lines.
  cv::Mat seen;
  const int reach = std::max(0, static_cast<int>(std::round(options.reach_mm / grid.cell)));
  cv::dilate(grid.support, seen, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * reach + 1, 2 * reach + 1)));
  std::vector<Eigen::Vector3d> ground;
  int seen_cells = 0;
  for (int j = std::max(0, j0); j <= std::min(grid.rows() - 1, j1); ++j) {
    for (int i = std::max(0, i0); i <= std::min(grid.cols() - 1, i1); ++i) {
      if (!seen.at<uint8_t>(j, i)) continue;
      ++seen_cells;
      ground.emplace_back(grid.x0 + i * grid.cell, grid.y0 + j * grid.cell, grid.heights.at<float>(j, i));
    }
  }
  out.coverage = total > 0 ? static_cast<double>(seen_cells) / total : 0.0;
  char text[256];
  if (out.coverage < options.min_coverage || ground.size() < 3) {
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
  double step = 0;
  const int half_window = std::max(1, static_cast<int>(std::round(0.5 * options.step_window_mm / grid.cell)));
  const int ja = std::max(0, j0), jb = std::min(grid.rows() - 1, j1), ia = std::max(0, i0), ib = std::min(grid.cols() - 1, i1);
  for (int j = ja; j <= jb; ++j) {
    for (int i = ia; i <= ib; ++i) {
      if (!seen.at<uint8_t>(j, i)) continue;
      const float h = grid.heights.at<float>(j, i);
      // Pairs within the window, each once: look right and down.
      for (int dj = 0; dj <= half_window && j + dj <= jb; ++dj) {
        for (int di = dj == 0 ? 1 : -half_window; di <= half_window; ++di) {
          const int jj = j + dj, ii = i + di;
          if (ii < ia || ii > ib || !seen.at<uint8_t>(jj, ii)) continue;
          step = std::max(step, std::abs(static_cast<double>(grid.heights.at<float>(jj, ii) - h)));
        }
      }
    }
  }
  out.largest_step_mm = step;
  std::vector<std::string> problems;
  if (out.slope_deg > options.max_slope_deg) {
    std::snprintf(text, sizeof text, "slope %.1f° above %.1f°", out.slope_deg, options.max_slope_deg);
    problems.push_back(text);
  }
  if (out.roughness_mm > options.max_roughness_mm) {
    std::snprintf(text, sizeof text, "roughness %.1f mm above %.1f mm", out.roughness_mm, options.max_roughness_mm);
    problems.push_back(text);
  }
  if (out.largest_step_mm > options.max_step_mm) {
    std::snprintf(text, sizeof text, "a step of %.1f mm, above %.1f mm", out.largest_step_mm, options.max_step_mm);
    problems.push_back(text);
  }
  if (problems.empty()) {
    out.verdict = LandingVerdict::kSafe;
    std::snprintf(text, sizeof text, "slope %.1f°, roughness %.2f mm, largest step %.1f mm: within limits", out.slope_deg,
                  out.roughness_mm, out.largest_step_mm);
    out.reason = text;
  } else {
    out.verdict = LandingVerdict::kUnsafe;
    for (size_t k = 0; k < problems.size(); ++k) out.reason += (k ? "; " : "") + problems[k];
  }
  return out;
}

}  // namespace monosl::surface
