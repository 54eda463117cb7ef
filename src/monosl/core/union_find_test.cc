#include "monosl/core/union_find.h"

#include <gtest/gtest.h>

namespace monosl {
namespace {

TEST(UnionFind, JoinsSetsAndNamesEachByItsSmallestElement) {
  UnionFind sets(6);
  sets.Join(4, 2);
  sets.Join(5, 4);
  sets.Join(3, 1);
  EXPECT_EQ(sets.Find(5), 2);
  EXPECT_EQ(sets.Find(4), 2);
  EXPECT_EQ(sets.Find(2), 2);
  EXPECT_EQ(sets.Find(3), 1);
  EXPECT_EQ(sets.Find(0), 0);
  sets.Join(5, 3);  // the two sets merge under 1
  for (int a : {1, 2, 3, 4, 5}) EXPECT_EQ(sets.Find(a), 1);
  EXPECT_EQ(sets.Find(0), 0);
}

TEST(UnionFind, GrowsOneElementAtATime) {
  UnionFind sets;
  EXPECT_EQ(sets.size(), 0);
  EXPECT_EQ(sets.Add(), 0);
  EXPECT_EQ(sets.Add(), 1);
  EXPECT_EQ(sets.Add(), 2);
  sets.Join(2, 1);
  EXPECT_EQ(sets.size(), 3);
  EXPECT_EQ(sets.Find(2), 1);
  EXPECT_EQ(sets.Find(0), 0);
}

TEST(UnionFind, LongChainsStayCorrect) {
  // Joined from the far end: every element ends in the set of 0.
  UnionFind sets(10000);
  for (int a = 9999; a > 0; --a) sets.Join(a, a - 1);
  EXPECT_EQ(sets.Find(9999), 0);
  EXPECT_EQ(sets.Find(5000), 0);
}

}  // namespace
}  // namespace monosl
