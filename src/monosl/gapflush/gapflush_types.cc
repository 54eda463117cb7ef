#include "monosl/gapflush/gapflush_types.h"

#include <cmath>

#include "monosl/core/error.h"

namespace monosl::gapflush {
namespace {

void Require(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw Error("gap & flush options: " + field + " must be " + range);
}

}  // namespace

const char* ToString(EdgeModel edge) { return edge == EdgeModel::kSharp ? "sharp" : "radius"; }

void GapFlushOptions::Check() const {
  Require(edge == EdgeModel::kSharp || (edge_radius_mm > 0.0 && edge_radius_mm <= 20.0), "edge_radius_mm",
          "in (0, 20] mm for rounded edges");
  Require(surface_window_mm >= 1.0 && surface_window_mm <= 100.0, "surface_window_mm", "1…100 mm");
  Require(edge_exclusion_mm >= 0.0 && edge_exclusion_mm <= 20.0, "edge_exclusion_mm", "0…20 mm");
  Require(min_panel_length_mm >= 0.1 && min_panel_length_mm <= 100.0, "min_panel_length_mm", "0.1…100 mm");
  Require(min_stripes >= 1 && min_stripes <= 99, "min_stripes", "1…99");
  Require(outlier_mm > 0.0, "outlier_mm", "positive");
  Require(max_spread_mm > 0.0, "max_spread_mm", "positive");
  Require(saturation_limit > 0.0 && saturation_limit <= 1.0, "saturation_limit", "in (0, 1]");
  for (const auto* t : {&gap_tolerance, &flush_tolerance}) {
    if (*t) {
      Require(std::isfinite((*t)->nominal_mm) && std::abs((*t)->nominal_mm) <= 1000.0 && (*t)->tolerance_mm > 0.0 &&
                  (*t)->tolerance_mm <= 1000.0,
              "tolerance", "a nominal within ±1000 mm and a tolerance in (0, 1000] mm");
    }
  }
  stripes.Check();
}

}  // namespace monosl::gapflush
