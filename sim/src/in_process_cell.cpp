#include "ilc/sim/in_process_cell.hpp"

#include <stdexcept>
#include <string>

#include "ilc/hal/node_filters.hpp"

namespace ilc::sim {
namespace {

std::shared_ptr<hal::LoopbackMedium> manual_medium() {
  hal::LoopbackMediumOptions o;
  o.manual_clock = true;
  return hal::LoopbackMedium::create(o);
}

hal::LoopbackBusOptions tap_options() {
  hal::LoopbackBusOptions o;
  o.queue_capacity = 4096;  // drained after every service of the cell; one cycle is ~20 frames
  return o;
}

InProcessCellOptions agreed(InProcessCellOptions o, std::size_t cameras) {
  // The slave list follows world_node and the cameras; the rest of the
  // master's configuration (timeouts, the boot configuration) is the caller's.
  const canopen::MasterConfig cell = canopen::MasterConfig::cell(o.world_node, cameras);
  o.master.slaves = cell.slaves;
  o.master.slave_count = cell.slave_count;
  o.master.cameras = cell.cameras;
  o.cell.world_node = o.world_node;
  o.slaves.world_node = o.world_node;
  return o;
}

const World& checked(const World& world, std::size_t cameras) {
  if (world.camera_count() != cameras)
    throw std::invalid_argument("in-process cell of " + std::to_string(cameras) + " camera(s) around a world of " +
                                std::to_string(world.camera_count()));
  return world;
}

}  // namespace

template <std::size_t Cameras>
std::uint64_t BasicInProcessCell<Cameras>::Hooks::service(Slaves& s) noexcept {
  const std::uint64_t cycles = owner->cell_killed_ ? 0 : s.service();
  if (owner->disturbance_ != nullptr) owner->disturbance_->service(owner->medium_->now());
  owner->flush_log();
  return cycles;
}

template <std::size_t Cameras>
Nanos BasicInProcessCell<Cameras>::Hooks::next_timer(const Slaves& s) const noexcept {
  Nanos t = owner->cell_killed_ ? hal::kNever : s.next_timer();
  if (owner->disturbance_ != nullptr) {
    const Nanos d = owner->disturbance_->next_timer();
    if (d < t) t = d;
  }
  return t;
}

template <std::size_t Cameras>
void BasicInProcessCell<Cameras>::fault_drive(std::size_t joint, std::uint16_t emcy_code, std::uint8_t error_register) {
  if (joint >= hal::dict::kDriveCount) throw std::out_of_range("in-process cell: no drive " + std::to_string(joint));
  cell_.slaves().cell().fault_drive(joint, emcy_code, error_register);
}

template <std::size_t Cameras>
BasicInProcessCell<Cameras>::BasicInProcessCell(const WorldConfig& world_config, InProcessCellOptions options)
    : options_(agreed(options, Cameras)),
      medium_(manual_medium()),
      master_bus_(medium_, "master"),
      cell_bus_(medium_, "sim"),
      world_(world_config),
      plant_((checked(world_, Cameras), world_)),
      cell_(*medium_, master_bus_, cell_bus_, plant_, options_.master, options_.cell, options_.slaves, Hooks{this}) {
  const auto master = hal::consumed_filters(hal::NodeRole::Master, 0, Cameras);
  const auto cell = hal::cell_filters(options_.world_node, Cameras);
  if (!master || !cell || master_bus_.set_filters(master.value().view()) != hal::Status::kOk ||
      cell_bus_.set_filters(cell.value().view()) != hal::Status::kOk)
    throw std::logic_error("in-process cell: filters rejected");
  if (options_.log != nullptr) {
    tap_.emplace(medium_, "tap", tap_options());
    writer_.emplace(options_.log, options_.log_interface);
  }
}

template <std::size_t Cameras>
BasicInProcessCell<Cameras>::~BasicInProcessCell() { flush_log(); }

template <std::size_t Cameras>
loop::ExecutorConfig BasicInProcessCell<Cameras>::executor_config() const {
  loop::ExecutorConfig c;
  c.period = options_.period;
  c.start_delay = options_.period;
  c.histogram_bin = loop::kNanosPerMicro;
  return c;
}

template <std::size_t Cameras>
void BasicInProcessCell<Cameras>::flush_log() {
  if (!tap_ || !writer_) return;
  hal::ReceivedFrame rx;
  for (;;) {
    const hal::Status s = tap_->receive(rx, 0);
    if (s != hal::Status::kOk && s != hal::Status::kErrorFrame && s != hal::Status::kBusOff) break;
    (void)writer_->write(rx.timestamp, rx.frame);  // medium time counted from the Unix epoch; failures are counted
  }
}

template <std::size_t Cameras>
bool BasicInProcessCell<Cameras>::finish_log() {
  if (!writer_) return true;
  flush_log();
  return writer_->flush() && writer_->lines_lost() == 0;
}

template class BasicInProcessCell<1>;
template class BasicInProcessCell<2>;

}  // namespace ilc::sim
