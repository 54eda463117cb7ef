#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace monosl::station {

// One server-sent event.
struct Event {
  uint64_t id = 0;
  std::string type;  // "result", "status"
  std::string data;  // one line of JSON
};

// The events of the last while, numbered, for every client of
// GET /api/events to read at its own pace. A client that falls more than
// `capacity` events behind misses the oldest (it can read them from the
// store by id).
class EventHub {
 public:
  explicit EventHub(size_t capacity = 1024) : capacity_(capacity) {}
  void Publish(const std::string& type, const std::string& data);
  // The events after `*last_id`, waiting up to `timeout` for one; moves
  // `*last_id` on. Empty on timeout or once closed.
  std::vector<Event> WaitAfter(uint64_t* last_id, std::chrono::milliseconds timeout);
  uint64_t last_id() const;
  // Wakes every waiting client for good (the server is stopping).
  void Close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Event> events_;
  size_t capacity_;
  uint64_t next_id_ = 1;
  bool closed_ = false;
};

// The event as the text/event-stream format writes it.
std::string FormatEvent(const Event& event);

}  // namespace monosl::station
