// JacobianProbe end to end on a simulated servo cell (probe_test_support.hpp:
// 8 features, a smooth nonlinear map of 6 joints, 0.1 px of seeded noise, one
// period of actuation delay, a 30 ms drive lag, joints reported exactly):
// what it measures, where it goes, and how it stops.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "probe_test_support.hpp"

using namespace probe_test;
using ilc::loop::UpdateResult;
using ilc::probe::ProbeFailure;

namespace {

constexpr int kWaypoints = 6;
using SixProbe = Probe<8>;

// The teacher's waypoints every second (samples 0, 50, ..., 250 at 20 ms).
void add_teacher_waypoints(SixProbe& probe, const CameraMap& camera) {
  probe.set_start(camera.teacher(0.0));
  for (int w = 0; w < kWaypoints; ++w) ASSERT_TRUE(probe.add_waypoint(50 * w, camera.features(camera.teacher(1.0 * w))));
}

// Joint limits 0.03 rad beyond the teacher's range of each joint: the
// design (+-0.03 rad, 0.01 rad kept from each limit) has to shrink near them.
ilc::probe::ProbeLimits<double, kM> tight_limits(const CameraMap& camera) {
  ilc::probe::ProbeLimits<double, kM> l;
  Vm lo = camera.teacher(0.0), hi = lo;
  for (int i = 0; i <= 500; ++i) {
    const Vm q = camera.teacher(0.01 * i);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  l.joint_lower = lo - Vm::Constant(0.03);
  l.joint_upper = hi + Vm::Constant(0.03);
  return l;
}

double half(const ilc::probe::ProbeLimits<double, kM>& l, int i) { return i % 2 == 0 ? l.half_width : l.half_height; }

// The smallest distance of any feature to the sensor edge, and of any joint
// to its limits, over the poses given.
double edge_distance(const std::vector<Vn>& xs, const ilc::probe::ProbeLimits<double, kM>& l) {
  double d = 1e300;
  for (const Vn& x : xs)
    for (int i = 0; i < kN; ++i) d = std::min(d, half(l, i) - std::abs(x(i)));
  return d;
}
double limit_distance(const std::vector<Vm>& qs, const ilc::probe::ProbeLimits<double, kM>& l) {
  double d = 1e300;
  for (const Vm& q : qs) d = std::min(d, std::min((q - l.joint_lower).minCoeff(), (l.joint_upper - q).minCoeff()));
  return d;
}

// The averaged design poses of every measured waypoint: joints as measured,
// features noise-free from the camera map.
void design_poses(const SixProbe& probe, const CameraMap& camera, std::vector<Vm>& qs, std::vector<Vn>& xs) {
  for (int w = 0; w < probe.waypoint_count(); ++w) {
    const auto& wp = probe.waypoint(w);
    for (int p = 0; p < wp.poses; ++p) {
      qs.push_back(wp.pose_joints[static_cast<std::size_t>(p)]);
      xs.push_back(camera.features(wp.pose_joints[static_cast<std::size_t>(p)]));
    }
  }
}

// The probe along the teacher's waypoints on a fresh cell, run to its end.
struct TeacherRun {
  CameraMap camera;
  ilc::probe::ProbeLimits<double, kM> limits;
  ServoCell cell;
  SixProbe probe;
  RunRecord run;
  explicit TeacherRun(const ilc::probe::ProbeLimits<double, kM>& l)
      : limits(l), cell(camera.teacher(0.0)), probe(cell.image, ilc::probe::ProbeSettings<double>{}, limits) {
    add_teacher_waypoints(probe, camera);
    run = run_probe(probe, cell);
  }
};

}  // namespace

// It recovers J at every waypoint: each element within 4 of its own standard
// errors (plus 1e-6, 0.1 px per rad) of the true J at the fit's centre, and
// within 1 % of the largest element; the fitted centre shows the teacher's
// features within 2 px. Measured: at most 2.2 standard errors, 8.1e-6 of
// 1.5e-3 (0.5 %).
TEST(JacobianProbe, RecoversTheJacobianAtEveryWaypoint) {
  const auto t = std::make_unique<TeacherRun>(tight_limits(CameraMap{}));
  SixProbe& probe = t->probe;
  const RunRecord& run = t->run;
  const CameraMap& camera = t->camera;
  ASSERT_EQ(run.last, UpdateResult::kFinished) << ilc::probe::to_string(probe.failure().reason);
  EXPECT_TRUE(probe.finished());
  EXPECT_TRUE(probe.end_trial());
  EXPECT_TRUE(run.halted_at_end);
  EXPECT_EQ(probe.failure().reason, ProbeFailure::kNone);
  EXPECT_EQ(probe.skipped(), 0);
  double worst_ratio = 0, worst_error = 0;
  for (int w = 0; w < kWaypoints; ++w) {
    const auto& wp = probe.waypoint(w);
    ASSERT_EQ(wp.poses, 16) << w;
    EXPECT_FALSE(wp.skipped);
    const Jac truth = camera.jacobian(wp.fit.q_mean);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kM; ++j) {
        const double err = std::abs(wp.fit.jacobian(i, j) - truth(i, j)), se = wp.fit.standard_error(i, j);
        EXPECT_LE(err, 4.0 * se + 1e-6) << "waypoint " << w << ", J(" << i << ", " << j << ")";
        EXPECT_GT(se, 0.0);
        worst_ratio = std::max(worst_ratio, err / se);
        worst_error = std::max(worst_error, err);
      }
    EXPECT_LE((wp.fit.jacobian - truth).cwiseAbs().maxCoeff(), 0.01 * truth.cwiseAbs().maxCoeff()) << w;
    EXPECT_LE((camera.features(wp.center) - wp.desired).cwiseAbs().maxCoeff(), 2e-5) << w;
    EXPECT_LE(wp.first_cycle, wp.last_cycle);
  }
  std::printf("probe: %u cycles (moving %u, waiting %u, averaging %u); J error at most %.2f standard errors, %.2e\n",
              probe.cycles(), probe.time_use().moving, probe.time_use().waiting, probe.time_use().averaging, worst_ratio,
              worst_error);
  // The pilot (one joint at a time) gave the first model.
  EXPECT_EQ(probe.pilot_fit().poses, 12);
}

