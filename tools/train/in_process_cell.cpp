#include "in_process_cell.hpp"

#include <stdexcept>

#include "ilc/hal/node_filters.hpp"

namespace ilc::train {
namespace {

std::shared_ptr<hal::LoopbackMedium> manual_medium() {
  hal::LoopbackMediumOptions o;
  o.manual_clock = true;
  return hal::LoopbackMedium::create(o);
}

hal::LoopbackBusOptions tap_options() {
  hal::LoopbackBusOptions o;
  o.queue_capacity = 4096;  // drained after every exchange; one cycle is ~20 frames
  return o;
}

}  // namespace

InProcessCell::InProcessCell(const sim::WorldConfig& world_config, InProcessCellOptions options)
    : medium_(manual_medium()),
      clock_(medium_),
      master_bus_(medium_, "master"),
      node_bus_(medium_, "sim"),
      world_(world_config),
      nodes_(world_, node_bus_, clock_, options.nodes),
      peer_(*this),
      plant_(master_bus_, clock_, options.plant, &peer_) {
  const hal::FilterList master = hal::consumed_filters(hal::NodeRole::Master);
  const std::vector<hal::CanFilter> cell = sim_node::cell_filters();
  if (master_bus_.set_filters(master.view()) != hal::Status::kOk || node_bus_.set_filters(cell) != hal::Status::kOk)
    throw std::logic_error("in-process cell: filters rejected");
  if (options.log != nullptr) {
    tap_.emplace(medium_, "tap", tap_options());
    writer_.emplace(options.log, options.log_interface);
  }
}

InProcessCell::~InProcessCell() { flush_log(); }

void InProcessCell::flush_log() {
  if (!tap_ || !writer_) return;
  hal::ReceivedFrame rx;
  for (;;) {
    const hal::Status s = tap_->receive(rx, hal::Nanos{0});
    if (s != hal::Status::kOk && s != hal::Status::kErrorFrame && s != hal::Status::kBusOff) break;
    (void)writer_->write(clock_.wall_time(rx.timestamp), rx.frame);  // a failure is counted (lines_lost)
  }
}

bool InProcessCell::finish_log() {
  if (!writer_) return true;
  flush_log();
  return writer_->flush() && writer_->lines_lost() == 0;
}

void InProcessCell::Peer::service() {
  cell_.nodes_.service();
  cell_.flush_log();
}

}  // namespace ilc::train
