#include "monosl/core/ordered_pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace monosl {
namespace {

// Items 0…n−1 whose work takes longer for earlier items, so that they finish out of order.
struct Stream {
  int n;
  int read = 0;
  bool Next(int* item) {
    if (read >= n) return false;
    *item = read++;
    return true;
  }
};

TEST(OrderedPipeline, DeliversEveryResultInInputOrder) {
  for (int threads : {1, 2, 4}) {
    Stream stream{40};
    std::vector<int> delivered;
    const size_t count = RunOrdered<int, int>(
        threads, [&](int* item) { return stream.Next(item); },
        [](const int& item) {
          std::this_thread::sleep_for(std::chrono::microseconds(200 * (item % 5)));
          return item * item;
        },
        [&](int&& r) { delivered.push_back(r); });
    ASSERT_EQ(count, 40u);
    ASSERT_EQ(delivered.size(), 40u);
    for (int i = 0; i < 40; ++i) EXPECT_EQ(delivered[i], i * i) << threads << " threads";
  }
}

// The first two items wait for each other: on two threads they meet at
// once, whatever the machine's load; a pipeline that ran one item at a time
// would leave the first waiting until the (generous) limit and fail.
TEST(OrderedPipeline, MeasuresOnSeveralThreadsAtOnce) {
  Stream stream{16};
  std::mutex mutex;
  std::condition_variable changed;
  int running = 0, most = 0;
  RunOrdered<int, int>(
      2, [&](int* item) { return stream.Next(item); },
      [&](const int& item) {
        std::unique_lock<std::mutex> lock(mutex);
        most = std::max(most, ++running);
        changed.notify_all();
        if (item < 2) changed.wait_for(lock, std::chrono::seconds(60), [&] { return most >= 2; });
        --running;
        return item;
      },
      [](int&&) {});
  EXPECT_EQ(most, 2);
}

TEST(OrderedPipeline, AFailingItemStopsTheStreamAfterTheOnesBeforeIt) {
  Stream stream{100};
  std::vector<int> delivered;
  auto run = [&] {
    RunOrdered<int, int>(
        2, [&](int* item) { return stream.Next(item); },
        [](const int& item) {
          if (item == 7) throw std::runtime_error("bad frame");
          return item;
        },
        [&](int&& r) { delivered.push_back(r); });
  };
  EXPECT_THROW(run(), std::runtime_error);
  ASSERT_EQ(delivered.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(delivered[i], i);
  EXPECT_LT(stream.read, 100) << "reading stopped";
}

TEST(OrderedPipeline, AnItemThatCannotBeReadEndsTheStreamAfterTheOnesRead) {
  Stream stream{100};
  std::vector<int> delivered;
  auto run = [&] {
    RunOrdered<int, int>(
        2,
        [&](int* item) {
          if (stream.read == 5) throw std::runtime_error("missing file");
          return stream.Next(item);
        },
        [](const int& item) { return item; }, [&](int&& r) { delivered.push_back(r); });
  };
  EXPECT_THROW(run(), std::runtime_error);
  EXPECT_EQ(delivered, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace monosl
