// slip: the one-line summary of the results.
#include "monosl/io/slip_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

std::string SlipReadingSummary(const slip::SlipReading& r) {
  char line[256];
  if (!r.measured) {
    std::snprintf(line, sizeof line, "frame %4d  %s: %s", r.frame, ToString(r.status), r.reason.c_str());
  } else {
    std::snprintf(line, sizeof line, "frame %4d  slip %7.3f mm  increment %6.3f mm  rotation %+6.2f°  normal %+6.3f mm%s", r.frame,
                  r.slip_mm, r.increment_mm, r.rotation_deg, r.normal_mm, r.event ? "  SLIP EVENT" : "");
  }
  return line;
}

}  // namespace monosl::io
