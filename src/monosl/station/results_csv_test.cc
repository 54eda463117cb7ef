#include "monosl/station/results_csv.h"

#include <gtest/gtest.h>

namespace monosl::station {
namespace {

TEST(ResultsCsv, OneRowPerRecordWithAColumnPerValue) {
  ResultRecord r;
  r.id = 7;
  r.module = "door";
  r.time_ms = 1797400000250;
  r.status = "ok";
  r.verdict = "pass";
  r.frame_name = "upload:a, \"b\".png";
  r.result = {{"status", "ok"}, {"gap_mm", 4.0125}, {"flush_mm", -0.25}};
  r.sensor_hash = "ab";
  r.software_version = "1.0";
  const std::string csv = ResultsCsv({r}, {"gap_mm", "flush_mm", "slip_mm"});
  EXPECT_EQ(csv,
            "id,time,module,status,verdict,frame,gap_mm,flush_mm,slip_mm,sensor_hash,software_version\r\n"
            "7,2026-12-16T05:46:40.250Z,door,ok,pass,\"upload:a, \"\"b\"\".png\",4.0125,-0.25,,ab,1.0\r\n");
}

TEST(ResultsCsv, DefusesTextASpreadsheetWouldRunAsAFormula) {
  ResultRecord r;
  r.frame_name = "=HYPERLINK(\"x\")";
  r.result = nlohmann::json::object();
  const std::string csv = ResultsCsv({r}, {});
  EXPECT_NE(csv.find(",\"'=HYPERLINK(\"\"x\"\")\","), std::string::npos) << csv;
}

}  // namespace
}  // namespace monosl::station
