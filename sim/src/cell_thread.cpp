#include "ilc/sim/cell_thread.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "ilc/hal/clock.hpp"
#include "ilc/hal/node_filters.hpp"
#include "ilc/loop/spsc_ring.hpp"

namespace ilc::sim {

// The loop's records: a ring drained after stop(), so it is large (a run of
// the experiment fits: 25 trials of two methods with their return moves are
// about 20 000 SYNCs; beyond 65 536 the newest are dropped and counted).
template <std::size_t Cameras>
struct BasicCellThread<Cameras>::Records : loop::SpscRing<typename Loop::Record, 65536> {};

namespace {

const WorldConfig& checked(const WorldConfig& config, std::size_t cameras) {
  const std::size_t has = config.camera2 ? 2 : 1;
  if (has != cameras)
    throw std::invalid_argument("cell thread of " + std::to_string(cameras) + " camera(s) around a world of " +
                                std::to_string(has));
  return config;
}

}  // namespace

template <std::size_t Cameras>
Nanos BasicCellThread<Cameras>::SteadyClock::now() noexcept { return hal::monotonic_now(); }

template <std::size_t Cameras>
bool BasicCellThread<Cameras>::SteadyClock::sleep_until(Nanos t) noexcept {
  const Nanos d = t - now();
  if (d > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(d));
  return true;
}

template <std::size_t Cameras>
BasicCellThread<Cameras>::BasicCellThread(std::shared_ptr<hal::LoopbackMedium> medium, const WorldConfig& world_config,
                                          const canopen::SlaveCellConfig& config)
    : bus_(std::move(medium), "sim"), world_(checked(world_config, Cameras)), plant_(world_) {
  const auto filters = hal::cell_filters(config.world_node, Cameras);
  if (!filters || bus_.set_filters(filters.value().view()) != hal::Status::kOk)
    throw std::logic_error("cell thread: filters rejected");
  loop_ = std::make_unique<Loop>(plant_, bus_, clock_, config, loop::seconds(3600), &stop_);
  ring_ = std::make_unique<Records>();
  thread_ = std::thread([this] { (void)loop_->run_until_stopped(*ring_); });
}

template <std::size_t Cameras>
BasicCellThread<Cameras>::~BasicCellThread() { stop(); }

template <std::size_t Cameras>
void BasicCellThread<Cameras>::stop() {
  stop_.store(true);
  if (!thread_.joinable()) return;
  thread_.join();
  typename Loop::Record r;
  while (ring_->pop(r)) records_.push_back(r.payload);
}

template class BasicCellThread<1>;
template class BasicCellThread<2>;

}  // namespace ilc::sim
