// An in-image CAN bus: a medium with a manual clock and a fixed number of
// endpoints with fixed receive queues, all storage static (template sizes),
// single-threaded, no locks, no heap, no OS, nothing with a destructor (so a
// bare-metal image can place it statically without registering any). For a
// firmware image that runs the master and a simulated cell in one program
// (tools/firmware), and for its host twin.
//
//   StaticMedium<Depth, 2> medium({"master", "cell"});
//   hal::CanBus& master = medium.endpoint(0);   // StaticMedium<...>::Endpoint
//
// A frame sent by one endpoint is queued, in send order, at every other one
// (not at the sender), stamped with the medium's time; a full queue drops the
// new frame and counts it (rx_dropped), as a kernel would. There are no
// acceptance filters and no error frames. receive() never waits: nothing else
// could run meanwhile (canopen::CoSimulation does the waiting, by advancing the
// medium's clock); with nothing queued it returns kWouldBlock for a zero
// timeout and kTimeout otherwise. Classic frames only (fd_enabled() false).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "ilc/hal/can_bus.hpp"

namespace ilc::hal {

template <std::size_t Depth, std::size_t Endpoints = 2>
class StaticMedium {
  static_assert(Depth >= 1 && Endpoints >= 2, "a queue holds a frame, a bus joins two nodes");

 public:
  class Endpoint final : public CanBus {
   public:
    Status send(const CanFrame& frame) override {
      if (frame.is_error()) {
        ++stats_.tx_failures;
        return Status::kInvalidFrame;
      }
      if (frame.is_fd()) {
        ++stats_.tx_failures;
        return Status::kFdNotSupported;
      }
      ++stats_.tx_frames;
      medium_->deliver(this, frame);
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
    [[nodiscard]] std::size_t queued() const noexcept { return count_; }

   private:
    friend class StaticMedium;
    void enqueue(const CanFrame& frame, Nanos stamp) noexcept {
      if (count_ == Depth) {
        ++stats_.rx_dropped;
        return;
      }
      ring_[(head_ + count_) % Depth] = ReceivedFrame{frame, stamp};
      ++count_;
    }
    StaticMedium* medium_ = nullptr;
    std::string_view name_;
    std::array<ReceivedFrame, Depth> ring_{};
    std::size_t head_ = 0;
    std::size_t count_ = 0;
    BusStatistics stats_{};
  };

  // `names` must outlive the medium (string literals).
  explicit StaticMedium(const std::array<std::string_view, Endpoints>& names) noexcept {
    for (std::size_t i = 0; i < Endpoints; ++i) {
      endpoints_[i].medium_ = this;
      endpoints_[i].name_ = names[i];
    }
  }
  StaticMedium(const StaticMedium&) = delete;
  StaticMedium& operator=(const StaticMedium&) = delete;

  Endpoint& endpoint(std::size_t i) noexcept { return endpoints_[i < Endpoints ? i : Endpoints - 1]; }
  [[nodiscard]] Nanos now() const noexcept { return now_; }
  void advance(Nanos d) noexcept {
    if (d > 0) now_ = add_saturating(now_, d);
  }

 private:
  void deliver(const Endpoint* from, const CanFrame& frame) noexcept {
    for (Endpoint& e : endpoints_)
      if (&e != from) e.enqueue(frame, now_);
  }

  std::array<Endpoint, Endpoints> endpoints_{};
  Nanos now_ = 0;
};

}  // namespace ilc::hal
