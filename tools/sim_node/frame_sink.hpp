// Where a simulated node puts the frames it produces. SimNodes implements it by
// sending on its bus (and counting failed sends); tests can collect frames.
#pragma once

#include "ilc/hal/can_frame.hpp"

namespace ilc::sim_node {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void emit(const hal::CanFrame& frame) = 0;
};

}  // namespace ilc::sim_node
