#include "monosl/gapflush/consensus.h"

#include <gtest/gtest.h>

namespace monosl::gapflush {
namespace {

TEST(Consensus, TheLargestAgreeingSetWins) {
  const Consensus c = Agree({4.00, 4.01, 4.02, 4.50, 3.99}, {0.5, 0.51, 0.49, 0.5, 0.5}, 0.03);
  EXPECT_EQ(c.agreeing, 4);
  EXPECT_FALSE(c.used[3]);
  EXPECT_NEAR(c.gap_mm, 4.005, 1e-9);
}

TEST(Consensus, TwoThatDisagreeGiveNoAnswer) {
  const Consensus c = Agree({4.0, 4.5}, {0.5, 0.5}, 0.03);
  EXPECT_EQ(c.agreeing, 0);
}

TEST(Consensus, OneAndManyAgreeing) {
  EXPECT_EQ(Agree({4.0}, {0.5}, 0.03).agreeing, 1);
  EXPECT_EQ(Agree({}, {}, 0.03).agreeing, 0);
  std::vector<double> g(50, 2.0), f(50, -0.3);
  g[7] = 9.0;
  const Consensus c = Agree(g, f, 0.03);
  EXPECT_EQ(c.agreeing, 49);
  EXPECT_NEAR(c.gap_range_mm, 0.0, 1e-12);
}

TEST(Consensus, AllDisagreeing) {
  EXPECT_EQ(Agree({1.0, 2.0, 3.0, 4.0}, {0, 0, 0, 0}, 0.03).agreeing, 0);
}

}  // namespace
}  // namespace monosl::gapflush
