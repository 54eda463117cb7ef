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
  EXPECT_NE(testing::ErrorMessageOf([] { ParseIsoTime("yesterday"); }).find("since must be a UTC time"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { ParseIsoTime("2026-13-01T00:00:00Z"); }).find("since must be"), std::string::npos);
}

}  // namespace
}  // namespace monosl::station
