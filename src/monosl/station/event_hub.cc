#include "monosl/station/event_hub.h"

#include <cstdlib>

namespace monosl::station {

EventHub::EventHub(size_t capacity, uint64_t epoch) : capacity_(capacity), epoch_(epoch) {
  if (epoch_ == 0) {
    epoch_ = static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  }
}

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

std::optional<uint64_t> EventHub::Resume(const std::string& last_event_id) const {
  const size_t dash = last_event_id.find('-');
  if (dash == std::string::npos || last_event_id.find_first_not_of("0123456789-") != std::string::npos) return std::nullopt;
  const uint64_t epoch = std::strtoull(last_event_id.substr(0, dash).c_str(), nullptr, 10);
  const uint64_t id = std::strtoull(last_event_id.substr(dash + 1).c_str(), nullptr, 10);
  std::lock_guard<std::mutex> lock(mutex_);
  if (epoch != epoch_ || id >= next_id_) return std::nullopt;
  const uint64_t oldest = events_.empty() ? next_id_ : events_.front().id;
  if (id + 1 < oldest) return std::nullopt;  // what followed it is no longer kept
  return id;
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

std::string FormatEvent(const Event& event, uint64_t epoch) {
  return "id: " + std::to_string(epoch) + "-" + std::to_string(event.id) + "\nevent: " + event.type + "\ndata: " + event.data + "\n\n";
}

}  // namespace monosl::station
