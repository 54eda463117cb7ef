#include "monosl/stripe/identity_ranking.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "monosl/stripe/identity_tuning.h"

namespace monosl::stripe::identity {
namespace {

// Chains whose rank from the top differs from their rank from the bottom:
// they take the rank of the chain whose course they continue, or are deferred.
void DeferOpenRanks(std::vector<Shape>& s, const std::vector<std::vector<int>>& below) {
  const int n = static_cast<int>(s.size());
  std::vector<int> height(n, -1);
  std::function<int(int)> height_of = [&](int a) {
    if (height[a] >= 0) return height[a];
    int h = 0;
    for (int b : below[a]) h = std::max(h, height_of(b) + 1);
    return height[a] = h;
  };
  std::map<int, int> depth;
  for (int a = 0; a < n; ++a)
    if (s[a].stripe) depth[s[a].cluster] = std::max(depth[s[a].cluster], s[a].rank + 1);
  std::vector<int> from_bottom(n, 0);
  for (int a = 0; a < n; ++a)
    if (s[a].stripe) from_bottom[a] = depth[s[a].cluster] - 1 - height_of(a);
  for (int a = 0; a < n; ++a) {
    if (!s[a].stripe || from_bottom[a] == s[a].rank) continue;
    // The chain whose course this one continues (or is continued by), of a settled rank.
    int same = -1;
    double nearest = 1e300;
    for (int b = 0; b < n; ++b) {
      if (b == a || !s[b].stripe || s[b].cluster != s[a].cluster || Overlapping(s[a], s[b]) || from_bottom[b] != s[b].rank) continue;
      const bool after = s[b].along0 >= s[a].along0;
      const double junction = after ? 0.5 * (s[a].along1 + s[b].along0) : 0.5 * (s[b].along1 + s[a].along0);
      const double offset = std::abs(s[a].AcrossAt(junction) - s[b].AcrossAt(junction));
      if (offset < nearest && s[b].rank >= s[a].rank && s[b].rank <= from_bottom[a]) {
        nearest = offset;
        same = b;
      }
    }
    if (same >= 0 && nearest <= kSameLinePx) {
      s[a].rank = s[same].rank;
    } else {
      s[a].stripe = false;
      s[a].deferred = true;
    }
  }
}

}  // namespace

void Rank(std::vector<Shape>& s, double same_course_px) {
  const int n = static_cast<int>(s.size());
  for (bool again = true; again;) {
    again = false;
    std::vector<std::vector<int>> below(n);
    std::vector<int> incoming(n, 0);
    std::map<int, std::vector<int>> members;  // cluster → its stripes
    for (int a = 0; a < n; ++a)
      if (s[a].stripe) members[s[a].cluster].push_back(a);
    for (const auto& [cluster, m] : members)
      for (int a : m)
        for (int b : m) {
          if (a == b || !Overlapping(s[a], s[b])) continue;
          if (AcrossDifference(s[a], s[b]) > same_course_px) {
            below[a].push_back(b);
            ++incoming[b];
          }
        }
    std::vector<int> ready;
    for (int a = 0; a < n; ++a) {
      s[a].rank = 0;
      if (s[a].stripe && incoming[a] == 0) ready.push_back(a);
    }
    while (!ready.empty()) {
      const int a = ready.back();
      ready.pop_back();
      for (int b : below[a]) {
        s[b].rank = std::max(s[b].rank, s[a].rank + 1);
        if (--incoming[b] == 0) ready.push_back(b);
      }
    }
    int faintest = -1;
    for (int a = 0; a < n; ++a) {
      if (s[a].stripe && incoming[a] > 0 && (faintest < 0 || s[a].intensity < s[faintest].intensity)) faintest = a;
    }
    if (faintest >= 0) {
      s[faintest].stripe = false;
      again = true;
      continue;
    }
    DeferOpenRanks(s, below);
  }
}

}  // namespace monosl::stripe::identity
