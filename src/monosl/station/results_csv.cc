#include "monosl/station/results_csv.h"

#include <cstdio>

#include "monosl/io/status_names.h"
#include "monosl/station/iso_time.h"

namespace monosl::station {
namespace {

// A field quoted when it holds a comma, a quote or a line break; a leading
// = + - @ is prefixed with ' so a spreadsheet does not run it as a formula.
std::string Field(std::string text) {
  if (!text.empty() && (text[0] == '=' || text[0] == '+' || text[0] == '-' || text[0] == '@')) text = "'" + text;
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

std::string ResultsCsvHeader(const std::vector<CsvColumn>& columns) {
  std::string csv = "id,time,module,status,verdict,frame";
  for (const CsvColumn& c : columns) csv += "," + Field(c.module + "." + c.value);
  return csv + ",sensor_hash,software_version\r\n";
}

std::string ResultsCsvRows(const std::vector<ResultRecord>& records, const std::vector<CsvColumn>& columns) {
  std::string csv;
  for (const ResultRecord& r : records) {
    csv += std::to_string(r.id) + "," + IsoTime(r.time_ms) + "," + Field(r.module) + "," + Field(r.status) + "," + Field(io::ToString(r.verdict)) + "," +
           Field(r.frame_name);
    for (const CsvColumn& c : columns) {
      csv += ",";
      if (c.module != r.module || !r.values.is_object()) continue;
      const auto it = r.values.find(c.value);
      if (it != r.values.end() && it->is_number()) csv += Number(it->get<double>());
    }
    csv += "," + Field(r.sensor_hash) + "," + Field(r.software_version) + "\r\n";
  }
  return csv;
}

}  // namespace monosl::station
