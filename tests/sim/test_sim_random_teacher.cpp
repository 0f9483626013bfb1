// Random human-like teachers: deterministic per seed, preset-like, and every
// teacher returned is executable in its scenario; the discards are counted by
// reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ilc/sim/random_teacher.hpp"
#include "ilc/sim/teacher_csv.hpp"
#include "ilc/sim/world.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

bool same(const DemonstrationSpec& a, const DemonstrationSpec& b) {
  if (a.start_joints != b.start_joints || a.submovements.size() != b.submovements.size()) return false;
  for (std::size_t i = 0; i < a.submovements.size(); ++i) {
    const Submovement& x = a.submovements[i];
    const Submovement& y = b.submovements[i];
    if (x.start != y.start || x.duration != y.duration || x.displacement != y.displacement) return false;
  }
  return true;
}

TEST(RandomTeacher, SameSeedSameCandidatesOtherSeedOthers) {
  const JointVector start = demonstration_preset(DemonstrationPreset::kSweepAndLift).start_joints;
  RandomTeacherGenerator a(7, {}, start), b(7, {}, start), c(8, {}, start);
  for (int i = 0; i < 20; ++i) {
    const DemonstrationSpec x = a.next();
    EXPECT_TRUE(same(x, b.next())) << i;
    EXPECT_FALSE(same(x, c.next())) << i;
    EXPECT_TRUE(same(x, a.candidate(static_cast<std::uint64_t>(i)))) << i;  // independent of history
  }
  EXPECT_EQ(a.drawn(), 20u);
  // Pinned values: the stream and its order of use are part of the contract
  // (the same seed must give the same suite on every platform and revision).
  const DemonstrationSpec first = RandomTeacherGenerator(7, {}, start).candidate(0);
  EXPECT_EQ(first.submovements[0].start, 0.019671841425908387);
  EXPECT_EQ(first.submovements[0].duration, 1.6606457914151627);
  EXPECT_EQ(first.submovements[0].displacement(0), -0.59090135766752716);
}

