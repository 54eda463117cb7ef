// stripes: the JSON form of the results.
#include "monosl/io/stripes_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

using nlohmann::json;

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

}  // namespace monosl::io
