#pragma once

#include <string>
#include <vector>

#include "monosl/station/results_store.h"

namespace monosl::station {

// The records as CSV (RFC 4180): id, time, module, status, verdict, frame,
// one column per name in `value_names` (empty where a result has none), the
// sensor's hash and the software version.
std::string ResultsCsv(const std::vector<ResultRecord>& records, const std::vector<std::string>& value_names);

}  // namespace monosl::station