TEST(RandomTeacher, CandidatesArePresetLike) {
  const RandomTeacherParameters p;
  const JointVector start = demonstration_preset(DemonstrationPreset::kSweepAndLift).start_joints;
  RandomTeacherGenerator g(11, p, start);
  for (int i = 0; i < 200; ++i) {
    const DemonstrationSpec s = g.next();
    EXPECT_EQ(s.start_joints, start);
    ASSERT_EQ(s.submovements.size(), 4u);
    double previous_start = -1.0;
    JointVector moved = JointVector::Zero();
    for (const Submovement& m : s.submovements) {
      EXPECT_GE(m.duration, 1.6);
      EXPECT_LE(m.duration, 1.8);
      EXPECT_GE(m.start, 0.0);
      EXPECT_LE(m.start + m.duration, 5.0 + 1e-12);  // ends within the 5 s: the motion ends at rest
      EXPECT_GT(m.start, previous_start - 0.5 - 1e-12);  // staggered: slots 1.1 s apart, jitter +-0.25 s
      previous_start = m.start;
      EXPECT_TRUE((m.displacement.cwiseAbs().array() <= p.max_displacement.array()).all());
      moved = moved.cwiseMax(m.displacement.cwiseAbs());
    }
    EXPECT_GT(moved.minCoeff(), 0.0);  // all 6 joints move
    const JointMotion end = evaluate_demonstration(s, 5.0);
    EXPECT_LT(end.theta_dot.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(evaluate_demonstration(s, 0.0).theta_dot, JointVector::Zero());
  }
}

TEST(RandomTeacher, EveryReturnedTeacherValidatesAndDiscardsAreCounted) {
  const WorldConfig scenario;
  const ValidTeachers v = draw_valid_teachers(scenario, 20, 3, {}, 5000);
  ASSERT_EQ(v.teachers.size(), 20u);
  ASSERT_EQ(v.candidate_index.size(), 20u);
  EXPECT_EQ(v.drawn, v.teachers.size() + v.discarded_total());
  RandomTeacherGenerator g(3, {}, scenario.demonstration.start_joints);
  for (std::size_t i = 0; i < v.teachers.size(); ++i) {
    WorldConfig c = scenario;
    c.demonstration = v.teachers[i];
    EXPECT_NO_THROW(validate(c)) << "teacher " << i;
    EXPECT_TRUE(same(v.teachers[i], g.candidate(v.candidate_index[i])));
    if (i > 0) {
      EXPECT_GT(v.candidate_index[i], v.candidate_index[i - 1]);
    }
  }
  // Each discarded candidate fails for the reason it was counted under: replay them all.
  std::array<std::uint64_t, kDemonstrationFaultCount> replay{};
  std::size_t next_valid = 0;
  for (std::uint64_t i = 0; i < v.drawn; ++i) {
    if (next_valid < v.candidate_index.size() && v.candidate_index[next_valid] == i) {
      ++next_valid;
      continue;
    }
    WorldConfig c = scenario;
    c.demonstration = g.candidate(i);
    const auto p = find_demonstration_problem(c);
    ASSERT_TRUE(p.has_value()) << "candidate " << i;
    ++replay[static_cast<std::size_t>(p->fault)];
    EXPECT_THROW(validate(c), ConfigError);
  }
  EXPECT_EQ(replay, v.discarded);
  std::printf("[ measured ] seed 3, built-in scenario: %llu drawn for 20 valid;",
              static_cast<unsigned long long>(v.drawn));
  for (DemonstrationFault f : kAllDemonstrationFaults)
    std::printf(" %s %llu", key(f), static_cast<unsigned long long>(v.discarded_for(f)));
  std::printf("\n");
  // Asking for more keeps the first ones (prefix-stable suites).
  const ValidTeachers more = draw_valid_teachers(scenario, 25, 3, {}, 5000);
  ASSERT_EQ(more.teachers.size(), 25u);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_TRUE(same(more.teachers[i], v.teachers[i]));
}

TEST(RandomTeacher, ScenarioLimitsDiscardByReason) {
  // Drives that cannot accelerate like a human teacher: every discard says so or is found earlier in a sample.
  WorldConfig slow;
  slow.drives.acceleration_limit = JointVector::Constant(1.0);
  const ValidTeachers v = draw_valid_teachers(slow, 3, 5, {}, 5000);
  EXPECT_GT(v.discarded_for(DemonstrationFault::kTooFastAcceleration), 0u);
  for (const DemonstrationSpec& t : v.teachers) {
    WorldConfig c = slow;
    c.demonstration = t;
    EXPECT_NO_THROW(validate(c));
  }
  // A camera too close for any of them: nothing valid within the draw budget, and every discard counted.
  WorldConfig close;
  close.camera = camera_at_distance(close.camera, 0.35);
  const ValidTeachers none = draw_valid_teachers(close, 2, 5, {}, 50);
  EXPECT_EQ(none.teachers.size(), 0u);
  EXPECT_EQ(none.drawn, 50u);
  EXPECT_EQ(none.discarded_total(), 50u);
  EXPECT_GT(none.discarded_for(DemonstrationFault::kOffSensorMargin), 0u);
}

TEST(RandomTeacher, WrittenTeacherReadsBackAsTheSameWorld) {
  const WorldConfig scenario;
  const ValidTeachers v = draw_valid_teachers(scenario, 1, 9, {}, 5000);
  ASSERT_EQ(v.teachers.size(), 1u);
  const std::string path = testing::TempDir() + "/random_teacher.csv";
  write_teacher_csv(path, v.teachers[0].submovements);
  WorldConfig a = scenario, b = scenario;
  a.demonstration = v.teachers[0];
  b.demonstration.submovements = read_teacher_csv(path);
  const World wa(a), wb(b);
  for (std::size_t k = 0; k < wa.demonstration().samples(); ++k) {
    ASSERT_EQ(wa.demonstration().x_d(k), wb.demonstration().x_d(k)) << k;
    ASSERT_EQ(wa.demonstration().jacobian_min(k), wb.demonstration().jacobian_min(k)) << k;
  }
  std::remove(path.c_str());
}

TEST(RandomTeacher, RejectsBadParameters) {
  const JointVector start = JointVector::Zero();
  auto bad = [&](auto edit) {
    RandomTeacherParameters p;
    edit(p);
    EXPECT_THROW(RandomTeacherGenerator(1, p, start), std::invalid_argument);
  };
  bad([](RandomTeacherParameters& p) { p.submovements = 0; });
  bad([](RandomTeacherParameters& p) { p.min_duration_s = 0.0; });
  bad([](RandomTeacherParameters& p) { p.max_duration_s = 1.0; });  // below the minimum
  bad([](RandomTeacherParameters& p) { p.max_duration_s = 6.0; });  // longer than the motion
  bad([](RandomTeacherParameters& p) { p.start_jitter_s = std::nan(""); });
  bad([](RandomTeacherParameters& p) { p.max_displacement(2) = -0.1; });
  JointVector nan_start = start;
  nan_start(0) = std::nan("");
  EXPECT_THROW(RandomTeacherGenerator(1, {}, nan_start), std::invalid_argument);
  RandomTeacherParameters longer;
  longer.motion_s = 6.0;
  EXPECT_THROW(draw_valid_teachers(WorldConfig{}, 1, 1, longer, 10), std::invalid_argument);
  WorldConfig broken;
  broken.tau = -1.0;
  EXPECT_THROW(draw_valid_teachers(broken, 1, 1, {}, 10), ConfigError);
}

}  // namespace
