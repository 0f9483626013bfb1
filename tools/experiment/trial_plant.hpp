// What the experiment runner drives: a plant that repeats trials. The
// runner never sees the simulator's internals, only camera features and joint
// positions, exactly what a real cell offers (camera + drive encoders), so the
// same runner works in-process (SimPlant) and over a CAN bus (BusPlant).
#pragma once

#include <Eigen/Core>

namespace ilc::experiment {

using Features = Eigen::Matrix<double, 8, 1>;
using Joints = Eigen::Matrix<double, 6, 1>;

struct PlantSample {
  Features features = Features::Zero();  // camera report at this sample [m on the sensor]
  Joints joints = Joints::Zero();        // joint positions at this sample [rad]
  bool ok = false;                       // false: the plant could not deliver this sample
};

class TrialPlant {
 public:
  virtual ~TrialPlant() = default;
  // Bring the robot to the demonstration's start for trial `trial`.
  virtual bool reset_trial(int trial) = 0;
  // The measurement at the current sample.
  virtual PlantSample sample() = 0;
  // Hold joint-velocity set-point u for one period; afterwards sample() is the next sample.
  virtual bool apply(const Joints& u) = 0;
  // The trial is over: the robot must stand still.
  virtual void stop() = 0;
};

}  // namespace ilc::experiment
