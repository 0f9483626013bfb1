// In-process CAN bus: a shared LoopbackMedium and any number of LoopbackBus
// endpoints (one per node or process role). A frame sent by one endpoint is
// delivered, in send order, to every other endpoint whose filters accept it (and to
// the sender itself only when receive_own is set), like a real bus seen through
// SocketCAN. Each endpoint has a fixed-capacity receive queue allocated once; a full
// queue drops the new frame and counts it in rx_dropped (as the kernel does).
//
// Determinism: the medium does nothing on its own. With manual_clock the medium's
// time only moves through advance(), so a single-threaded test is exactly
// reproducible, including seeded fault injection.
//
// Threads: one mutex per medium guards every endpoint and the medium state, so two
// threads may use two endpoints of the same medium (a receive() blocked on a
// condition variable wakes when another thread's send() delivers). The mutex is
// held for the whole delivery; with a handful of endpoints that is a few hundred ns.
// One endpoint object should be used by one thread at a time.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/can_filter.hpp"
#include "ilc/hal/deterministic_rng.hpp"
#include "ilc/hal/loopback_faults.hpp"

namespace ilc::hal {

class LoopbackBus;

struct LoopbackMediumOptions {
  bool fd_capable = true;        // false: the medium behaves like a classic-only interface (MTU 16)
  bool manual_clock = false;     // time moves only via advance(); timestamps come from it
  std::uint64_t fault_seed = 0x1C0FFEEULL;
  std::size_t delay_capacity = 256;  // frames that can be in flight with an injected delay
};

class LoopbackMedium {
 public:
  explicit LoopbackMedium(LoopbackMediumOptions options = {});
  LoopbackMedium(const LoopbackMedium&) = delete;
  LoopbackMedium& operator=(const LoopbackMedium&) = delete;
  ~LoopbackMedium();

  [[nodiscard]] static std::shared_ptr<LoopbackMedium> create(LoopbackMediumOptions options = {}) {
    return std::make_shared<LoopbackMedium>(options);
  }

  // Probabilistic faults on frames sent from now on; reseeding restarts the sequence.
  void set_faults(const LoopbackFaults& faults);
  void clear_faults();
  void reseed(std::uint64_t seed);

  // Link state of the whole medium (like `ip link set vcan0 down/up`): while down,
  // send() and receive() on every endpoint return LinkDown; each endpoint counts the
  // transition once in link_down_events. Blocked receivers wake up.
  void set_link_up(bool up);
  [[nodiscard]] bool link_up() const;

  // Delivers an error frame (CanFrame::error) to every endpoint whose error mask
  // selects one of its classes. Returns InvalidFrame for a non-error frame.
  Status inject_error_frame(const CanFrame& error_frame);

  // Medium time: the manual clock, or the monotonic clock.
  [[nodiscard]] Nanos now() const;
  // Manual clock only (ignored otherwise): moves time forward and delivers the
  // delayed frames that became due, in due order.
  void advance(Nanos d);

  [[nodiscard]] LoopbackMediumStatistics statistics() const;
  [[nodiscard]] std::size_t endpoint_count() const;
  [[nodiscard]] bool fd_capable() const { return options_.fd_capable; }

 private:
  friend class LoopbackBus;
  struct Delayed {
    Nanos due{};
    std::uint64_t sequence;
    LoopbackBus* sender;  // nulled when the sender detaches
    CanFrame frame;
  };

  [[nodiscard]] Nanos now_locked() const;
  void attach_locked(LoopbackBus* endpoint);
  void detach_locked(LoopbackBus* endpoint);
  void deliver_locked(const CanFrame& frame, const LoopbackBus* sender, Nanos stamp);
  void release_due_locked(Nanos now);
  [[nodiscard]] bool next_due_locked(Nanos& due) const;
  // Applies the fault plan and delivers (or delays/drops) one sent frame.
  void transmit_locked(const CanFrame& frame, LoopbackBus* sender);

  const LoopbackMediumOptions options_;
  mutable std::mutex mutex_;
  std::vector<LoopbackBus*> endpoints_;
  std::vector<Delayed> delayed_;  // capacity reserved once
  std::uint64_t delay_sequence_ = 0;
  LoopbackFaults faults_{};
  bool faults_active_ = false;
  DeterministicRng rng_;
  bool link_up_ = true;
  Nanos manual_now_{};
  LoopbackMediumStatistics stats_{};
};

struct LoopbackBusOptions {
  std::size_t queue_capacity = 256;  // receive queue length (frames)
  bool receive_own = false;          // like CAN_RAW_RECV_OWN_MSGS
  bool fd_enabled = true;            // like CAN_RAW_FD_FRAMES (effective only if the medium is FD-capable)
  std::uint32_t error_mask = error_class::kAll;  // like CAN_RAW_ERR_FILTER; 0 = no error frames
  std::uint32_t max_send_retries = 3;  // retries of an injected ENOBUFS before send() gives up
};

class LoopbackBus final : public CanBus {
 public:
  LoopbackBus(std::shared_ptr<LoopbackMedium> medium, std::string name, LoopbackBusOptions options = {});
  ~LoopbackBus();

  Status send(const CanFrame& frame) override;
  Status receive(ReceivedFrame& out, Nanos timeout) override;
  [[nodiscard]] BusStatistics statistics() const override;
  [[nodiscard]] ControllerState controller_state() const override;
  [[nodiscard]] bool fd_enabled() const override;
  [[nodiscard]] std::string_view name() const override { return name_; }

  // Acceptance filters with kernel semantics (empty = everything). More than
  // kMaxKernelFilters is InvalidArgument, as setsockopt(CAN_RAW_FILTER) would be.
  Status set_filters(std::span<const CanFilter> filters);

  // The next `attempts` transmit attempts of this endpoint fail with ENOBUFS. send()
  // retries up to max_send_retries times (counted in tx_retries) and returns
  // NoBuffers if the injected failures outlast them.
  void inject_no_buffers(std::uint32_t attempts);

  // Puts this endpoint's controller bus-off (true) or restarts it (false). Entering
  // bus-off queues a bus-off error frame to this endpoint and makes send() return
  // BusOff; restarting queues a "restarted" error frame. Other endpoints are
  // unaffected (the rest of the bus keeps working).
  void set_bus_off(bool bus_off);

  [[nodiscard]] std::size_t queued() const;
  [[nodiscard]] const std::shared_ptr<LoopbackMedium>& medium() const { return medium_; }

 private:
  friend class LoopbackMedium;
  // All below are guarded by medium_->mutex_.
  void enqueue_locked(const CanFrame& frame, Nanos stamp);
  [[nodiscard]] bool fd_enabled_locked() const;

  std::shared_ptr<LoopbackMedium> medium_;
  const std::string name_;
  const LoopbackBusOptions options_;
  std::vector<CanFilter> filters_;
  std::vector<ReceivedFrame> ring_;  // fixed capacity, allocated once
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::condition_variable ready_;
  BusStatistics stats_{};
  ControllerState state_ = ControllerState::ErrorActive;
  bool bus_off_ = false;
  std::uint32_t no_buffers_pending_ = 0;
};

}  // namespace ilc::hal
