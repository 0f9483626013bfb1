// The CANopen layer on a bare-metal Cortex-M4F, compiled by canopen_headers_cortex_m4
// (tests/cross/compile_bare_metal_headers.cmake) with arm-none-eabi-g++ -fno-exceptions
// -fno-rtti: the master behind the cell hardware and the simulated cell's slaves over the
// in-image bus, in a co-simulation (canopen::CoSimulatedCell, as the firmware rig wires it),
// placed statically. The object must not reference the heap, the exception runtime or
// libatomic (checked with nm). (The firmware example links and runs the same parts; this check
// covers every header on its own.)
#include <cstdint>

#include "ilc/canopen/co_simulated_cell.hpp"
#include "ilc/canopen/return_move.hpp"
#include "ilc/hal/static_bus.hpp"
#include "ilc/sim/polynomial_servo_plant.hpp"

namespace fw {

using Medium = ilc::hal::StaticMedium<16, 2>;
using Cell = ilc::canopen::CoSimulatedCell<Medium, ilc::sim::PolynomialServoPlant, 8>;

Medium medium({"master", "cell"});
ilc::sim::PolynomialServoPlant plant;
Cell cell(medium, medium.endpoint(0), medium.endpoint(1), plant, ilc::canopen::MasterConfig::cell(false),
          ilc::canopen::CellConfig{}, ilc::canopen::SlaveCellConfig{.world_node = false});
Cell::Hardware& hardware = cell.hardware();

}  // namespace fw

extern "C" int fw_canopen_cycle() {
  if (!fw::hardware.bring_up()) return -1;
  if (fw::hardware.read(0, 0) != ilc::loop::HardwareStatus::kOk) return -2;
  fw::cell.image().command.fill(0.1);
  if (fw::hardware.write(0, 0) != ilc::loop::HardwareStatus::kOk) return -3;
  return static_cast<int>(fw::cell.master().counters().syncs_sent);
}
