// circles: the JSON form of the results.
#include "monosl/io/circles_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <string>

#include "monosl/core/json_values.h"

namespace monosl::io {

using nlohmann::json;

nlohmann::json CirclesToJson(const std::vector<circles::Circle>& found) {
  nlohmann::json list = nlohmann::json::array();
  for (const circles::Circle& c : found) {
    list.push_back({{"x", Rounded(c.centre.x(), 3)}, {"y", Rounded(c.centre.y(), 3)}, {"r", Rounded(c.radius, 3)},
                    {"score", Rounded(c.score, 3)}, {"axis_ratio", Rounded(c.axis_ratio, 3)},
                    {"complete", c.complete}});
  }
  return {{"circles", list}};
}

}  // namespace monosl::io
