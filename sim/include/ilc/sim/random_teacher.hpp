// Seeded random human-like teachers: a scenario family to measure the
// controllers against, instead of the one preset motion.
//
// A candidate teacher is drawn like the preset (demonstration_preset()):
// `submovements` overlapping minimum-jerk sub-movements (Flash & Hogan) whose
// starts are staggered evenly over the motion and jittered, with durations in
// [min_duration_s, max_duration_s], each moving every joint j by a uniform
// displacement in [-max_displacement(j), +max_displacement(j)]. Every
// sub-movement lies inside [0, motion_s], so the motion starts and ends at
// rest. The start pose is the scenario's (WorldConfig::demonstration
// .start_joints, i.e. sim.start_joints, by default the preset's): it is not
// perturbed, because the teacher CSV carries no start pose, and a file plus the
// scenario's configuration must reproduce the teacher exactly.
//
// Candidate i of seed s comes from its own stream
// Xoshiro256StarStar::for_stream(s, i, kTeacherStream), so it does not depend
// on which candidates were drawn or discarded before it: the same seed gives the
// same candidates, bit for bit, on every platform, and asking for more valid
// teachers keeps the first ones.
//
// Per sub-movement, in order, the stream gives: the duration, the start
// jitter, then the displacements of joints 1..6:
//   duration  = min + (max - min) u
//   start     = clamp(m (motion_s - duration) / (n - 1) + jitter (2u - 1), 0, motion_s - duration)
//   d_j       = max_displacement(j) (2u - 1)
// (u uniform on [0, 1); m = 0..n-1; for n = 1 the slot is 0).
//
// The preset was chosen to stay on the sensor; independent random
// sub-movements of the same size mostly do not: in the built-in scenario
// about 1 candidate in 40-50 is valid, the others almost all leave the sensor
// margin (seed 3: 49 valid of 2000; tests/sim/test_sim_random_teacher.cpp
// prints the counts). Checking a candidate is cheap (about 70 us), so
// draw_valid_teachers() simply keeps the valid ones and counts the others by
// reason (demonstration_check.hpp). The valid ones are preset-like in the
// image: their feature point 1 spans some 290 x 200 px on average (the
// preset's 373 x 182 px). With a second camera (WorldConfig::camera2) the check
// covers it too, so a candidate either camera loses a point of is discarded
// (counted by its first problem, camera 1's before camera 2's): at the
// recommended camera 2 pose few of the one-camera valid teachers stay on its
// sensor margin (seed 3: 2 of the 33 among the first 1500 candidates), so ask
// for correspondingly more draws.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ilc/sim/demonstration.hpp"
#include "ilc/sim/demonstration_check.hpp"
#include "ilc/sim/world_config.hpp"

namespace ilc::sim {

inline constexpr std::uint64_t kTeacherStream = 0x746561636865ULL;  // "teache"

struct RandomTeacherParameters {
  int submovements = 4;
  double motion_s = 5.0;         // every sub-movement ends by then [s]; <= (K-1) tau of the scenario
  double min_duration_s = 1.6;   // [s], > 0
  double max_duration_s = 1.8;   // [s], >= min_duration_s, <= motion_s
  double start_jitter_s = 0.25;  // half-width of the jitter of each start around its slot [s], >= 0
  // Largest displacement per joint and sub-movement [rad]: by default the
  // largest |displacement| of each joint among the preset's sub-movements
  // (joint 4 moves most, 0.8 rad; the wrist joints 3 and 6 least).
  JointVector max_displacement = (JointVector() << 0.65, 0.5, 0.25, 0.8, 0.35, 0.25).finished();
};

// Throws std::invalid_argument naming the field.
void check_random_teacher_parameters(const RandomTeacherParameters& parameters);

class RandomTeacherGenerator {
 public:
  // Throws std::invalid_argument for bad parameters or a non-finite start pose.
  RandomTeacherGenerator(std::uint64_t seed, const RandomTeacherParameters& parameters, const JointVector& start_joints);

  // Candidate number index (0-based) of this seed; does not change the generator.
  DemonstrationSpec candidate(std::uint64_t index) const;
  // The next candidate: candidate(drawn()), then drawn() grows by one.
  DemonstrationSpec next();
  std::uint64_t drawn() const { return drawn_; }

  std::uint64_t seed() const { return seed_; }
  const RandomTeacherParameters& parameters() const { return parameters_; }

 private:
  std::uint64_t seed_;
  RandomTeacherParameters parameters_;
  JointVector start_;
  std::uint64_t drawn_ = 0;
};

struct ValidTeachers {
  std::vector<DemonstrationSpec> teachers;    // the valid candidates, in draw order
  std::vector<std::uint64_t> candidate_index;  // the candidate number of each
  std::uint64_t drawn = 0;                     // candidates drawn in all
  std::array<std::uint64_t, kDemonstrationFaultCount> discarded{};  // per DemonstrationFault (its first problem)
  std::uint64_t discarded_total() const;
  std::uint64_t discarded_for(DemonstrationFault fault) const { return discarded[static_cast<std::size_t>(fault)]; }
};

// Draws candidates of `seed` until `count` of them are executable in
// `scenario` (the scenario with its demonstration's sub-movements replaced by
// the candidate's: camera, drive limits, latency, margins as configured) or
// `max_draws` candidates were drawn (then fewer are returned; check the size).
// Throws ConfigError if the scenario's fields are invalid (validate_fields),
// std::invalid_argument for bad parameters or sub-movements that would end
// after the scenario's last sample.
ValidTeachers draw_valid_teachers(const WorldConfig& scenario, std::size_t count, std::uint64_t seed,
                                  const RandomTeacherParameters& parameters, std::uint64_t max_draws);

}  // namespace ilc::sim
