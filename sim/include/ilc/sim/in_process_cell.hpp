// The whole cell in one process and one thread, through the CAN dictionary:
// the CANopen master (canopen::Master behind canopen::CellHardware, the
// cycle executor's hardware) and the simulated cell (SlaveCell around a
// sim::World, driven by SYNC through its own SlaveCellLoop) on two endpoints of a
// hal::LoopbackMedium with a manual clock, run as a co-simulation
// (canopen::CoSimulatedCell, the template the firmware rig is wired with too;
// co_simulation.hpp): the cell answers each SYNC at the instant it was sent,
// and time moves to the next instant either side has work whenever the master
// waits. A run is therefore exactly reproducible, and with a 20 ms period its
// log shows the real cycle's spacing. This is what ilc-demo runs; over
// SocketCAN, ilc-sim and ilc-train run the same two halves as two processes
// and must produce the same trial table.
//
// Optionally a third, unfiltered endpoint taps the medium like `candump -L`
// and writes every frame, in bus order, to a log.
//
// Faults of the cell itself, for tests (the bus's own faults are the
// medium's: hal::LoopbackMedium, hal::LoopbackBus): kill_cell() (the cell's
// process dies: every node falls silent at once), fault_drive() (a drive's
// own fault), and a Disturbance (disturbance.hpp) serviced with the cell.
//
// Cameras: 1, or 2 for a world with a second camera (node 0x12 on the bus,
// the image's features camera 1's then camera 2's). Defined for those two
// (in_process_cell.cpp).
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <type_traits>

#include "ilc/canopen/cell_hardware.hpp"
#include "ilc/canopen/co_simulated_cell.hpp"
#include "ilc/canopen/master.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/loop/cycle_executor.hpp"
#include "ilc/sim/disturbance.hpp"
#include "ilc/sim/world.hpp"
#include "ilc/sim/world_plant.hpp"

namespace ilc::sim {

using hal::Nanos;

struct InProcessCellOptions {
  bool world_node = true;  // the simulator's trial supervisor resets the world; false: the return move does
  Nanos period = hal::dict::kControlPeriod;  // the master's SYNC period (simulated time: free)
  canopen::MasterConfig master = canopen::MasterConfig::cell(true);  // its slave list follows world_node (the rest is kept)
  canopen::CellConfig cell{};                                        // its world_node follows world_node
  canopen::SlaveCellConfig slaves{};                                      // its world_node follows world_node
  std::FILE* log = nullptr;  // candump log of all traffic (the caller owns the stream)
  const char* log_interface = "loopback";
};

template <std::size_t Cameras>
class BasicInProcessCell {
 public:
  static constexpr std::size_t kCameras = Cameras;
  // The cell side's clock: the medium's manual clock.
  using MediumClock = canopen::MediumClock<hal::LoopbackMedium>;
  using Slaves = canopen::SlaveCellLoop<WorldPlant, MediumClock, 1000, Cameras>;

  // The co-simulation's peer around the cell loop: the loop unless the cell
  // was killed, then the disturbance, then the log tap.
  struct Hooks {
    BasicInProcessCell* owner;
    std::uint64_t service(Slaves& s) noexcept;
    [[nodiscard]] Nanos next_timer(const Slaves& s) const noexcept;
  };
  using Cell = canopen::CoSimulatedCell<hal::LoopbackMedium, WorldPlant, 1000, Hooks, Cameras>;
  static_assert(std::is_same_v<typename Cell::Slaves, Slaves>);
  using Clock = typename Cell::Clock;
  using Hardware = typename Cell::Hardware;
  using Trigger = typename Cell::Trigger;
  using Image = typename Cell::Image;

  // Throws sim::ConfigError for an invalid world configuration, and
  // std::invalid_argument for one with another number of cameras.
  explicit BasicInProcessCell(const WorldConfig& world_config, InProcessCellOptions options = {});
  ~BasicInProcessCell();
  BasicInProcessCell(const BasicInProcessCell&) = delete;
  BasicInProcessCell& operator=(const BasicInProcessCell&) = delete;

  // The master's side.
  Hardware& hardware() { return cell_.hardware(); }
  Trigger& trigger() { return cell_.trigger(); }
  Clock& clock() { return cell_.clock(); }
  canopen::Master& master() { return cell_.master(); }
  Image& image() { return cell_.image(); }
  [[nodiscard]] loop::ExecutorConfig executor_config() const;
  bool bring_up() { return cell_.hardware().bring_up(); }
  void shut_down() { cell_.hardware().shut_down(); }

  // The cell's side.
  [[nodiscard]] const typename Slaves::Cell& slaves() const { return cell_.slaves().cell(); }
  // The cell's process dies: from now on its nodes handle no frame, run no
  // timer and send nothing (the frames queued for them stay unread).
  void kill_cell() { cell_killed_ = true; }
  [[nodiscard]] bool cell_killed() const { return cell_killed_; }
  // Drive `joint` (0..5) detects a fault of its own: EMCY `emcy_code` with
  // `error_register`, zero velocity, statusword 0x18 until a fault reset.
  void fault_drive(std::size_t joint, std::uint16_t emcy_code, std::uint8_t error_register);
  // Runs `d` with the cell (nullptr: none). The caller keeps it alive.
  void set_disturbance(Disturbance* d) { disturbance_ = d; }
  [[nodiscard]] const Slaves& cell_loop() const { return cell_.slaves(); }
  [[nodiscard]] const World& world() const { return world_; }
  hal::LoopbackMedium& medium() { return *medium_; }
  [[nodiscard]] const std::shared_ptr<hal::LoopbackMedium>& shared_medium() const { return medium_; }
  hal::LoopbackBus& master_endpoint() { return master_bus_; }
  hal::LoopbackBus& cell_endpoint() { return cell_bus_; }
  [[nodiscard]] const InProcessCellOptions& options() const { return options_; }

  // Hands what the tap has seen so far to the log writer (also done after
  // every service of the cell and at destruction).
  void flush_log();
  // flush_log(), then writes everything to the stream: true if every line of
  // the run reached it.
  [[nodiscard]] bool finish_log();
  [[nodiscard]] std::size_t log_lines() const { return writer_ ? writer_->lines_written() : 0; }
  [[nodiscard]] std::size_t log_lines_lost() const { return writer_ ? writer_->lines_lost() : 0; }

 private:
  InProcessCellOptions options_;
  std::shared_ptr<hal::LoopbackMedium> medium_;
  hal::LoopbackBus master_bus_;
  hal::LoopbackBus cell_bus_;
  std::optional<hal::LoopbackBus> tap_;
  std::optional<hal::CandumpWriter> writer_;
  World world_;
  WorldPlant plant_;
  Cell cell_;  // the cell's loop, the co-simulation and the master's side, on medium_'s clock
  bool cell_killed_ = false;
  Disturbance* disturbance_ = nullptr;
};

using InProcessCell = BasicInProcessCell<1>;
using TwoCameraInProcessCell = BasicInProcessCell<2>;
extern template class BasicInProcessCell<1>;
extern template class BasicInProcessCell<2>;

}  // namespace ilc::sim
