#include "monosl/station/iso_time.h"

#include <gtest/gtest.h>

#include "monosl/testing/error_message.h"

namespace monosl::station {
namespace {

TEST(IsoTime, WritesAndReadsUtc) {
  EXPECT_EQ(IsoTime(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(IsoTime(1797400000250), "2026-12-16T05:46:40.250Z");
  EXPECT_EQ(ParseIsoTime("2026-12-16T05:46:40.250Z"), 1797400000250);
  EXPECT_EQ(ParseIsoTime("2026-12-16T05:46:40Z"), 1797400000000);
  EXPECT_EQ(ParseIsoTime("2026-12-16T05:46:40.2Z"), 1797400000200);
  EXPECT_EQ(ParseIsoTime("2026-12-16T05:46:40.250999Z"), 1797400000250);
}

TEST(IsoTime, AnOffsetFromUtcIsTakenIntoAccount) {
  EXPECT_EQ(ParseIsoTime("2026-12-16T10:46:40.250+05:00"), 1797400000250);
  EXPECT_EQ(ParseIsoTime("2026-12-16T00:16:40.250-05:30"), 1797400000250);
  EXPECT_EQ(ParseIsoTime("2026-12-16T05:46:40+00:00"), 1797400000000);
}

TEST(IsoTime, RefusesAnythingButAWholeTimeWithItsZone) {
  for (const char* bad : {"yesterday", "2026-13-01T00:00:00Z", "2026-12-16T25:00:00Z", "2026-12-16T10:60:00Z", "2026-12-16T10:00:61Z",
                          "2026-04-31T10:00:00Z", "2026-02-29T10:00:00Z", "2026-12-16T10:00:00Zjunk", "2026-12-16T10:00:00Z ",
                          "2026-12-16T10:00:00", "2026-12-16T10:00:00+5", "2026-12-16T10:00:00+15:00", "2026-12-16T10:00:00.Z",
                          "2026-12-16 10:00:00Z", "2026-1-16T10:00:00Z", ""}) {
    EXPECT_NE(testing::ErrorMessageOf([&] { ParseIsoTime(bad); }).find("since must be a time with its zone"), std::string::npos) << bad;
  }
  EXPECT_EQ(ParseIsoTime("2028-02-29T10:00:00Z"), ParseIsoTime("2028-03-01T10:00:00Z") - 86400000);  // a leap year
}

}  // namespace
}  // namespace monosl::station
