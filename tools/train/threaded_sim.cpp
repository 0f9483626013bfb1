#include "threaded_sim.hpp"

namespace ilc::train {

ThreadedSim::ThreadedSim(std::shared_ptr<hal::LoopbackMedium> medium, const sim::WorldConfig& world_config,
                         sim_node::SimNodesOptions options)
    : bus_(std::move(medium), "sim"), world_(world_config), nodes_(world_, bus_, clock_, options) {
  (void)bus_.set_filters(sim_node::cell_filters());
  thread_ = std::thread([this] { nodes_.run(stop_); });
}

ThreadedSim::~ThreadedSim() { stop(); }

void ThreadedSim::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace ilc::train
