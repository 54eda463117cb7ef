#pragma once

#include <string>
#include <vector>

#include "monosl/station/results_store.h"

namespace monosl::station {

// A value column of the CSV: one module's value, headed "module.value", so
// that modules whose values share a name (a gap & flush result's
// distance_mm and a surface's) never share a column.
struct CsvColumn {
  std::string module, value;
};

// The CSV (RFC 4180) of results: its header line, then rows of id, time,
// module, status, verdict, frame, one field per column (empty unless the
// result is of that column's module and has the value), the sensor's hash
// and the software version. Rows read `values`, filled in.
std::string ResultsCsvHeader(const std::vector<CsvColumn>& columns);
std::string ResultsCsvRows(const std::vector<ResultRecord>& records, const std::vector<CsvColumn>& columns);

}  // namespace monosl::station
