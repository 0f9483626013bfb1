// Whether the teacher's demonstration can be executed in a world: the arm can
// reach every pose, the camera sees every pose well, and the drives can follow
// the motion. A demonstration that fails any of these cannot be learned by any
// controller, so an experiment on it would measure the scenario, not the
// controller: the tools refuse it before anything runs, and the random teacher
// generator (random_teacher.hpp) discards it, counting why.
//
// The check runs over the K samples t = k tau, at the teacher's true pose of
// sample k (not the latency-shifted recording, whose poses are a subset), and
// reports the first problem found, in this order per sample:
//   joint limit                            a joint outside [lower, upper]
//   not in front of the camera             a corner no farther than the focal length along the optical axis
//   off the sensor margin                  a feature closer than view_margin_px to the sensor edge (or beyond it)
//   face turned away                       the camera sees the back of the feature face
//     (these three for camera 1, then the same three for camera 2 when the
//     world has one: a teacher either camera loses a point of is refused)
//   too fast for the drives                a joint rate above drives.velocity_limit
//   too fast for the drives: acceleration  a joint acceleration above a finite drives.acceleration_limit
// Rates and accelerations are the exact minimum-jerk values at the samples;
// between samples the peaks of a sub-movement can be a little higher (its
// acceleration peaks at 21 % and 79 % of its duration), so a motion that only
// just passes uses the drives' limits to within that sampling.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "ilc/sim/world_config.hpp"

namespace ilc::sim {

enum class DemonstrationFault {
  kJointLimit,
  kNotInFront,
  kOffSensorMargin,
  kFaceTurnedAway,
  kTooFastVelocity,
  kTooFastAcceleration,
};
inline constexpr std::size_t kDemonstrationFaultCount = 6;
inline constexpr std::array<DemonstrationFault, kDemonstrationFaultCount> kAllDemonstrationFaults = {
    DemonstrationFault::kJointLimit,      DemonstrationFault::kNotInFront,
    DemonstrationFault::kOffSensorMargin, DemonstrationFault::kFaceTurnedAway,
    DemonstrationFault::kTooFastVelocity, DemonstrationFault::kTooFastAcceleration};

// The reason as the messages say it ("joint limit", "off the sensor margin",
// "too fast for the drives: acceleration", ...).
const char* describe(DemonstrationFault fault);
// A stable one-word key for tables and program output ("joint_limit",
// "not_in_front", "off_sensor_margin", "face_turned_away", "too_fast_velocity",
// "too_fast_acceleration").
const char* key(DemonstrationFault fault);

struct DemonstrationProblem {
  DemonstrationFault fault = DemonstrationFault::kJointLimit;
  std::size_t sample = 0;
  int joint = -1;      // 0-based joint for the joint and drive faults, else -1
  double value = 0.0;  // the angle [rad], rate [rad/s] or acceleration [rad/s^2] of that joint
  double limit = 0.0;  // the limit it violates (for a joint limit: the bound it crossed)
  int camera = -1;     // 0-based camera (0: camera 1, 1: camera 2) for the camera faults, else -1
  // "demonstration sample 37 (t = 0.74 s): too fast for the drives: joint 1 ...";
  // with two cameras a camera fault names its camera after the time:
  // "demonstration sample 57 (t = 1.14 s): camera 2: off the sensor margin: ..."
  std::string message;
};

// The first problem of config's demonstration, or nothing if it is executable.
// Requires validate_fields(config) to pass (throws ConfigError otherwise).
std::optional<DemonstrationProblem> find_demonstration_problem(const WorldConfig& config);

}  // namespace ilc::sim
