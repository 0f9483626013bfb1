// The master and the simulated cell in one thread, deterministically: a
// co-simulation on a bus medium with a manual clock (hal::LoopbackMedium with
// manual_clock, or the in-image hal::StaticMedium). Time moves only when the
// master waits: whenever the master's side of the bus would block, the cell
// (the Peer) handles everything queued for it first, and then the medium's
// clock jumps to the next instant either side has something to do. So the
// master's real code - its waits for replies and its sleeps to the next
// release - runs unchanged, the cell answers each SYNC at the instant it was
// sent, and a run shows the real cycle's spacing (20 ms SYNCs, 50 ms
// heartbeats) in its log while it takes only the computation's time.
//
//   Medium: Nanos now() const; void advance(Nanos)
//   Peer:   std::uint64_t service() (non-blocking: all it has queued and its
//           due timers, e.g. SlaveCellLoop::service); Nanos next_timer() const
//
// CoSimulation::Clock is the master's clock (now, sleep_until), and
// CoSimulation::Bus the master's CanBus, wrapping its endpoint on the medium.
#pragma once

#include "ilc/hal/can_bus.hpp"
#include "ilc/hal/time.hpp"

namespace ilc::canopen {

template <typename Medium, typename Peer>
class CoSimulation {
 public:
  CoSimulation(Medium& medium, Peer& peer) noexcept : medium_(medium), peer_(peer) {}

  // The master's clock.
  class Clock {
   public:
    explicit Clock(CoSimulation& sim) noexcept : sim_(sim) {}
    hal::Nanos now() noexcept { return sim_.medium_.now(); }
    // Runs the peer until `t`, then returns at `t`.
    bool sleep_until(hal::Nanos t) noexcept {
      for (;;) {
        (void)sim_.peer_.service();
        const hal::Nanos n = sim_.medium_.now();
        if (n >= t) return true;
        hal::Nanos wake = sim_.peer_.next_timer();
        if (wake > t || wake <= n) wake = t;
        sim_.medium_.advance(wake - n);
      }
    }

   private:
    CoSimulation& sim_;
  };

  // The master's bus: its endpoint on the medium, whose waits run the peer.
  class Bus final : public hal::CanBus {
   public:
    Bus(CoSimulation& sim, hal::CanBus& endpoint) noexcept : sim_(sim), inner_(endpoint) {}
    // The frame is queued at the peer with the send time; the peer handles it
    // before time moves on (the master's next wait), at that same instant.
    hal::Status send(const hal::CanFrame& frame) override { return inner_.send(frame); }
    hal::Status receive(hal::ReceivedFrame& out, hal::Nanos timeout) override {
      const hal::Nanos deadline = hal::add_saturating(sim_.medium_.now(), timeout > 0 ? timeout : 0);
      for (;;) {
        hal::Status s = inner_.receive(out, 0);
        if (s != hal::Status::kWouldBlock) return s;
        (void)sim_.peer_.service();
        s = inner_.receive(out, 0);
        if (s != hal::Status::kWouldBlock) return s;
        if (timeout <= 0) return hal::Status::kWouldBlock;
        const hal::Nanos n = sim_.medium_.now();
        if (n >= deadline) return hal::Status::kTimeout;
        hal::Nanos wake = sim_.peer_.next_timer();
        if (wake > deadline || wake <= n) wake = deadline;
        sim_.medium_.advance(wake - n);
      }
    }
    [[nodiscard]] hal::BusStatistics statistics() const override { return inner_.statistics(); }
    [[nodiscard]] hal::ControllerState controller_state() const override { return inner_.controller_state(); }
    [[nodiscard]] bool fd_enabled() const override { return inner_.fd_enabled(); }
    [[nodiscard]] std::string_view name() const override { return inner_.name(); }

   private:
    CoSimulation& sim_;
    hal::CanBus& inner_;
  };

  Medium& medium() noexcept { return medium_; }
  Peer& peer() noexcept { return peer_; }

 private:
  Medium& medium_;
  Peer& peer_;
};

}  // namespace ilc::canopen