// Every cycle's joints inside the limits and features at least half the
// margin inside the sensor (what the probe checks on every measurement);
// every averaged design pose keeps the whole margin from the sensor edge and
// the joint margin from the limits (less what the drives leave of a move:
// they stand still to 2e-5 rad per period). The tight limits made designs
// shrink (measured: smallest design fraction < 1), so the limits were used.
TEST(JacobianProbe, EveryPoseStaysInsideTheJointLimitsAndTheSensorMargin) {
  const auto t = std::make_unique<TeacherRun>(tight_limits(CameraMap{}));
  const SixProbe& probe = t->probe;
  const RunRecord& run = t->run;
  const auto& limits = t->limits;
  ASSERT_EQ(run.last, UpdateResult::kFinished);
  EXPECT_GE(limit_distance(run.joints, limits), 0.0);
  EXPECT_GE(edge_distance(run.features, limits), 0.5 * limits.margin);
  std::vector<Vm> qs;
  std::vector<Vn> xs;
  design_poses(probe, t->camera, qs, xs);
  ASSERT_EQ(qs.size(), 16u * kWaypoints);
  EXPECT_GE(limit_distance(qs, limits), limits.joint_margin - 1e-4);
  EXPECT_GE(edge_distance(xs, limits), limits.margin);
  double smallest = 1;
  for (int w = 0; w < kWaypoints; ++w) smallest = std::min(smallest, probe.waypoint(w).design_fraction);
  std::printf("closest to a joint limit %.4f rad, to the sensor edge %.1f um (design poses %.4f rad, %.1f um); "
              "smallest design fraction %.2f\n",
              limit_distance(run.joints, limits), 1e6 * edge_distance(run.features, limits), limit_distance(qs, limits),
              1e6 * edge_distance(xs, limits), smallest);
  EXPECT_LT(smallest, 1.0);
}

