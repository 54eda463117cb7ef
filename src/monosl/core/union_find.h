#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

namespace monosl {

// Disjoint sets of the elements 0 … size() − 1 (union–find with path halving).
// The root of a set is always its smallest element, so labels taken from
// Find() do not depend on the order of the joins.
class UnionFind {
 public:
  explicit UnionFind(int count = 0) : parent_(count) { std::iota(parent_.begin(), parent_.end(), 0); }

  // A new element in a set of its own; returns it.
  int Add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }
  // The smallest element of a's set.
  int Find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  int size() const { return static_cast<int>(parent_.size()); }

 private:
  std::vector<int> parent_;
};

}  // namespace monosl
