#include "nmt_slave.hpp"

#include "ilc/hal/heartbeat_codec.hpp"

namespace ilc::sim_node {

NmtSlave::NmtSlave(std::uint8_t node, hal::Nanos heartbeat_period) : nmt_(node), period_(heartbeat_period) {}

void NmtSlave::boot(hal::Nanos now) {
  nmt_.boot();
  boot_up_pending_ = true;
  next_ = now;
}

std::optional<hal::CanFrame> NmtSlave::heartbeat_due(hal::Nanos now) {
  if (nmt_.initialising() || now < next_) return std::nullopt;
  const hal::dict::NmtState reported = boot_up_pending_ ? hal::dict::NmtState::BootUp : nmt_.state();
  boot_up_pending_ = false;
  // Keep the producer's grid; after a long stall start a new one instead of bursting.
  next_ = next_ + period_;
  if (next_ <= now) next_ = now + period_;
  auto frame = hal::encode_heartbeat({nmt_.node(), reported});
  if (!frame) return std::nullopt;  // node ids come from the dictionary: cannot fail
  return frame.value();
}

hal::Nanos NmtSlave::next_heartbeat() const {
  return nmt_.initialising() ? hal::kNever : next_;
}

}  // namespace ilc::sim_node
