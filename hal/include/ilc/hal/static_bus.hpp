// An in-image CAN bus: a medium with a manual clock and endpoints with fixed
// receive queues, all storage static (template sizes), single-threaded, no
// locks, no heap, no OS. For a firmware image that runs the master and a
// simulated cell in one program (tools/firmware), and for its host twin.
//
//   StaticMedium<Depth> medium;                 // up to kMaxEndpoints endpoints
//   StaticBus<Depth> master(medium, "master"), cell(medium, "cell");
//
// A frame sent by one endpoint is queued, in send order, at every other one
// (not at the sender), stamped with the medium's time; a full queue drops the
// new frame and counts it (rx_dropped), as a kernel would. There are no
// acceptance filters and no error frames. receive() never waits: nothing else
// could run meanwhile (sim::CoSimulation does the waiting, by advancing the
// medium's clock); with nothing queued it returns kWouldBlock for a zero
// timeout and kTimeout otherwise. Classic frames only (fd_enabled() false).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "ilc/hal/can_bus.hpp"

namespace ilc::hal {

template <std::size_t Depth>
class StaticBus;

template <std::size_t Depth>
class StaticMedium {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;

  StaticMedium() = default;
  StaticMedium(const StaticMedium&) = delete;
  StaticMedium& operator=(const StaticMedium&) = delete;

  [[nodiscard]] Nanos now() const noexcept { return now_; }
  void advance(Nanos d) noexcept {
    if (d > 0) now_ = add_saturating(now_, d);
  }

 private:
  friend class StaticBus<Depth>;
  bool attach(StaticBus<Depth>* e) noexcept {
    for (auto*& slot : endpoints_)
      if (slot == nullptr) {
        slot = e;
        return true;
      }
    return false;
  }
  void detach(StaticBus<Depth>* e) noexcept {
    for (auto*& slot : endpoints_)
      if (slot == e) slot = nullptr;
  }
  void deliver(const StaticBus<Depth>* from, const CanFrame& frame) noexcept {
    for (StaticBus<Depth>* e : endpoints_)
      if (e != nullptr && e != from) e->enqueue(frame, now_);
  }

  std::array<StaticBus<Depth>*, kMaxEndpoints> endpoints_{};
  Nanos now_ = 0;
};

template <std::size_t Depth>
class StaticBus final : public CanBus {
  static_assert(Depth >= 1, "a queue holds at least one frame");

 public:
  // `name` must outlive the endpoint (a string literal). attached() is false
  // when the medium already has kMaxEndpoints endpoints.
  StaticBus(StaticMedium<Depth>& medium, std::string_view name) noexcept : medium_(medium), name_(name) {
    attached_ = medium_.attach(this);
  }
  ~StaticBus() { medium_.detach(this); }

  Status send(const CanFrame& frame) override {
    if (!attached_ || frame.is_error()) {
      ++stats_.tx_failures;
      return attached_ ? Status::kInvalidFrame : Status::kNotOpen;
    }
    if (frame.is_fd()) {
      ++stats_.tx_failures;
      return Status::kFdNotSupported;
    }
    ++stats_.tx_frames;
    medium_.deliver(this, frame);
    return Status::kOk;
  }

  Status receive(ReceivedFrame& out, Nanos timeout) override {
    if (count_ == 0) return timeout > 0 ? Status::kTimeout : Status::kWouldBlock;
    out = ring_[head_];
    head_ = (head_ + 1) % Depth;
    --count_;
    ++stats_.rx_frames;
    return Status::kOk;
  }

  [[nodiscard]] BusStatistics statistics() const override { return stats_; }
  [[nodiscard]] ControllerState controller_state() const override { return ControllerState::ErrorActive; }
  [[nodiscard]] bool fd_enabled() const override { return false; }
  [[nodiscard]] std::string_view name() const override { return name_; }

  [[nodiscard]] bool attached() const noexcept { return attached_; }
  [[nodiscard]] std::size_t queued() const noexcept { return count_; }

 private:
  friend class StaticMedium<Depth>;
  void enqueue(const CanFrame& frame, Nanos stamp) noexcept {
    if (count_ == Depth) {
      ++stats_.rx_dropped;
      return;
    }
    ring_[(head_ + count_) % Depth] = ReceivedFrame{frame, stamp};
    ++count_;
  }

  StaticMedium<Depth>& medium_;
  std::string_view name_;
  bool attached_ = false;
  std::array<ReceivedFrame, Depth> ring_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  BusStatistics stats_{};
};

}  // namespace ilc::hal
