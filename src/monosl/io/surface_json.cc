// surface: the JSON form of the results.
#include "monosl/io/surface_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <array>
#include <cstring>
#include <limits>
#include <fstream>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

using nlohmann::json;

json PlaneToJson(const surface::PlaneEstimate& p) {
  json out;
  out["status"] = ToString(p.status);
  if (!p.reason.empty()) out["reason"] = p.reason;
  if (p.status == surface::PlaneStatus::kOk) out["normal"] = {p.plane.normal.x(), p.plane.normal.y(), p.plane.normal.z()};
  out["angle_deg"] = JsonNumber(p.angle_deg);
  out["distance_mm"] = JsonNumber(p.distance_mm);
  out["range_mm"] = JsonNumber(p.range_mm);
  out["rms_mm"] = JsonNumber(p.rms_mm);
  out["peak_mm"] = JsonNumber(p.peak_mm);
  out["points"] = p.points;
  out["inliers"] = p.inliers;
  out["stripes"] = p.stripes;
  return out;
}

json LandingToJson(const surface::LandingAssessment& l) {
  return {{"verdict", ToString(l.verdict)}, {"reason", l.reason}, {"slope_deg", JsonNumber(l.slope_deg)},
          {"roughness_mm", JsonNumber(l.roughness_mm)}, {"largest_step_mm", JsonNumber(l.largest_step_mm)}, {"coverage", l.coverage}};
}

json GridToJson(const surface::HeightGrid& g) {
  return {{"x0_mm", g.x0},
          {"y0_mm", g.y0},
          {"cell_mm", g.cell},
          {"columns", g.cols()},
          {"rows", g.rows()},
          {"supported_nodes", cv::countNonZero(g.support)},
          {"smoothing", surface::ToString(g.smoothing)},
          {"solves", g.solves},
          {"noise_mm", JsonNumber(g.noise_mm)},
          {"edge_nodes", g.edges.empty() ? 0 : cv::countNonZero(g.edges)}};
}

json SurfaceToJson(const surface::SurfaceMeasurement& m, const std::vector<std::string>& images) {
  json out = PlaneToJson(m.plane);
  json frames = json::array();
  for (size_t k = 0; k < m.frames.size(); ++k) {
    json f{{"image", k < images.size() ? images[k] : std::to_string(k)}, {"stripe_status", ToString(m.frames[k].stripe_status)},
           {"points", m.frames[k].points}, {"depth_mm", JsonNumber(m.frames[k].depth_mm)}};
    if (!m.frames[k].stripe_reason.empty()) f["stripe_reason"] = m.frames[k].stripe_reason;
    frames.push_back(f);
  }
  out["frames"] = frames;
  if (m.grid) out["grid"] = GridToJson(*m.grid);
  if (m.landing) out["landing"] = LandingToJson(*m.landing);
  out["milliseconds"] = m.milliseconds;
  return out;
}

}  // namespace monosl::io
