// Sanity check of the whole world: an oracle controller that knows the TRUE
// image Jacobian, u = J^+ (xdot_d + 13 e), e = x_d - x, tracks the
// demonstration with a small image error. If the demonstration, the camera and
// the drives were inconsistent (unreachable poses, wrong Jacobian, wrong
// sample timing) this would fail.
#include <gtest/gtest.h>

#include <cstdio>

#include "ilc/sim/world.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

struct TrackingResult {
  // ||h(teacher at k) - h(arm at k)|| (8-vector, metres on sensor), true features of both: with camera
  // latency x_d(k) is the teacher's image of an earlier sample, so it is not the comparison here.
  double max_image_error = 0.0;
  double max_point1_error = 0.0;    // [m]
  bool saturated = false;
  bool stopped = false;
  bool lost_view = false;
};

TrackingResult track_with_oracle(const WorldConfig& c) {
  World w(c);
  const Demonstration& d = w.demonstration();
  TrackingResult r;
  for (std::size_t k = 0; k + 1 < d.samples(); ++k) {
    const FeatureVector e = d.x_d(k) - w.camera_features();
    const ImageJacobian j = w.true_image_jacobian();
    const JointVector u = j.completeOrthogonalDecomposition().solve(d.xdot_d(k) + 13.0 * e);
    const DriveStepReport s = w.apply_joint_velocity(u);
    r.saturated = r.saturated || s.any_velocity_saturated();
    r.stopped = r.stopped || s.any_position_stopped();
    r.lost_view = r.lost_view || !w.features_visible();
    const FeatureVector teacher = w.model().camera().project(d.corners(k + 1)).image;
    r.max_image_error = std::max(r.max_image_error, (teacher - w.true_features().image).norm());
    r.max_point1_error = std::max(r.max_point1_error, w.point1_cartesian_error(k + 1).norm());
  }
  return r;
}

TEST(OracleTracking, TrueJacobianTracksTheDemonstration) {
  const TrackingResult r = track_with_oracle(WorldConfig{});
  std::printf("[ measured ] oracle (ideal drives, no noise, no latency): max image error %.3g m (eps_D = 3e-5), "
              "max point-1 Cartesian error %.3f mm\n",
              r.max_image_error, 1e3 * r.max_point1_error);
  EXPECT_LT(r.max_image_error, 1e-5);
  EXPECT_LT(r.max_point1_error, 5e-3);
  EXPECT_FALSE(r.saturated);
  EXPECT_FALSE(r.stopped);
  EXPECT_FALSE(r.lost_view);
}

TEST(OracleTracking, StaysInsidePermittedRegionWithLatencyLagAndNoise) {
  // The harder settings are still trackable by feedback alone, inside eps_M.
  WorldConfig c;
  c.sampling.latency_frames = 1;  // the demonstration recorded through this camera, as it is by default
  const TrackingResult lat = track_with_oracle(c);
  c.demonstration_latency = DemonstrationLatency::kNone;
  const TrackingResult lat_none = track_with_oracle(c);
  c = WorldConfig{};
  c.drives.lag_time_constant = 0.03;
  const TrackingResult lag = track_with_oracle(c);
  c = WorldConfig{};
  c.sampling.noise_px = 0.1;
  const TrackingResult noisy = track_with_oracle(c);
  std::printf("[ measured ] oracle max image error: latency 1 frame %.3g (x_d exact at k: %.3g), lag 30 ms %.3g, "
              "noise 0.1 px %.3g (m); point-1 error %.2f (%.2f) / %.2f / %.2f mm\n",
              lat.max_image_error, lat_none.max_image_error, lag.max_image_error, noisy.max_image_error,
              1e3 * lat.max_point1_error, 1e3 * lat_none.max_point1_error, 1e3 * lag.max_point1_error,
              1e3 * noisy.max_point1_error);
  EXPECT_LT(lat.max_image_error, 3e-4);
  EXPECT_LT(lat_none.max_image_error, 3e-4);
  EXPECT_LT(lag.max_image_error, 3e-4);
  EXPECT_LT(noisy.max_image_error, 3e-5);
  EXPECT_FALSE(lat.lost_view || lat_none.lost_view || lag.lost_view || noisy.lost_view);
}

}  // namespace
