// slip: the JSON form of the results.
#include "monosl/io/slip_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

using nlohmann::json;

nlohmann::json SlipReadingToJson(const slip::SlipReading& r, const slip::FacePose& pose) {
  nlohmann::json j = {{"frame", r.frame}, {"status", ToString(r.status)}};
  if (!r.measured) {
    j["reason"] = r.reason;
    return j;
  }
  j["slip_mm"] = Rounded(r.slip_mm, 4);
  j["increment_mm"] = Rounded(r.increment_mm, 4);
  j["rotation_deg"] = Rounded(r.rotation_deg, 4);
  j["event"] = r.event;
  j["displacement_mm"] = Rounded(r.displacement_mm, 4);
  j["normal_mm"] = Rounded(r.normal_mm, 4);
  j["edge_length_mm"] = Rounded(r.edge_length_mm, 3);
  const Eigen::Vector3d c = pose.reference();
  j["reference_mm"] = {Rounded(c.x(), 4), Rounded(c.y(), 4), Rounded(c.z(), 4)};
  const Eigen::Vector3d& n = pose.face.normal;
  j["face_normal"] = {Rounded(n.x(), 6), Rounded(n.y(), 6), Rounded(n.z(), 6)};
  return j;
}

}  // namespace monosl::io