namespace {

// A pose near q whose feature i shows `value`: Gauss-Newton on that feature alone.
Vm pose_with_feature(const CameraMap& camera, Vm q, int i, double value) {
  for (int it = 0; it < 20; ++it) {
    const Eigen::Matrix<double, 1, kM> g = camera.jacobian(q).row(i);
    q += g.transpose() * ((value - camera.features(q)(i)) / g.squaredNorm());
  }
  return q;
}

}  // namespace

// Waypoint 3's teacher pose moved so that v3 (feature 5) lies 2 um inside
// the margin: no design fits there, the waypoint is skipped (not measured,
// nothing unsafe visited) and the probe goes on to the others. Going there
// it keeps the margin up to center_tolerance (JacobianProbe::center_reached: a
// pose near x_d may lie that far inside it); measured: 205.7 um from the edge
// at the closest, the margin being 200 um.
TEST(JacobianProbe, AWaypointAtTheSensorEdgeIsSkipped) {
  const CameraMap camera;
  ServoCell cell(camera.teacher(0.0));
  const ilc::probe::ProbeLimits<double, kM> limits;
  SixProbe probe(cell.image, ilc::probe::ProbeSettings<double>{}, limits);
  probe.set_start(camera.teacher(0.0));
  for (int w = 0; w < kWaypoints; ++w) {
    Vm q = camera.teacher(1.0 * w);
    if (w == 3) q = pose_with_feature(camera, q, 5, limits.half_height - limits.margin - 2e-6);
    ASSERT_TRUE(probe.add_waypoint(50 * w, camera.features(q)));
  }
  const RunRecord run = run_probe(probe, cell);
  ASSERT_EQ(run.last, UpdateResult::kFinished) << ilc::probe::to_string(probe.failure().reason);
  EXPECT_EQ(probe.failure().reason, ProbeFailure::kNone);
  EXPECT_EQ(probe.skipped(), 1);
  for (int w = 0; w < kWaypoints; ++w) {
    EXPECT_EQ(probe.waypoint(w).skipped, w == 3) << w;
    EXPECT_EQ(probe.waypoint(w).poses, w == 3 ? 0 : 16) << w;
  }
  EXPECT_GE(edge_distance(run.features, limits), limits.margin - probe.settings().center_tolerance);
  std::vector<Vm> qs;
  std::vector<Vn> xs;
  design_poses(probe, camera, qs, xs);
  EXPECT_GE(edge_distance(xs, limits), limits.margin);
  std::printf("edge waypoint skipped; closest any feature came to the edge: %.1f um (margin %.0f um)\n",
              1e6 * edge_distance(run.features, limits), 1e6 * limits.margin);
}

namespace {

struct Stop {
  RunRecord run;
  SixProbe::Failure failure;
  bool end_trial = true;
  int measuring = -2;  // the waypoint being measured when the disturbance began (-1: start or pilot)
};

// A run whose cell is disturbed from cycle `from` on.
Stop disturbed_run(int from, std::function<void(ServoCell&)> disturbance) {
  const CameraMap camera;
  ServoCell cell(camera.teacher(0.0));
  SixProbe probe(cell.image, ilc::probe::ProbeSettings<double>{}, ilc::probe::ProbeLimits<double, kM>{});
  add_teacher_waypoints(probe, camera);
  Stop s;
  cell.disturb = [from, disturbance, &probe, &s](int cycle, ServoCell& c) {
    if (cycle == from) s.measuring = probe.current_waypoint();
    if (cycle >= from) disturbance(c);
  };
  s.run = run_probe(probe, cell);
  s.failure = probe.failure();
  s.end_trial = probe.end_trial();
  // Once stopped it stays stopped.
  EXPECT_EQ(probe.update(0, 0), UpdateResult::kError);
  EXPECT_TRUE(cell.image.halt);
  return s;
}

}  // namespace

