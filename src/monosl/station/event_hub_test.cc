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

TEST(EventHub, WritesTheEventStreamFormat) {
  EXPECT_EQ(FormatEvent({12, "result", "{\"a\":1}"}), "id: 12\nevent: result\ndata: {\"a\":1}\n\n");
}

}  // namespace
}  // namespace monosl::station
