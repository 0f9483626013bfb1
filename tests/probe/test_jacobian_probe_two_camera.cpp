// JacobianProbe for the two-camera image (vs::two_camera: N = 16 features,
// two cameras x four points x (u, v), M = 6 joints): the probe is a template
// over the image, and nothing in it is sized for one camera. On a cell whose
// cameras see the arm through a known linear map x(q) = x0 + A (q - q0)
// (16 x 6 A, 0.1 px of seeded noise, the probe_test_support cell's delay and
// drive lag), it measures A at every waypoint to the noise's precision, as
// JacobianProbe.RecoversTheJacobianAtEveryWaypoint does for the one-camera
// nonlinear map.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "ilc/core/visual_servo.hpp"
#include "probe_test_support.hpp"

namespace {

constexpr int kN = ilc::vs::two_camera::kFeatures;
constexpr int kM = ilc::vs::two_camera::kJoints;
static_assert(kN == 16 && kM == 6);
using Vn = Eigen::Matrix<double, kN, 1>;
using Vm = Eigen::Matrix<double, kM, 1>;
using Jac = Eigen::Matrix<double, kN, kM>;
using Image = ilc::loop::ServoImage<kN, kM>;
constexpr int kWaypoints = 6;
using Probe = ilc::probe::JacobianProbe<double, kN, kM, 8, Image>;

// Two cameras, each with four points near the centre of its 6.4 x 4.8 mm
// sensor; A about 1.5 mm/rad per element as in probe_test_support's map.
struct LinearTwoCameraMap {
  Vn x0;
  Vm q0;
  Jac a;
  LinearTwoCameraMap() {
    x0 << -1.0e-3, -0.8e-3, 1.0e-3, -0.8e-3, 1.0e-3, 0.8e-3, -1.0e-3, 0.8e-3,  // camera 1
        -0.7e-3, -0.5e-3, 0.9e-3, -0.6e-3, 0.8e-3, 0.7e-3, -0.6e-3, 0.5e-3;     // camera 2
    q0 << 0.1, -0.4, 0.8, 0.0, 0.5, -0.2;
    probe_test::Gaussian g(1234);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kM; ++j) a(i, j) = 1.5e-3 * (2.0 * g.uniform() - 1.0);
  }
  Vn features(const Vm& q) const { return x0 + a * (q - q0); }
  // probe_test::CameraMap's teacher: every joint moves by up to 0.24 rad.
  Vm teacher(double t) const {
    Vm q;
    for (int j = 0; j < kM; ++j) q(j) = q0(j) + 0.12 * (std::sin(0.4 * t * (1.0 + 0.15 * j) + 0.3 * j) - std::sin(0.3 * j));
    return q;
  }
};

// probe_test::ServoCell for this map: features with seeded noise, joints
// exactly, one period of transport, a first-order drive lag.
struct Cell {
  LinearTwoCameraMap camera;
  double period = 0.02, noise = 1e-6, lag = 0.03;
  probe_test::Gaussian gaussian{7};
  Vm q, velocity = Vm::Zero(), in_transit = Vm::Zero();
  Image image{};
  explicit Cell(const Vm& start) : q(start) {}
  void read() {
    const Vn x = camera.features(q);
    for (int i = 0; i < kN; ++i) image.features[static_cast<std::size_t>(i)] = x(i) + noise * gaussian.next();
    for (int j = 0; j < kM; ++j) image.joints[static_cast<std::size_t>(j)] = q(j);
  }
  void advance() {
    velocity += (1.0 - std::exp(-period / lag)) * (in_transit - velocity);
    q += period * velocity;
    for (int j = 0; j < kM; ++j) in_transit(j) = image.halt ? 0.0 : image.command[static_cast<std::size_t>(j)];
  }
};

