#pragma once

// A stream of frames measured on several threads: the calling thread reads
// (decodes) the next items while `threads` workers measure the earlier ones,
// and the results are handed on in the order the items came.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace monosl {

// The state one RunOrdered call shares between its reading thread and its workers.
template <typename Item, typename Result>
class OrderedRun {
 public:
  OrderedRun(const std::function<Result(const Item&)>& work, const std::function<void(Result&&)>& deliver)
      : work_(work), deliver_(deliver) {}
  ~OrderedRun() {
    if (!workers_.empty()) Stop();
  }
  OrderedRun(const OrderedRun&) = delete;
  OrderedRun& operator=(const OrderedRun&) = delete;

  void Start(int threads) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
  }

  // Queues the next item for the workers.
  void Push(Item&& item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.emplace_back(read_++, std::move(item));
    }
    work_ready_.notify_one();
  }

  // Hands on the next result in order, waiting for it; rethrows its error.
  void DeliverNext() {
    Outcome outcome;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      result_ready_.wait(lock, [&] { return done_.count(delivered_) > 0; });
      outcome = std::move(done_[delivered_]);
      done_.erase(delivered_);
    }
    ++delivered_;
    if (outcome.error) std::rethrow_exception(outcome.error);
    deliver_(std::move(*outcome.result));
  }

  // Hands on the next result if it is ready; false (at once) if it is not.
  bool TryDeliverNext() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (read_ == delivered_ || done_.count(delivered_) == 0) return false;
    }
    DeliverNext();
    return true;
  }

  // Drops what is queued and joins the workers once they finish their items.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
      queue_.clear();
    }
    work_ready_.notify_all();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
  }

  size_t pending() const { return read_ - delivered_; }
  size_t delivered() const { return delivered_; }

 private:
  struct Outcome {
    std::optional<Result> result;
    std::exception_ptr error;
  };

  void Work() {
    for (;;) {
      std::pair<size_t, Item> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_ready_.wait(lock, [&] { return closing_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      Outcome outcome;
      try {
        outcome.result.emplace(work_(job.second));
      } catch (...) {
        outcome.error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.emplace(job.first, std::move(outcome));
      }
      result_ready_.notify_all();
    }
  }

  const std::function<Result(const Item&)>& work_;
  const std::function<void(Result&&)>& deliver_;
  std::mutex mutex_;
  std::condition_variable work_ready_, result_ready_;
  std::deque<std::pair<size_t, Item>> queue_;
  std::map<size_t, Outcome> done_;
  bool closing_ = false;
  size_t read_ = 0, delivered_ = 0;  // touched by the reading thread only
  std::vector<std::thread> workers_;
};

// `next(item)` fills the next item and returns false at the end of the
// stream; `work(item)` makes its result (on a worker thread); `deliver`
// receives the results in input order, on the calling thread. At most
// `2 × threads` items are read ahead. An exception stops the stream and is
// rethrown here once the workers have stopped: from `work`, after the
// results before the failing item; from `next`, after every item read
// before it; from `deliver`, at once. Returns the number of items delivered.
template <typename Item, typename Result>
size_t RunOrdered(int threads, const std::function<bool(Item*)>& next, const std::function<Result(const Item&)>& work,
                  const std::function<void(Result&&)>& deliver) {
  const int count = threads < 1 ? 1 : threads;
  OrderedRun<Item, Result> run(work, deliver);
  run.Start(count);
  std::exception_ptr read_error;
  try {
    const size_t ahead = 2 * static_cast<size_t>(count);
    for (;;) {
      Item item;
      bool more = false;
      try {
        more = next(&item);
      } catch (...) {
        read_error = std::current_exception();
      }
      if (!more) break;
      run.Push(std::move(item));
      while (run.pending() >= ahead) run.DeliverNext();
    }
    while (run.pending() > 0) run.DeliverNext();
  } catch (...) {
    run.Stop();
    throw;
  }
  run.Stop();
  if (read_error) std::rethrow_exception(read_error);
  return run.delivered();
}

}  // namespace monosl
