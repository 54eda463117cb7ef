#include "monosl/station/capability.h"

#include <gtest/gtest.h>

namespace monosl::station {
namespace {

TEST(Capability, MatchesTheTextbookFormulas) {
  // Mean 4.02, sample σ 0.02 (values 4.00 4.02 4.04); band 4 ± 0.12.
  const Capability c = ComputeCapability({4.00, 4.02, 4.04}, 4.0, 0.12);
  EXPECT_EQ(c.count, 3);
  EXPECT_NEAR(c.mean, 4.02, 1e-12);
  EXPECT_NEAR(c.sd, 0.02, 1e-12);
  ASSERT_TRUE(c.cp && c.cpk);
  EXPECT_NEAR(*c.cp, 0.24 / 0.12, 1e-9);         // (USL − LSL) / 6σ = 2
  EXPECT_NEAR(*c.cpk, (4.12 - 4.02) / 0.06, 1e-9);  // the nearer limit, over 3σ
}

TEST(Capability, IsUnsetWithoutSpreadOrWithOneValue) {
  EXPECT_FALSE(ComputeCapability({4.0}, 4.0, 0.1).cp);
  EXPECT_FALSE(ComputeCapability({4.0, 4.0}, 4.0, 0.1).cpk);
  EXPECT_EQ(ComputeCapability({}, 4.0, 0.1).count, 0);
}

TEST(Capability, IsNegativeForAProcessCentredOutsideItsBand) {
  const Capability c = ComputeCapability({5.0, 5.1, 4.9}, 4.0, 0.2);
  ASSERT_TRUE(c.cpk);
  EXPECT_LT(*c.cpk, 0);
}

}  // namespace
}  // namespace monosl::station
