#include "monosl/station/connection_threads.h"

#include <chrono>
#include <thread>

namespace monosl::station {
namespace {

constexpr std::chrono::seconds kIdleLife{30};  // an idle thread waits this long for a connection

}  // namespace

ConnectionThreads::ConnectionThreads(size_t max_threads) : max_threads_(max_threads == 0 ? 1 : max_threads) {}

ConnectionThreads::~ConnectionThreads() { shutdown(); }

void ConnectionThreads::enqueue(std::function<void()> connection) {
  std::lock_guard<std::mutex> lock(mutex_);
  queued_.push_back(std::move(connection));
  if (idle_ >= queued_.size() || threads_ >= max_threads_) {
    work_.notify_one();
    return;
  }
  ++threads_;
  std::thread(&ConnectionThreads::Work, this).detach();  // shutdown waits for it
}

void ConnectionThreads::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    ++idle_;
    work_.wait_for(lock, kIdleLife, [this] { return !queued_.empty() || shutting_down_; });
    --idle_;
    if (queued_.empty()) {  // idle too long, or shutting down with nothing left
      --threads_;
      ended_.notify_all();
      return;
    }
    std::function<void()> connection = std::move(queued_.front());
    queued_.pop_front();
    lock.unlock();
    connection();
    lock.lock();
  }
}

void ConnectionThreads::shutdown() {
  std::unique_lock<std::mutex> lock(mutex_);
  shutting_down_ = true;
  work_.notify_all();
  ended_.wait(lock, [this] { return threads_ == 0; });
}

size_t ConnectionThreads::threads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return threads_;
}

}  // namespace monosl::station
