#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace monosl::station {

// cpp-httplib's task queue, one thread per open connection: a thread is
// made when none is idle, up to `max_threads` at once (beyond, connections
// wait their turn), and an idle one ends after a while. A fixed pool lets a
// few dozen clients that hold their connections (event streams, stalled
// uploads) starve everyone else.
class ConnectionThreads : public httplib::TaskQueue {
 public:
  explicit ConnectionThreads(size_t max_threads);
  ~ConnectionThreads() override;
  void enqueue(std::function<void()> connection) override;
  // Runs what is queued, then waits for every thread to end.
  void shutdown() override;
  size_t threads() const;

 private:
  void Work();

  mutable std::mutex mutex_;
  std::condition_variable work_, ended_;
  std::deque<std::function<void()>> queued_;
  size_t max_threads_, threads_ = 0, idle_ = 0;
  bool shutting_down_ = false;
};

}  // namespace monosl::station
