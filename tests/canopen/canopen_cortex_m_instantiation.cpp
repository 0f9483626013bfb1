// The CANopen layer on a bare-metal Cortex-M4F, compiled by canopen_headers_cortex_m4
// (tests/cross/compile_bare_metal_headers.cmake) with arm-none-eabi-g++ -fno-exceptions
// -fno-rtti: the master behind the cell hardware and the simulated cell's slaves over the
// in-image bus, in a co-simulation (canopen::CoSimulatedCell, as the firmware rig wires it),
// placed statically. The object must not reference the heap, the exception runtime or
// libatomic (checked with nm). (The firmware example links and runs the same parts; this check
// covers every header on its own.) The two-camera cell (cameras 0x10 and 0x12) is placed
// the same way, around the same plant seen by two cameras.
#include <array>
#include <cstddef>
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

// The plant seen by a second camera: the first camera's features, mirrored in u.
struct TwoCameraPlant {
  ilc::sim::PolynomialServoPlant arm;
  [[nodiscard]] auto joints() const noexcept { return arm.joints(); }
  [[nodiscard]] auto joint_velocities() const noexcept { return arm.joint_velocities(); }
  [[nodiscard]] std::array<double, 8> features(std::size_t camera) const noexcept {
    std::array<double, 8> f{};
    const auto a = arm.features();
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = camera == 1 && i % 2 == 0 ? -a[i] : a[i];
    return f;
  }
  [[nodiscard]] bool features_measured(std::size_t) const noexcept { return arm.features_measured(); }
  auto step(const std::array<double, 6>& u) noexcept { return arm.step(u); }
};
using TwoCameraCell =
    ilc::canopen::CoSimulatedCell<Medium, TwoCameraPlant, 8, ilc::canopen::CellLoopOnly, 2>;

Medium medium2({"master", "cell"});
TwoCameraPlant plant2;
TwoCameraCell cell2(medium2, medium2.endpoint(0), medium2.endpoint(1), plant2,
                    ilc::canopen::MasterConfig::cell(false, 2), ilc::canopen::CellConfig{},
                    ilc::canopen::SlaveCellConfig{.world_node = false});

}  // namespace fw

extern "C" int fw_canopen_cycle() {
  if (!fw::hardware.bring_up()) return -1;
  if (fw::hardware.read(0, 0) != ilc::loop::HardwareStatus::kOk) return -2;
  fw::cell.image().command.fill(0.1);
  if (fw::hardware.write(0, 0) != ilc::loop::HardwareStatus::kOk) return -3;
  if (!fw::cell2.hardware().bring_up()) return -4;
  if (fw::cell2.hardware().read(0, 0) != ilc::loop::HardwareStatus::kOk) return -5;
  return static_cast<int>(fw::cell.master().counters().syncs_sent + fw::cell2.master().counters().syncs_sent);
}
