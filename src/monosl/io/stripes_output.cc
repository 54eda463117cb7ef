#include "monosl/io/stripes_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

using nlohmann::json;

cv::Scalar PlaneColour(int plane) {
  static const cv::Scalar colours[] = {{255, 80, 0}, {0, 200, 0}, {0, 140, 255}, {255, 0, 200}, {0, 230, 230},
                                       {255, 255, 0}, {120, 0, 255}, {0, 80, 255}};
  if (plane < 0) return {160, 160, 160};
  return colours[plane % 8];
}

json StripesToJson(const stripe::StripeResult& result, bool with_points) {
  json pieces = json::array();
  for (const stripe::StripePiece& p : result.pieces) {
    json piece;
    piece["plane"] = p.plane >= 0 ? json(p.plane) : json(nullptr);
    piece["confidence"] = p.confidence;
    piece["candidate_planes"] = p.candidate_planes;
    piece["ends"] = {{p.ends[0].x(), p.ends[0].y()}, {p.ends[1].x(), p.ends[1].y()}};
    piece["point_count"] = p.points.size();
    piece["mean_intensity"] = p.mean_intensity;
    piece["mean_width_px"] = p.mean_width;
    piece["saturated_fraction"] = p.saturated_fraction;
    piece["chain"] = p.chain;
    if (with_points) {
      json points = json::array();
      for (const stripe::StripePoint& s : p.points) points.push_back({s.pixel.x(), s.pixel.y()});
      piece["points"] = points;
    }
    pieces.push_back(piece);
  }
  json out;
  out["status"] = ToString(result.status);
  if (!result.reason.empty()) out["reason"] = result.reason;
  out["direction"] = ToString(result.direction);
  out["roi"] = {result.roi.x, result.roi.y, result.roi.width, result.roi.height};
  out["background"] = result.background;
  out["noise"] = result.noise;
  out["threshold"] = result.threshold;
  out["saturated_fraction"] = result.saturated_fraction;
  out["stripe_sigma_px"] = result.stripe_sigma_px;
  out["milliseconds"] = result.milliseconds;
  out["pieces"] = pieces;
  json chains = json::array();
  for (const stripe::StripeChain& c : result.chains) {
    chains.push_back({{"pieces", c.pieces}, {"plane", c.plane >= 0 ? json(c.plane) : json(nullptr)},
                      {"group", c.group >= 0 ? json(c.group) : json(nullptr)}, {"length_px", c.length_px},
                      {"mean_intensity", c.mean_intensity}});
  }
  out["chains"] = chains;
  json groups = json::array();
  for (const stripe::IdentityGroup& g : result.groups) {
    json alternatives = json::array();
    for (const stripe::IdentityAlternative& a : g.alternatives) {
      alternatives.push_back({{"planes", a.planes}, {"depth_mm", a.depth_mm}, {"in_range", a.in_range}, {"bend_px", JsonNumber(a.bend_px)},
                              {"ruled_out", a.ruled_out}});
    }
    groups.push_back({{"chains", g.chains}, {"decided_by", ToString(g.basis)}, {"points", g.points}, {"description", g.description},
                      {"alternatives", alternatives}});
  }
  out["groups"] = groups;
  out["laser_colour"] = ToString(result.laser_colour);
  return out;
}

void DrawStripes(cv::Mat* canvas, const stripe::StripeResult& result) {
  const int thickness = std::max(1, canvas->cols / 1000);
  cv::rectangle(*canvas, result.roi, cv::Scalar(80, 80, 80), thickness);
  for (const stripe::StripePiece& p : result.pieces) {
    const cv::Scalar colour = PlaneColour(p.plane);
    std::vector<cv::Point> line;
    for (const stripe::StripePoint& s : p.points) line.emplace_back(static_cast<int>(std::lround(s.pixel.x())), static_cast<int>(std::lround(s.pixel.y())));
    cv::polylines(*canvas, line, false, colour, thickness, cv::LINE_AA);
    for (const Eigen::Vector2d& e : p.ends) {
      cv::drawMarker(*canvas, cv::Point(static_cast<int>(std::lround(e.x())), static_cast<int>(std::lround(e.y()))), colour,
                     cv::MARKER_CROSS, 10 * thickness, thickness);
    }
    const Eigen::Vector2d& mid = p.points[p.points.size() / 2].pixel;
    cv::putText(*canvas, p.plane >= 0 ? std::to_string(p.plane) : "?", cv::Point(static_cast<int>(mid.x()), static_cast<int>(mid.y()) - 6 * thickness),
                cv::FONT_HERSHEY_SIMPLEX, 0.5 * thickness, colour, thickness, cv::LINE_AA);
  }
}

}  // namespace monosl::io
