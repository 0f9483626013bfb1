// The whole cell in one process and one thread, through the CAN codec: the
// BusPlant (master) and the simulated nodes (sim_node::SimNodes) on two
// endpoints of a hal::LoopbackMedium with a manual clock. After every frame the
// plant sends it services the nodes, so their replies are queued before it
// receives; waiting advances the manual clock to the next due instant. The run
// is therefore exactly reproducible, and with period = 20 ms its log shows the
// real cycle's spacing. This is what ilc-demo runs; over SocketCAN, ilc-sim and
// ilc-train run the same two halves as two processes and must produce the same
// trial table.
//
// Optionally a third, unfiltered endpoint taps the medium like `candump -L`
// and writes every frame, in bus order, to a log.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>

#include "bus_plant.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/loopback_bus.hpp"
#include "ilc/sim/world.hpp"
#include "sim_nodes.hpp"

namespace ilc::train {

struct InProcessCellOptions {
  BusPlantOptions plant = default_plant_options();
  sim_node::SimNodesOptions nodes{};
  std::FILE* log = nullptr;  // candump log of all traffic (caller owns the stream)
  const char* log_interface = "loopback";

  static BusPlantOptions default_plant_options() {
    BusPlantOptions o;
    o.period = hal::dict::kControlPeriod;  // simulated real time: free, the clock is manual
    return o;
  }
};

class InProcessCell {
 public:
  // Throws sim::ConfigError for an invalid world configuration.
  InProcessCell(const sim::WorldConfig& world_config, InProcessCellOptions options = {});
  ~InProcessCell();
  InProcessCell(const InProcessCell&) = delete;
  InProcessCell& operator=(const InProcessCell&) = delete;

  BusPlant& plant() { return plant_; }
  [[nodiscard]] const sim_node::SimNodes& nodes() const { return nodes_; }
  [[nodiscard]] const sim::World& world() const { return world_; }
  hal::LoopbackMedium& medium() { return *medium_; }
  // For more endpoints (a test's "other tool on the bus").
  [[nodiscard]] const std::shared_ptr<hal::LoopbackMedium>& shared_medium() const { return medium_; }
  // The nodes' endpoint (fault injection in tests).
  hal::LoopbackBus& node_bus() { return node_bus_; }
  hal::LoopbackBus& master_bus() { return master_bus_; }
  // Hands what the tap has seen so far to the log writer (also done on every
  // service and at destruction); the writer writes whole records when its
  // buffer fills.
  void flush_log();
  // flush_log(), then writes everything to the stream: true if every line of
  // the run reached it (none lost to a full disk, ...).
  [[nodiscard]] bool finish_log();
  [[nodiscard]] std::size_t log_lines() const { return writer_ ? writer_->lines_written() : 0; }
  [[nodiscard]] std::size_t log_lines_lost() const { return writer_ ? writer_->lines_lost() : 0; }

 private:
  class Peer final : public BusPeer {
   public:
    explicit Peer(InProcessCell& cell) : cell_(cell) {}
    void service() override;
    [[nodiscard]] hal::Nanos next_timer() const override { return cell_.nodes_.next_timer(); }

   private:
    InProcessCell& cell_;
  };

  std::shared_ptr<hal::LoopbackMedium> medium_;
  sim_node::ManualBusClock clock_;
  hal::LoopbackBus master_bus_;
  hal::LoopbackBus node_bus_;
  std::optional<hal::LoopbackBus> tap_;
  std::optional<hal::CandumpWriter> writer_;
  sim::World world_;
  sim_node::SimNodes nodes_;
  Peer peer_;
  BusPlant plant_;
};

}  // namespace ilc::train
