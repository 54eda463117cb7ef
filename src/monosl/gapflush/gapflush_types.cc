#include "monosl/gapflush/gapflush_types.h"

#include <cmath>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/option_check.h"

namespace monosl::gapflush {
namespace {

constexpr std::initializer_list<EnumName<ReferenceSide>> kSideNames = {{ReferenceSide::kLeft, "left"}, {ReferenceSide::kRight, "right"}};
constexpr std::initializer_list<EnumName<EdgeModel>> kEdgeNames = {{EdgeModel::kSharp, "sharp"}, {EdgeModel::kRadius, "radius"}};

}  // namespace

const char* ToString(ReferenceSide side) { return NameOf(kSideNames, side); }
ReferenceSide ReferenceSideFromString(const std::string& name) { return ValueNamed(kSideNames, "reference side", name); }
const char* ToString(EdgeModel edge) { return NameOf(kEdgeNames, edge); }
EdgeModel EdgeModelFromString(const std::string& name) { return ValueNamed(kEdgeNames, "edge model", name); }

void GapFlushOptions::Check() const {
  const OptionCheck check("gap & flush options");
  check.Rule(edge == EdgeModel::kSharp || (edge_radius_mm > 0.0 && edge_radius_mm <= 20.0), "edge_radius_mm", edge_radius_mm,
             "in (0, 20] mm for rounded edges");
  check.Range("surface_window_mm", surface_window_mm, 1, 100, "mm");
  check.Range("edge_exclusion_mm", edge_exclusion_mm, 0, 20, "mm");
  check.Range("min_panel_length_mm", min_panel_length_mm, 0.1, 100, "mm");
  check.Range("min_stripes", min_stripes, 1, 99);
  check.Rule(outlier_mm > 0.0, "outlier_mm", outlier_mm, "positive");
  check.Rule(max_spread_mm > 0.0, "max_spread_mm", max_spread_mm, "positive");
  check.Rule(saturation_limit > 0.0 && saturation_limit <= 1.0, "saturation_limit", saturation_limit, "in (0, 1]");
  for (const auto& [tolerance, name] : {std::pair{&gap_tolerance, "gap_tolerance"}, {&flush_tolerance, "flush_tolerance"}}) {
    if (!*tolerance) continue;
    check.Range(std::string(name) + ".nominal_mm", (*tolerance)->nominal_mm, -1000, 1000, "mm");
    check.Rule((*tolerance)->tolerance_mm > 0.0 && (*tolerance)->tolerance_mm <= 1000.0, std::string(name) + ".tolerance_mm",
               (*tolerance)->tolerance_mm, "in (0, 1000] mm");
  }
  stripes.Check();
}

bool TargetInRange(const GapFlushResult& r) {
  return r.status != GapFlushStatus::kNoStripes && r.status != GapFlushStatus::kNoJoint && r.status != GapFlushStatus::kOutOfRange;
}

}  // namespace monosl::gapflush
