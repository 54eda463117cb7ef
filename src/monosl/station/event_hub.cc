#include "monosl/station/event_hub.h"

namespace monosl::station {

void EventHub::Publish(const std::string& type, const std::string& data) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back({next_id_++, type, data});
    if (events_.size() > capacity_) events_.pop_front();
  }
  changed_.notify_all();
}

std::vector<Event> EventHub::WaitAfter(uint64_t* last_id, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || next_id_ - 1 > *last_id; });
  std::vector<Event> out;
  if (closed_) return out;
  for (const Event& e : events_) {
    if (e.id > *last_id) out.push_back(e);
  }
  if (!out.empty()) *last_id = out.back().id;
  return out;
}

uint64_t EventHub::last_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_id_ - 1;
}

void EventHub::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventHub::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

std::string FormatEvent(const Event& event) {
  return "id: " + std::to_string(event.id) + "\nevent: " + event.type + "\ndata: " + event.data + "\n\n";
}

}  // namespace monosl::station
