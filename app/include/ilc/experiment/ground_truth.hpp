// What only a simulated cell knows: where the robot really is. The runner
// asks it, outside the loop, for the Cartesian error of feature point 1 at
// every sample of a trial (paper Figs. 7-9, the rms and max in mm); the
// controllers never see it. A real cell has none: the runner is given no
// ground truth, and the result files say which figures need the simulator
// instead of inventing them (results_writer.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ilc/experiment/trajectory.hpp"

namespace ilc::experiment {

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  // Point 1, robot minus demonstration [m], at sample k of a trial whose
  // joint positions at samples 0..k are joints[0..k].
  [[nodiscard]] virtual Eigen::Vector3d cartesian_error(int k, const std::vector<Joints>& joints) const = 0;
};

}  // namespace ilc::experiment
