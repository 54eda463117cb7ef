#pragma once

// Which frames of a stream make one combined measurement. A gauge measures
// every frame; the trigger gathers them, `group_size` at a time, into the
// groups that are combined and reported as one result each.
//
// With `range_only` (the "range" trigger) only frames with the target in
// range join a group, and a frame without it closes the group gathered so far
// early: an object passing the sensor gives one result from the frames that
// saw it, however few. Without it every frame joins (a group per
// `group_size` frames).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::acquire {

template <typename Item>
class RangeTrigger {
 public:
  RangeTrigger(int group_size, bool range_only) : group_size_(group_size), range_only_(range_only) {
    if (group_size < 1) throw Error("a trigger group must hold at least one frame, got " + std::to_string(group_size));
  }

  // A measured frame. Returns the group it completes: full with it, or, for a
  // frame out of range, the frames in range before it.
  std::optional<std::vector<Item>> Add(Item item, bool target_in_range) {
    const bool joins = !range_only_ || target_in_range;
    if (joins) group_.push_back(std::move(item));
    const bool full = static_cast<int>(group_.size()) >= group_size_;
    if (group_.empty() || (joins && !full)) return std::nullopt;
    return Take();
  }

  // At the end of the stream: the group begun and not yet complete, if any.
  std::optional<std::vector<Item>> Finish() {
    if (group_.empty()) return std::nullopt;
    return Take();
  }

  // Frames gathered towards the next group.
  int pending() const { return static_cast<int>(group_.size()); }

 private:
  std::vector<Item> Take() {
    std::vector<Item> group = std::move(group_);
    group_.clear();
    return group;
  }

  int group_size_;
  bool range_only_;
  std::vector<Item> group_;
};

}  // namespace monosl::acquire
