// The CANopen master and a simulated slave cell co-simulated in one thread over
// a medium with a manual clock (co_simulation.hpp): the middle that the
// in-process cell (sim::InProcessCell, on hal::LoopbackMedium) and the
// firmware rig (tools/firmware, on the in-image hal::StaticMedium) share, so
// both are wired the same way and run on one time base, the medium's: the
// cell's clock (MediumClock) and the master's (CoSimulation::Clock) both read
// and advance the medium's clock, never a clock of their own.
//
// The caller owns the medium, its two endpoints (the master's and the cell's)
// and the plant, and sets the endpoints' filters. This holds, constructed in
// this order: the cell's clock on the medium, the cell's SYNC-driven loop
// (SlaveCellLoop, tick margin 0: the co-simulation never lets it wait), the
// co-simulation (its Bus wraps the master's endpoint, its Clock is the
// master's clock), then the master's side: canopen::Master, the process image,
// CellHardware (the cycle executor's hardware) and a loop::ClockTrigger.
//
// Hooks: what the co-simulation's peer does around the cell loop,
//   std::uint64_t service(Slaves&)   (the cell loop's service, and anything
//                                     else that runs with the cell)
//   Nanos next_timer(const Slaves&) const
// The in-process cell adds a killed cell, a disturbance and the log tap there;
// the firmware rig runs the loop alone (CellLoopOnly, as a type per profile).
//
// Cameras (1 or 2): the cell's cameras, on both sides: the SlaveCell runs that
// many camera slaves, CellHardware and the image take that many cameras'
// features. The master's configuration must collect as many
// (MasterConfig::cell(world, Cameras)).
//
// Portable: no heap, no exceptions; the firmware images build it.
#pragma once

#include <cstdint>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/co_simulation.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/canopen/medium_clock.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/hal/can_bus.hpp"
#include "ilc/loop/clock_trigger.hpp"

namespace ilc::canopen {

// The default Hooks: the peer is the cell loop and nothing else.
struct CellLoopOnly {
  template <typename Slaves>
  std::uint64_t service(Slaves& s) noexcept {
    return s.service();
  }
  template <typename Slaves>
  [[nodiscard]] hal::Nanos next_timer(const Slaves& s) const noexcept {
    return s.next_timer();
  }
};

template <typename Medium, typename Plant, std::uint32_t Bins = 1000, typename Hooks = CellLoopOnly,
          std::size_t Cameras = 1>
class CoSimulatedCell {
 public:
  using MediumClock = canopen::MediumClock<Medium>;
  using Slaves = SlaveCellLoop<Plant, MediumClock, Bins, Cameras>;
  // The co-simulation's peer: the hooks around the cell loop.
  struct Peer {
    CoSimulatedCell* owner;
    std::uint64_t service() noexcept { return owner->hooks_.service(owner->slaves_); }
    [[nodiscard]] hal::Nanos next_timer() const noexcept { return owner->hooks_.next_timer(owner->slaves_); }
  };
  using CoSim = CoSimulation<Medium, Peer>;
  using Clock = typename CoSim::Clock;
  using Hardware = CellHardware<Clock, Cameras>;
  using Image = typename Hardware::Image;
  using Trigger = loop::ClockTrigger<Clock>;

  CoSimulatedCell(Medium& medium, hal::CanBus& master_endpoint, hal::CanBus& cell_endpoint, Plant& plant,
                  const MasterConfig& master, const CellConfig& cell, const SlaveCellConfig& slaves,
                  Hooks hooks = {}) noexcept
      : medium_clock_{&medium},
        slaves_(plant, cell_endpoint, medium_clock_, slaves, 0),
        hooks_(hooks),
        cosim_(medium, peer_),
        bus_(cosim_, master_endpoint),
        clock_(cosim_),
        master_(bus_, master),
        hardware_(master_, clock_, image_, cell),
        trigger_(clock_) {}
  CoSimulatedCell(const CoSimulatedCell&) = delete;
  CoSimulatedCell& operator=(const CoSimulatedCell&) = delete;

  // The cell's side.
  Slaves& slaves() noexcept { return slaves_; }
  [[nodiscard]] const Slaves& slaves() const noexcept { return slaves_; }
  // The master's side.
  Clock& clock() noexcept { return clock_; }
  Master& master() noexcept { return master_; }
  [[nodiscard]] const Master& master() const noexcept { return master_; }
  Image& image() noexcept { return image_; }
  Hardware& hardware() noexcept { return hardware_; }
  Trigger& trigger() noexcept { return trigger_; }

 private:
  MediumClock medium_clock_;
  Slaves slaves_;
  Peer peer_{this};
  [[no_unique_address]] Hooks hooks_;
  CoSim cosim_;
  typename CoSim::Bus bus_;
  Clock clock_;
  Master master_;
  Image image_{};
  Hardware hardware_;
  Trigger trigger_;
};

}  // namespace ilc::canopen
