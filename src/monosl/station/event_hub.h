#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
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
// GET /api/events to read at its own pace. Numbers restart with the
// process, so each run has its own epoch and an event's id on the stream is
// "<epoch>-<number>": a client resuming with an id from another run, or one
// so far behind that events after its id were dropped (more than `capacity`),
// is told to load the state afresh rather than fed a gap.
class EventHub {
 public:
  // `epoch` 0: the time of construction in milliseconds.
  explicit EventHub(size_t capacity = 1024, uint64_t epoch = 0);
  void Publish(const std::string& type, const std::string& data);
  // The events after `*last_id`, waiting up to `timeout` for one; moves
  // `*last_id` on. Empty on timeout or once closed.
  std::vector<Event> WaitAfter(uint64_t* last_id, std::chrono::milliseconds timeout);
  uint64_t last_id() const;
  // The number to resume after for a client's Last-Event-ID; none when it is
  // not of this run or events after it are gone.
  std::optional<uint64_t> Resume(const std::string& last_event_id) const;
  uint64_t epoch() const { return epoch_; }
  // Wakes every waiting client for good (the server is stopping).
  void Close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Event> events_;
  size_t capacity_;
  uint64_t epoch_;
  uint64_t next_id_ = 1;
  bool closed_ = false;
};

// The event as the text/event-stream format writes it, its id qualified by the epoch.
std::string FormatEvent(const Event& event, uint64_t epoch);

}  // namespace monosl::station
