#include "monosl/io/sensor_output.h"

namespace monosl::io {

nlohmann::json SensorReportToJson(const SensorReport& r) {
  nlohmann::json j;
  j["image_width"] = r.width;
  j["image_height"] = r.height;
  if (r.pixel_pitch_um) j["pixel_pitch_um"] = *r.pixel_pitch_um;
  j["fx_px"] = r.fx;
  j["fy_px"] = r.fy;
  if (r.focal_length_mm) j["focal_length_mm"] = *r.focal_length_mm;
  j["principal_point_px"] = {r.cx, r.cy};
  j["distortion"] = r.distortion;
  j["laser_planes"] = r.plane_count;
  j["stripe_direction"] = ToString(r.stripe_direction);
  if (r.line_spacing_deg) j["line_spacing_deg"] = *r.line_spacing_deg;
  if (r.fan_angle_deg) j["fan_angle_deg"] = *r.fan_angle_deg;
  j["baseline_mm"] = r.baseline_mm;
  j["triangulation_angle_deg"] = r.triangulation_angle_deg;
  if (r.working_range) j["working_range_mm"] = {r.working_range->min_mm, r.working_range->max_mm};
  j["nominal_distance_mm"] = r.nominal_distance_mm;
  j["depth_resolution_mm_per_px"] = r.depth_resolution_mm_per_px;
  j["lateral_resolution_mm_per_px"] = r.lateral_resolution_mm_per_px;
  j["field_of_view_mm"] = {r.field_width_mm, r.field_height_mm};
  return j;
}

}  // namespace monosl::io
