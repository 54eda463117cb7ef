// gapflush: the one-line summary of the results.
#include "monosl/io/gapflush_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>

#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"
#include "monosl/io/stripes_output.h"

namespace monosl::io {

std::string GapFlushSummary(const gapflush::GapFlushResult& r) {
  char text[512];
  int used = 0;
  for (const auto& s : r.stripes) used += s.used;
  if (!std::isfinite(r.gap_mm)) {
    std::snprintf(text, sizeof text, "no measurement: %s — %s", ToString(r.status), r.reason.c_str());
    return text;
  }
  std::snprintf(text, sizeof text, "gap %.3f mm  flush %+.3f mm  (sd %.3f / %.3f mm, %d of %zu stripes%s, %.0f mm away)  %s%s%s",
                r.gap_mm, r.flush_mm, r.gap_spread_mm, r.flush_spread_mm, used, r.stripes.size(),
                r.images_total > 1 ? (", " + std::to_string(r.images_used) + " of " + std::to_string(r.images_total) + " images").c_str() : "",
                r.distance_mm, ToString(r.status), r.verdict != gapflush::Verdict::kNone ? ", " : "",
                r.verdict != gapflush::Verdict::kNone ? ToString(r.verdict) : "");
  std::string out = text;
  if (r.status != gapflush::GapFlushStatus::kOk) out += " — " + r.reason;
  return out;
}

}  // namespace monosl::io
