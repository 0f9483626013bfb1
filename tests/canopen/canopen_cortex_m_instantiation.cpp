// The CANopen layer on a bare-metal Cortex-M4F, compiled by canopen_headers_cortex_m4
// (tests/cross/compile_bare_metal_headers.cmake) with arm-none-eabi-g++ -fno-exceptions
// -fno-rtti: the master behind the cell hardware and the simulated cell's slaves over the
// in-image bus, in a co-simulation, placed statically. The object must not reference the
// heap, the exception runtime or libatomic (checked with nm). (The firmware example links and
// runs the same parts; this check covers every header on its own.)
#include <cstdint>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/hal/static_bus.hpp"
#include "ilc/canopen/slave_cell_loop.hpp"
#include "ilc/canopen/co_simulation.hpp"
#include "ilc/canopen/medium_clock.hpp"
#include "ilc/sim/polynomial_servo_plant.hpp"

namespace fw {

using Medium = ilc::hal::StaticMedium<16, 2>;
using MediumClock = canopen::MediumClock<Medium>;
using Cell = canopen::SlaveCellLoop<ilc::sim::PolynomialServoPlant, MediumClock, 8>;
struct Peer {
  Cell* cell;
  std::uint64_t service() noexcept { return cell->service(); }
  ilc::loop::Nanos next_timer() const noexcept { return cell->next_timer(); }
};
using CoSim = canopen::CoSimulation<Medium, Peer>;

Medium medium({"master", "cell"});
MediumClock medium_clock{&medium};
ilc::sim::PolynomialServoPlant plant;
Cell cell(plant, medium.endpoint(1), medium_clock, canopen::SlaveCellConfig{.world_node = false}, 0);
Peer peer{&cell};
CoSim cosim(medium, peer);
CoSim::Bus bus(cosim, medium.endpoint(0));
CoSim::Clock clock(cosim);
ilc::canopen::Master master(bus, ilc::canopen::MasterConfig::cell(false));
ilc::canopen::CellImage image;
ilc::canopen::CellHardware<CoSim::Clock> hardware(master, clock, image, ilc::canopen::CellConfig{});

}  // namespace fw

extern "C" int fw_canopen_cycle() {
  if (!fw::hardware.bring_up()) return -1;
  if (fw::hardware.read(0, 0) != ilc::loop::HardwareStatus::kOk) return -2;
  fw::image.command.fill(0.1);
  if (fw::hardware.write(0, 0) != ilc::loop::HardwareStatus::kOk) return -3;
  return static_cast<int>(fw::master.counters().syncs_sent);
}
