#include "monosl/acquire/range_trigger.h"

#include <gtest/gtest.h>

#include <string>

namespace monosl::acquire {
namespace {

// Feeds frames named by their index, in range where `in_range` has a '1';
// returns the groups as strings of indices, "|" between groups.
std::string Groups(RangeTrigger<int>& trigger, const std::string& in_range) {
  std::string out;
  auto add = [&](const std::vector<int>& group) {
    if (!out.empty()) out += "|";
    for (int i : group) out += std::to_string(i);
  };
  for (size_t i = 0; i < in_range.size(); ++i) {
    if (auto group = trigger.Add(static_cast<int>(i), in_range[i] == '1')) add(*group);
  }
  if (auto rest = trigger.Finish()) add(*rest);
  return out;
}

TEST(RangeTrigger, GroupsOnlyFramesInRangeAndClosesAGroupWhenTheTargetLeaves) {
  RangeTrigger<int> trigger(3, true);
  // Frames 0 and 4 see nothing; 1–3 fill a group; 5, 6 are cut short by 7; 8 is left at the end.
  EXPECT_EQ(Groups(trigger, "011101101"), "123|56|8");
  EXPECT_EQ(trigger.pending(), 0);
}

TEST(RangeTrigger, FramesOutOfRangeAloneGiveNoGroup) {
  RangeTrigger<int> trigger(2, true);
  EXPECT_EQ(Groups(trigger, "0000"), "");
}

TEST(RangeTrigger, WithoutRangeEveryFrameJoinsInGroupsOfTheSize) {
  RangeTrigger<int> trigger(2, false);
  EXPECT_EQ(Groups(trigger, "01001"), "01|23|4");
  RangeTrigger<int> each(1, false);
  EXPECT_EQ(Groups(each, "010"), "0|1|2");
}

TEST(RangeTrigger, KeepsTheFramesPendingUntilTheGroupIsComplete) {
  RangeTrigger<int> trigger(3, true);
  EXPECT_FALSE(trigger.Add(0, true));
  EXPECT_FALSE(trigger.Add(1, true));
  EXPECT_EQ(trigger.pending(), 2);
  const auto group = trigger.Add(2, true);
  ASSERT_TRUE(group);
  EXPECT_EQ(*group, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(trigger.pending(), 0);
  EXPECT_FALSE(trigger.Finish());
}

TEST(RangeTrigger, RejectsAnEmptyGroupSize) { EXPECT_THROW(RangeTrigger<int>(0, true), Error); }

}  // namespace
}  // namespace monosl::acquire
