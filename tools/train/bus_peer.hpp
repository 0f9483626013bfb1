// An in-process peer on the same bus as the plant (the simulated nodes in
// ilc-demo). Single-threaded and deterministic: the plant calls service() after
// every frame it sends and whenever it waits, so the peer's replies are queued
// before the plant receives, and waiting jumps straight to the next instant at
// which either side has something to do.
#pragma once

#include "ilc/hal/time.hpp"

namespace ilc::train {

class BusPeer {
 public:
  virtual ~BusPeer() = default;
  // Handle everything queued for the peer and run its due timers.
  virtual void service() = 0;
  // When the peer next has something to do on its own (heartbeat, timeout).
  [[nodiscard]] virtual hal::Nanos next_timer() const = 0;
};

}  // namespace ilc::train