struct ProbeRun {
  Cell cell;
  Probe probe;
  ilc::loop::UpdateResult last = ilc::loop::UpdateResult::kContinue;
  ProbeRun() : cell(LinearTwoCameraMap{}.teacher(0.0)), probe(cell.image, ilc::probe::ProbeSettings<double>{}, {}) {
    probe.set_start(cell.camera.teacher(0.0));
    for (int w = 0; w < kWaypoints; ++w)
      EXPECT_TRUE(probe.add_waypoint(50 * w, cell.camera.features(cell.camera.teacher(1.0 * w))));
    EXPECT_TRUE(probe.begin_trial());
    for (int k = 0; k < 40000; ++k) {
      cell.read();
      last = probe.update(static_cast<ilc::loop::Nanos>(k) * 20'000'000, 20'000'000);
      if (last != ilc::loop::UpdateResult::kContinue) break;
      cell.advance();
    }
  }
};

}  // namespace

// Every element of every waypoint's 16 x 6 fit within 5 true standard
// errors of A, and within 1 % of A's largest element; the fitted centre shows
// the waypoint's 16 features within 2 px. The true standard error is known
// here: the map is linear, so a row's residuals are only the image noise
// averaged over the frames (1e-6 / sqrt(14) m), and the fit's own estimate
// s_l of it (residual_sigma) is checked against that. The one-camera test
// bounds the error by 4 of the fit's estimated standard errors instead; with
// 16 poses and 7 parameters per row that estimate has 9 degrees of freedom,
// and over 576 elements a few |t_9| > 4 are expected (a row whose residuals
// happen to be small): 5 true standard errors is the honest bound for that
// many elements (|z| > 5 has probability 6e-7 each).
TEST(JacobianProbeTwoCamera, RecoversAKnown16x6LinearJacobianAtEveryWaypoint) {
  const auto r = std::make_unique<ProbeRun>();
  const Probe& probe = r->probe;
  const Jac& truth = r->cell.camera.a;
  const double sigma = r->cell.noise / std::sqrt(static_cast<double>(ilc::probe::ProbeSettings<double>{}.frames));
  ASSERT_EQ(r->last, ilc::loop::UpdateResult::kFinished) << ilc::probe::to_string(probe.failure().reason);
  EXPECT_EQ(probe.failure().reason, ilc::probe::ProbeFailure::kNone);
  EXPECT_EQ(probe.skipped(), 0);
  ASSERT_EQ(probe.waypoint_count(), kWaypoints);
  double worst_z = 0, worst_error = 0, sigma_lo = 1e300, sigma_hi = 0, sigma_sum = 0;
  for (int w = 0; w < kWaypoints; ++w) {
    const auto& wp = probe.waypoint(w);
    ASSERT_EQ(wp.poses, 16) << w;
    EXPECT_FALSE(wp.skipped);
    for (int i = 0; i < kN; ++i) {
      const double s_l = wp.fit.residual_sigma(i);
      ASSERT_GT(s_l, 0.0) << "waypoint " << w << ", row " << i;
      sigma_lo = std::min(sigma_lo, s_l);
      sigma_hi = std::max(sigma_hi, s_l);
      sigma_sum += s_l;
      for (int j = 0; j < kM; ++j) {
        const double err = std::abs(wp.fit.jacobian(i, j) - truth(i, j));
        const double true_se = wp.fit.standard_error(i, j) / s_l * sigma;  // sigma sqrt([(Q^T Q)^-1]_jj)
        EXPECT_LE(err, 5.0 * true_se) << "waypoint " << w << ", J(" << i << ", " << j << ")";
        worst_z = std::max(worst_z, err / true_se);
        worst_error = std::max(worst_error, err);
      }
    }
    EXPECT_LE((wp.fit.jacobian - truth).cwiseAbs().maxCoeff(), 0.01 * truth.cwiseAbs().maxCoeff()) << w;
    EXPECT_LE((r->cell.camera.features(wp.center) - wp.desired).cwiseAbs().maxCoeff(), 2e-5) << w;
  }
  // The fit's noise estimate, over the 96 rows: on average the averaged image noise.
  const double sigma_mean = sigma_sum / (kWaypoints * kN);
  EXPECT_GT(sigma_mean, 0.8 * sigma);
  EXPECT_LT(sigma_mean, 1.2 * sigma);
  std::printf("two-camera probe: %u cycles; J error at most %.2f true standard errors (%.2e); residual sigma "
              "%.2e .. %.2e, mean %.2e (averaged noise %.2e)\n",
              probe.cycles(), worst_z, worst_error, sigma_lo, sigma_hi, sigma_mean, sigma);
}
