// The master's heartbeat producer on its own thread and its own bus endpoint
// (socket), as CANopen masters run it from a timer: the heartbeat says the
// master PROCESS is alive, so a slow stretch of the control thread (the runner
// configuring a controller between methods, a debug or sanitizer build, an
// emulated VM) does not make the drives stop. The control loop's own liveness
// is what the drives' RPDO timeout supervises. Boot-up first, then
// Operational at absolute deadlines t0 + k * period.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/dictionary.hpp"

namespace ilc::train {

// Acceptance filter for a send-only endpoint: an extended id the dictionary
// never uses, so the endpoint's receive queue stays empty.
inline constexpr hal::CanFilter kReceiveNothing = hal::CanFilter::extended(0x1FFFFFFF);

class HeartbeatThread {
 public:
  // `bus` is used by this thread only (its own socket / endpoint) and must outlive it.
  HeartbeatThread(hal::CanBus& bus, hal::Nanos period = hal::dict::kHeartbeatPeriod,
                  std::uint8_t node = hal::dict::kMasterNode);
  ~HeartbeatThread();  // stop()
  HeartbeatThread(const HeartbeatThread&) = delete;
  HeartbeatThread& operator=(const HeartbeatThread&) = delete;

  void start();
  void stop();
  [[nodiscard]] std::uint64_t sent() const { return sent_.load(); }
  [[nodiscard]] std::uint64_t failures() const { return failures_.load(); }

 private:
  void run();

  hal::CanBus& bus_;
  hal::Nanos period_{};
  std::uint8_t node_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> failures_{0};
  std::thread thread_;
};

}  // namespace ilc::train
