#include "monosl/station/connection_threads.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace monosl::station {
namespace {

// Connections that all hold their thread until every one of them has
// started: a fixed pool smaller than their number would never get there.
TEST(ConnectionThreads, RunsAsManyHeldConnectionsAtOnceAsComeUpToItsLimit) {
  constexpr int kHeld = 200;
  std::mutex mutex;
  std::condition_variable all_started;
  int started = 0;
  bool released = false;
  {
    ConnectionThreads threads(512);
    for (int i = 0; i < kHeld; ++i) {
      threads.enqueue([&] {
        std::unique_lock<std::mutex> lock(mutex);
        ++started;
        all_started.notify_all();
        all_started.wait(lock, [&] { return released; });
      });
    }
    std::unique_lock<std::mutex> lock(mutex);
    const bool all = all_started.wait_for(lock, std::chrono::seconds(60), [&] { return started == kHeld; });
    released = true;
    all_started.notify_all();
    lock.unlock();
    EXPECT_TRUE(all) << started << " of " << kHeld << " held connections ran";
    EXPECT_LE(threads.threads(), 512u);
    threads.shutdown();
    EXPECT_EQ(threads.threads(), 0u);
  }
}

TEST(ConnectionThreads, BeyondItsLimitAConnectionWaitsForAThread) {
  std::atomic<int> done{0};
  ConnectionThreads threads(2);
  for (int i = 0; i < 20; ++i) threads.enqueue([&] { ++done; });
  threads.shutdown();  // runs what is queued first
  EXPECT_EQ(done, 20);
  EXPECT_EQ(threads.threads(), 0u);
}

}  // namespace
}  // namespace monosl::station
