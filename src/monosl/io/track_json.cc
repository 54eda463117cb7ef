// track: the JSON form of the results.
#include "monosl/io/track_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"

namespace monosl::io {

using nlohmann::json;

nlohmann::json TrackStateToJson(const track::TrackState& s) {
  nlohmann::json j = {{"frame", s.frame}, {"mode", track::ToString(s.mode)}, {"found", s.found}, {"lost", s.lost}};
  if (s.found) {
    j["x"] = Rounded(s.centre.x(), 3);
    j["y"] = Rounded(s.centre.y(), 3);
    j["r"] = Rounded(s.radius, 3);
    j["axis_ratio"] = Rounded(s.axis_ratio, 3);
    j["angle_deg"] = Rounded(s.angle_deg, 2);
    j["pan_deg"] = Rounded(s.pan_deg, 4);
    j["tilt_deg"] = Rounded(s.tilt_deg, 4);
  }
  else {
    j["reason"] = s.reason;
  }
  j["rho_colour"] = Rounded(s.rho_colour, 4);
  j["rho_shape"] = Rounded(s.rho_shape, 4);
  return j;
}

}  // namespace monosl::io
