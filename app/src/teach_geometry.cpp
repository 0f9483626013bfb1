#include "ilc/experiment/teach_geometry.hpp"

#include "ilc/sim/world_config.hpp"

namespace ilc::experiment {

TeachGeometry builtin_teach_geometry() {
  const sim::WorldConfig w{};
  return TeachGeometry{w.samples, w.tau, w.camera};
}

}  // namespace ilc::experiment
