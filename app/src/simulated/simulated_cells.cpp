#include "ilc/experiment/simulated/simulated_cells.hpp"

namespace ilc::experiment::detail {

RunSetup direct_setup() {
  RunSetup setup;
  setup.executor.period = loop::milliseconds(20);
  setup.executor.start_delay = setup.executor.period;
  return setup;
}

}  // namespace ilc::experiment::detail
