#pragma once

// Measures a stream of frames on several threads, results in frame order.
// From files or a video every frame is measured (the reading waits for the
// workers); from a camera the reading never waits: a frame that arrives
// while every worker is busy is dropped and counted, and its buffer goes
// straight back to the camera.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <utility>
#include <vector>

#include "monosl/acquire/frame_source.h"
#include "monosl/core/ordered_pipeline.h"

namespace monosl::acquire {

// When a stream ends, besides its own end.
struct StreamLimits {
  long max_frames = 0;                      // frames read; 0: no limit
  double duration_s = 0;                    // 0: no limit
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by Ctrl-C) to end the stream
};

struct StreamStats {
  size_t read = 0, measured = 0;
  uint64_t dropped_by_monosl = 0;
  std::vector<double> latencies_ms;  // from each measured frame's arrival to its result
  double seconds = 0;
};

// `prepare(item, index)` completes a frame on the reading thread (its
// laser-off image); `work` measures it on a worker; `deliver` gets the
// results in order with the frame's latency; `progress` is called on the
// reading thread after each frame. A frame that cannot be read ends the
// stream after the frames before it are delivered; the error is rethrown
// then, with `stats` complete.
template <typename Item, typename Result>
void MeasureFrames(FrameSource& source, int threads, const StreamLimits& limits, const std::function<void(Item*, size_t)>& prepare,
                   const std::function<Result(const Item&)>& work, const std::function<void(Result&&, double latency_ms)>& deliver,
                   const std::function<void(const StreamStats&)>& progress, StreamStats* stats) {
  using Clock = std::chrono::steady_clock;
  struct Timed {
    Result result;
    double latency_ms;
  };
  const std::function<Timed(const Item&)> timed_work = [&](const Item& item) {
    Result r = work(item);
    return Timed{std::move(r), std::chrono::duration<double, std::milli>(Clock::now() - item.arrived).count()};
  };
  const std::function<void(Timed&&)> timed_deliver = [&](Timed&& t) {
    stats->latencies_ms.push_back(t.latency_ms);
    ++stats->measured;
    deliver(std::move(t.result), t.latency_ms);
  };
  const auto start = Clock::now();
  OrderedRun<Item, Timed> run(timed_work, timed_deliver);
  run.Start(std::max(1, threads));
  const size_t ahead = 2 * static_cast<size_t>(std::max(1, threads));
  std::exception_ptr read_error;
  auto ended = [&] {
    if (limits.stop && *limits.stop) return true;
    if (limits.max_frames > 0 && stats->read >= static_cast<size_t>(limits.max_frames)) return true;
    return limits.duration_s > 0 && std::chrono::duration<double>(Clock::now() - start).count() >= limits.duration_s;
  };
  try {
    while (!ended()) {
      Item item;
      try {
        if (!source.Next(&item)) break;
        prepare(&item, stats->read);
      } catch (...) {
        read_error = std::current_exception();
        break;
      }
      ++stats->read;
      if (source.live() && run.pending() >= ahead) {
        ++stats->dropped_by_monosl;
      } else {
        run.Push(std::move(item));
      }
      while (run.TryDeliverNext()) {
      }
      while (!source.live() && run.pending() >= ahead) run.DeliverNext();
      stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
      progress(*stats);
    }
    while (run.pending() > 0) run.DeliverNext();
  } catch (...) {
    run.Stop();
    stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
    throw;
  }
  run.Stop();
  stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (read_error) std::rethrow_exception(read_error);
}

}  // namespace monosl::acquire
