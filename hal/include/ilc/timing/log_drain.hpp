// The consumer side of the loop's log ring: a non-real-time thread that pops
// records and hands them to a sink (write a CSV line, update a display, ...).
//
// The loop never signals this thread (a condition variable would need a
// mutex the loop could block on): the drain polls, sleeping `poll` between
// empty rounds. The ring must be large enough for the records of one poll
// interval plus the sink's worst stall; what does not fit is counted by the
// ring's drop counter, never waited for.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <utility>

namespace ilc::timing {

template <typename Ring, typename Sink>
class LogDrain {
 public:
  using Record = typename Ring::value_type;

  LogDrain(Ring& ring, Sink sink, std::chrono::microseconds poll = std::chrono::microseconds(2000))
      : ring_(ring), sink_(std::move(sink)), poll_(poll) {}
  LogDrain(const LogDrain&) = delete;
  LogDrain& operator=(const LogDrain&) = delete;
  ~LogDrain() { stop(); }

  void start() {
    if (thread_.joinable()) return;
    running_.store(true, std::memory_order_release);
    thread_ = std::thread([this] { drain_loop(); });
  }

  // Stops the thread after a last full drain of the ring.
  void stop() {
    if (!thread_.joinable()) return;
    running_.store(false, std::memory_order_release);
    thread_.join();
  }

  std::uint64_t drained() const noexcept { return drained_.load(std::memory_order_acquire); }

 private:
  void drain_loop() {
    Record r;
    for (;;) {
      const bool keep_going = running_.load(std::memory_order_acquire);
      bool any = false;
      while (ring_.pop(r)) {
        sink_(r);
        drained_.store(drained_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
        any = true;
      }
      if (!keep_going) return;  // the ring was emptied after the stop was seen
      if (!any) std::this_thread::sleep_for(poll_);
    }
  }

  Ring& ring_;
  Sink sink_;
  std::chrono::microseconds poll_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> drained_{0};
  std::thread thread_;
};

}  // namespace ilc::timing
