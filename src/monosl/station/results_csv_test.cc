#include "monosl/station/results_csv.h"

#include <gtest/gtest.h>

namespace monosl::station {
namespace {

TEST(ResultsCsv, OneRowPerRecordWithAColumnPerModuleValue) {
  ResultRecord r;
  r.id = 7;
  r.module = "door";
  r.time_ms = 1797400000250;
  r.status = "ok";
  r.verdict = gapflush::Verdict::kPass;
  r.frame_name = "upload:a, \"b\".png";
  // The gap & flush result has a distance_mm of its own (the sensor's standoff): not a value of the module.
  r.result = {{"status", "ok"}, {"gap_mm", 4.0125}, {"flush_mm", -0.25}, {"distance_mm", 220}};
  r.values = {{"gap_mm", 4.0125}, {"flush_mm", -0.25}};
  r.sensor_hash = "ab";
  r.software_version = "1.0";
  ResultRecord panel;
  panel.id = 8;
  panel.module = "panel";
  panel.values = {{"distance_mm", 231.5}};
  const std::vector<CsvColumn> columns = {{"door", "gap_mm"}, {"door", "flush_mm"}, {"panel", "distance_mm"}};
  EXPECT_EQ(ResultsCsvHeader(columns) + ResultsCsvRows({r, panel}, columns),
            "id,time,module,status,verdict,frame,door.gap_mm,door.flush_mm,panel.distance_mm,sensor_hash,software_version\r\n"
            "7,2026-12-16T05:46:40.250Z,door,ok,pass,\"upload:a, \"\"b\"\".png\",4.0125,-0.25,,ab,1.0\r\n"
            "8,1970-01-01T00:00:00.000Z,panel,,none,,,,231.5,,\r\n");
}

TEST(ResultsCsv, DefusesTextASpreadsheetWouldRunAsAFormula) {
  ResultRecord r;
  r.frame_name = "=HYPERLINK(\"x\")";
  r.result = nlohmann::json::object();
  const std::string csv = ResultsCsvRows({r}, {});
  EXPECT_NE(csv.find(",\"'=HYPERLINK(\"\"x\"\")\","), std::string::npos) << csv;
}

}  // namespace
}  // namespace monosl::station
