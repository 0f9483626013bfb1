#include "ilc/sim/random_teacher.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include "ilc/sim/prng.hpp"

namespace ilc::sim {

void check_random_teacher_parameters(const RandomTeacherParameters& p) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (p.submovements < 1 || p.submovements > 64) {
    throw std::invalid_argument("random teacher: submovements must be in 1..64");
  }
  if (!finite(p.motion_s) || !(p.motion_s > 0.0)) throw std::invalid_argument("random teacher: motion_s must be finite and > 0");
  if (!finite(p.min_duration_s) || !(p.min_duration_s > 0.0)) {
    throw std::invalid_argument("random teacher: min_duration_s must be finite and > 0");
  }
  if (!finite(p.max_duration_s) || p.max_duration_s < p.min_duration_s || p.max_duration_s > p.motion_s) {
    throw std::invalid_argument("random teacher: max_duration_s must satisfy min_duration_s <= max_duration_s <= motion_s");
  }
  if (!finite(p.start_jitter_s) || p.start_jitter_s < 0.0) {
    throw std::invalid_argument("random teacher: start_jitter_s must be finite and >= 0");
  }
  if (!p.max_displacement.allFinite() || (p.max_displacement.array() < 0.0).any()) {
    throw std::invalid_argument("random teacher: max_displacement must be finite and >= 0 for every joint");
  }
}

RandomTeacherGenerator::RandomTeacherGenerator(std::uint64_t seed, const RandomTeacherParameters& parameters,
                                               const JointVector& start_joints)
    : seed_(seed), parameters_(parameters), start_(start_joints) {
  check_random_teacher_parameters(parameters_);
  if (!start_.allFinite()) throw std::invalid_argument("random teacher: start_joints are not finite");
}

DemonstrationSpec RandomTeacherGenerator::candidate(std::uint64_t index) const {
  const RandomTeacherParameters& p = parameters_;
  Xoshiro256StarStar rng = Xoshiro256StarStar::for_stream(seed_, index, kTeacherStream);
  DemonstrationSpec spec;
  spec.start_joints = start_;
  const int n = p.submovements;
  spec.submovements.reserve(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    Submovement s;
    s.duration = p.min_duration_s + (p.max_duration_s - p.min_duration_s) * rng.uniform();
    const double latest = p.motion_s - s.duration;
    const double slot = n > 1 ? static_cast<double>(m) * latest / static_cast<double>(n - 1) : 0.0;
    const double jitter = p.start_jitter_s * (2.0 * rng.uniform() - 1.0);
    s.start = std::clamp(slot + jitter, 0.0, latest);
    for (int j = 0; j < kJoints; ++j) s.displacement(j) = p.max_displacement(j) * (2.0 * rng.uniform() - 1.0);
    spec.submovements.push_back(s);
  }
  return spec;
}

DemonstrationSpec RandomTeacherGenerator::next() { return candidate(drawn_++); }

std::uint64_t ValidTeachers::discarded_total() const {
  return std::accumulate(discarded.begin(), discarded.end(), std::uint64_t{0});
}

ValidTeachers draw_valid_teachers(const WorldConfig& scenario, std::size_t count, std::uint64_t seed,
                                  const RandomTeacherParameters& parameters, std::uint64_t max_draws) {
  validate_fields(scenario);
  check_random_teacher_parameters(parameters);
  const double last_sample_s = static_cast<double>(scenario.samples - 1) * scenario.tau;
  if (parameters.motion_s > last_sample_s * (1.0 + 1e-12)) {
    throw std::invalid_argument("random teacher: motion_s " + std::to_string(parameters.motion_s) +
                                " s ends after the scenario's last sample at " + std::to_string(last_sample_s) +
                                " s (the motion would not end at rest)");
  }
  RandomTeacherGenerator generator(seed, parameters, scenario.demonstration.start_joints);
  ValidTeachers out;
  WorldConfig candidate = scenario;
  while (out.teachers.size() < count && generator.drawn() < max_draws) {
    const std::uint64_t index = generator.drawn();
    candidate.demonstration = generator.next();
    if (const std::optional<DemonstrationProblem> p = find_demonstration_problem(candidate)) {
      ++out.discarded[static_cast<std::size_t>(p->fault)];
    } else {
      out.teachers.push_back(candidate.demonstration);
      out.candidate_index.push_back(index);
    }
  }
  out.drawn = generator.drawn();
  return out;
}

}  // namespace ilc::sim