// A NaN feature stops it at once: kError, halt set, the reason and the
// waypoint it was measuring (cycle 1500: waypoint 1 or later).
TEST(JacobianProbeStops, OnANonFiniteMeasurement) {
  const Stop s = disturbed_run(1500, [](ServoCell& c) { c.image.features[3] = NAN; });
  EXPECT_EQ(s.run.last, UpdateResult::kError);
  EXPECT_EQ(s.run.cycles, 1501);
  EXPECT_TRUE(s.run.halted_at_end);
  EXPECT_EQ(s.failure.reason, ProbeFailure::kNonFiniteInput);
  EXPECT_EQ(s.failure.waypoint, s.measuring);
  EXPECT_GE(s.measuring, 1);
  EXPECT_FALSE(s.end_trial);
  EXPECT_EQ(std::string(ilc::probe::to_string(s.failure.reason)), "non-finite measurement");
}

// A joint reported beyond its limit (here: joint 3 jumps 0.5 rad past +pi)
// stops it naming the joint and its value.
TEST(JacobianProbeStops, OnAJointBeyondItsLimit) {
  const Stop s = disturbed_run(900, [](ServoCell& c) { c.image.joints[2] = 3.14159265358979 + 0.5; });
  EXPECT_EQ(s.run.last, UpdateResult::kError);
  EXPECT_EQ(s.run.cycles, 901);
  EXPECT_TRUE(s.run.halted_at_end);
  EXPECT_EQ(s.failure.reason, ProbeFailure::kJointLimit);
  EXPECT_EQ(s.failure.joint, 2);
  EXPECT_DOUBLE_EQ(s.failure.value, 3.14159265358979 + 0.5);
  EXPECT_EQ(s.failure.waypoint, s.measuring);
  EXPECT_GE(s.measuring, 0);
  EXPECT_FALSE(s.end_trial);
}

// An arm that never stands still (joint 5 dithers by 1e-4 rad, five times
// the still tolerance, every period) gives kNotStill after
// max_still_periods, at the first pose it waits for.
TEST(JacobianProbeStops, OnAnArmThatNeverStandsStill) {
  const Stop s = disturbed_run(0, [](ServoCell& c) { c.q(4) += (c.image.joints[4] > c.camera.q0(4) ? -1e-4 : 1e-4); });
  EXPECT_EQ(s.run.last, UpdateResult::kError);
  EXPECT_TRUE(s.run.halted_at_end);
  EXPECT_EQ(s.failure.reason, ProbeFailure::kNotStill);
  EXPECT_LE(s.run.cycles, 200);
  EXPECT_FALSE(s.end_trial);
}

TEST(JacobianProbeStops, BeginTrialWithoutWaypointsIsRefused) {
  const CameraMap camera;
  ServoCell cell(camera.teacher(0.0));
  SixProbe probe(cell.image, ilc::probe::ProbeSettings<double>{}, ilc::probe::ProbeLimits<double, kM>{});
  probe.set_start(camera.teacher(0.0));
  EXPECT_FALSE(probe.begin_trial());
  EXPECT_EQ(probe.failure().reason, ProbeFailure::kNotConfigured);
  EXPECT_EQ(probe.update(0, 0), UpdateResult::kError);
  EXPECT_TRUE(cell.image.halt);
  // A first waypoint cannot be a guide (it gives the model); a non-finite one is refused.
  EXPECT_FALSE(probe.add_waypoint(0, camera.features(camera.teacher(0.0)), true));
  Vn bad = camera.features(camera.teacher(0.0));
  bad(2) = NAN;
  EXPECT_FALSE(probe.add_waypoint(0, bad));
  EXPECT_EQ(probe.waypoint_count(), 0);
  // With a waypoint it starts.
  ASSERT_TRUE(probe.add_waypoint(0, camera.features(camera.teacher(0.0))));
  EXPECT_TRUE(probe.begin_trial());
  EXPECT_EQ(probe.failure().reason, ProbeFailure::kNone);
  // A non-finite start is refused as well.
  Vm start = camera.teacher(0.0);
  start(1) = INFINITY;
  probe.set_start(start);
  EXPECT_FALSE(probe.begin_trial());
  EXPECT_EQ(probe.failure().reason, ProbeFailure::kNotConfigured);
}
