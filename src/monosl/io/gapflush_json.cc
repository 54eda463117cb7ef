// gapflush: the JSON form of the results.
#include "monosl/io/gapflush_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"

namespace monosl::io {

using nlohmann::json;

json GapFlushToJson(const gapflush::GapFlushResult& r) {
  json out;
  out["status"] = ToString(r.status);
  if (!r.reason.empty()) out["reason"] = r.reason;
  out["gap_mm"] = JsonNumber(r.gap_mm);
  out["flush_mm"] = JsonNumber(r.flush_mm);
  out["gap_spread_mm"] = r.gap_spread_mm;
  out["flush_spread_mm"] = r.flush_spread_mm;
  out["verdict"] = ToString(r.verdict);
  out["distance_mm"] = JsonNumber(r.distance_mm);
  out["milliseconds"] = r.milliseconds;
  out["stripe_milliseconds"] = r.stripe_result.milliseconds;
  out["images_total"] = r.images_total;
  out["images_used"] = r.images_used;
  out["joint_direction"] = JsonVector(r.joint_direction);
  out["joint_direction_assumed"] = r.joint_direction_assumed;
  out["reference_normal"] = JsonVector(r.reference_surface.normal);
  out["measured_normal"] = JsonVector(r.measured_surface.normal);
  json stripes = json::array();
  for (const gapflush::StripeGapFlush& s : r.stripes) {
    json j{{"plane", s.plane}, {"gap_mm", JsonNumber(s.gap_mm)}, {"flush_mm", JsonNumber(s.flush_mm)}, {"used", s.used},
           {"reference_edge_mm", JsonVector(s.reference_edge)}, {"measured_edge_mm", JsonVector(s.measured_edge)},
           {"reference_edge_px", {s.reference_edge_px.x(), s.reference_edge_px.y()}},
           {"measured_edge_px", {s.measured_edge_px.x(), s.measured_edge_px.y()}}};
    if (!s.note.empty()) j["note"] = s.note;
    stripes.push_back(j);
  }
  out["stripes"] = stripes;
  return out;
}

}  // namespace monosl::io
