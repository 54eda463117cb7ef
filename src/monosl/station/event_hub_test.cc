#include "monosl/station/event_hub.h"

#include <gtest/gtest.h>

#include <thread>

namespace monosl::station {
namespace {

using std::chrono::milliseconds;

TEST(EventHub, EachClientReadsEveryEventAfterItsLastOnce) {
  EventHub hub;
  uint64_t a = hub.last_id(), b = hub.last_id();
  hub.Publish("result", "{\"id\":1}");
  hub.Publish("status", "{}");
  const std::vector<Event> first = hub.WaitAfter(&a, milliseconds(0));
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].type, "result");
  EXPECT_EQ(first[1].id, first[0].id + 1);
  EXPECT_TRUE(hub.WaitAfter(&a, milliseconds(10)).empty());
  EXPECT_EQ(hub.WaitAfter(&b, milliseconds(0)).size(), 2u);
}

TEST(EventHub, AWaitingClientWakesForANewEventAndOnClose) {
  EventHub hub;
  uint64_t last = hub.last_id();
  std::thread publisher([&] {
    std::this_thread::sleep_for(milliseconds(50));
    hub.Publish("result", "x");
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(hub.WaitAfter(&last, std::chrono::seconds(10)).size(), 1u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  publisher.join();
  std::thread closer([&] {
    std::this_thread::sleep_for(milliseconds(50));
    hub.Close();
  });
  EXPECT_TRUE(hub.WaitAfter(&last, std::chrono::seconds(10)).empty());
  EXPECT_TRUE(hub.closed());
  closer.join();
}

TEST(EventHub, KeepsOnlyTheNewestWhenAClientFallsBehind) {
  EventHub hub(3);
  uint64_t last = 0;
  for (int i = 0; i < 10; ++i) hub.Publish("result", std::to_string(i));
  const std::vector<Event> events = hub.WaitAfter(&last, milliseconds(0));
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events.back().data, "9");
  EXPECT_EQ(last, 10u);
}

TEST(EventHub, WritesTheEventStreamFormatWithTheEpochInTheId) {
  EXPECT_EQ(FormatEvent({12, "result", "{\"a\":1}"}, 777), "id: 777-12\nevent: result\ndata: {\"a\":1}\n\n");
}

TEST(EventHub, ResumesOnlyAnIdOfItsOwnRunWhoseFollowersItStillHas) {
  EventHub hub(3, 500);
  for (int i = 0; i < 5; ++i) hub.Publish("result", std::to_string(i));  // ids 1…5, 3…5 kept
  EXPECT_EQ(hub.Resume("500-4"), std::optional<uint64_t>(4));
  EXPECT_EQ(hub.Resume("500-2"), std::optional<uint64_t>(2));   // 3… are all there
  EXPECT_EQ(hub.Resume("500-5"), std::optional<uint64_t>(5));   // up to date
  EXPECT_FALSE(hub.Resume("500-1"));                            // 2 is gone
  EXPECT_FALSE(hub.Resume("500-6"));                            // not yet sent: from another run
  EXPECT_FALSE(hub.Resume("499-4"));                            // an earlier run of the station
  EXPECT_FALSE(hub.Resume("43"));                               // a bare number, from before epochs
  EXPECT_FALSE(hub.Resume("500-x"));
  EXPECT_FALSE(hub.Resume(""));
  EventHub later(3);
  EXPECT_GT(later.epoch(), 1'000'000'000'000u);  // milliseconds since 1970
}

}  // namespace
}  // namespace monosl::station
