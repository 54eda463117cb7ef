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
  struct Outcome {
    std::optional<Result> result;
    std::exception_ptr error;
  };
  std::mutex mutex;
  std::condition_variable work_ready, result_ready;
  std::deque<std::pair<size_t, Item>> queue;
  std::map<size_t, Outcome> done;
  bool closing = false;

  auto worker = [&] {
    for (;;) {
      std::pair<size_t, Item> job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        work_ready.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
      }
      Outcome outcome;
      try {
        outcome.result.emplace(work(job.second));
      } catch (...) {
        outcome.error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace(job.first, std::move(outcome));
      }
      result_ready.notify_all();
    }
  };
  const int count = threads < 1 ? 1 : threads;
  std::vector<std::thread> workers;
  for (int i = 0; i < count; ++i) workers.emplace_back(worker);
  auto stop = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
      queue.clear();
    }
    work_ready.notify_all();
    for (std::thread& t : workers) t.join();
  };

  size_t read = 0, delivered = 0;
  // Hands on the next result in order, waiting for it.
  auto deliver_next = [&] {
    Outcome outcome;
    {
      std::unique_lock<std::mutex> lock(mutex);
      result_ready.wait(lock, [&] { return done.count(delivered) > 0; });
      outcome = std::move(done[delivered]);
      done.erase(delivered);
    }
    ++delivered;
    if (outcome.error) std::rethrow_exception(outcome.error);
    deliver(std::move(*outcome.result));
  };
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
      {
        std::lock_guard<std::mutex> lock(mutex);
        queue.emplace_back(read++, std::move(item));
      }
      work_ready.notify_one();
      while (read - delivered >= ahead) deliver_next();
    }
    while (delivered < read) deliver_next();
  } catch (...) {
    stop();
    throw;
  }
  stop();
  if (read_error) std::rethrow_exception(read_error);
  return delivered;
}

}  // namespace monosl
