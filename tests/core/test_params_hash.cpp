// The options of df6418d (LearningSignal::kJointSpace, trial_filter_hz,
// one_step_ahead_correction, correction_decay on both terms) keep what was
// there before them: a model with the new fields at their defaults has the
// params_hash() it had (so learned-state files stay valid), and the paper's
// law and the earlier options give the same bits. The pinned values were
// computed with the headers of d731a49 (the commit before the change) by
// this file's own code on x86-64 (GCC 12, -O3); the determinism rules of
// docs/timing.md, "2. Determinism", make them the same on every target.
#include <cstdint>

#include "ilc/core/visual_servo.hpp"
#include "test_support.hpp"

using namespace ilc_test;
using C = PlantController<>;

namespace {

// The configurations pinned: the paper's law with every law learning, the
// real-cell options that existed before (closed-loop signal, lead, decreasing
// learning gains), and plain (9) with innovation and K1. (The real-cell
// configuration had the in-flight prediction, correction damping and a gain
// floor too until those options were removed; its values below were computed
// without them by the code before the removal, so they pin that the removal
// changed nothing else.)
C::Params paper() {
  C::Params p = hand_params<C>();
  p.k2 = 3.0;
  p.solver_damping = ilc::default_solver_damping<double>();
  p.gains.velocity.gain = 2.0;
  p.gains.f_weights.gain = 0.5;
  p.gains.g_weights.gain = 0.5;
  return p;
}
C::Params real_cell() {
  C::Params p = paper();
  p.learning_signal = ilc::LearningSignal::kClosedLoop;
  p.sample_period = 0.02;
  p.learning_lead = 1;
  p.gain_decay = 0.5;
  return p;
}
C::Params plain() {
  C::Params p = paper();
  p.one_step_ahead = false;
  p.innovation_pole = 0.5;
  p.k1 << 0.5, 1.0;
  return p;
}

struct Hashes {
  std::uint64_t params, state, table;
};

// Three trials of 40 samples of measurements from a fixed linear
// congruential sequence (no libm: the same bits on every target) on the
// identity controller with G_hat = diag(1, 0.75) and xdot_d_hat(k) = (0.01 k,
// -0.005 k).
Hashes run(const C::Params& p) {
  auto c = identity_controller<C>(p, [](int k) { return Eigen::Vector2d(0.01 * k, -0.005 * k); }, nullptr, 0.75);
  Hashes h{c->model().params_hash(), 0, 0};
  std::uint64_t s = 12345;
  auto next = [&s] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0;
  };
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(c->begin_trial(), ilc::Status::kOk);
    C::StepOutput o;
    for (int k = 0; k < 40; ++k) {
      const double a = next();
      const Eigen::Vector2d x(0.02 * a, 0.02 * next());
      EXPECT_EQ(c->step(k, x, o), ilc::Status::kOk) << k;
    }
    C::Summary sum;
    EXPECT_EQ(c->end_trial(sum), ilc::Status::kOk);
  }
  h.state = c->state_hash();
  h.table = c->table_hash();
  return h;
}

// The new fields set explicitly to their defaults.
C::Params with_new_defaults(C::Params p) {
  p.one_step_ahead_correction = 1.0;
  p.trial_filter_hz = 0.0;
  return p;
}

}  // namespace

TEST(ParamsHash, NewFieldsAtTheirDefaultsKeepTheHashOfBefore) {
  EXPECT_EQ(ilc::vs::IlcNn<double>::Model{}.params_hash(), 0xe9255ccc7b2daed6ull);
  EXPECT_EQ(ilc::vs::IlcNn<float>::Model{}.params_hash(), 0x03a9cba1f0a74bf3ull);
  EXPECT_EQ(run(with_new_defaults(paper())).params, 0xe850869fcfa286bfull);
  EXPECT_EQ(run(with_new_defaults(real_cell())).params, 0x3cbfd9002bd6e94cull);
  EXPECT_EQ(run(with_new_defaults(plain())).params, 0x9a5ed06e6d1888e3ull);
  // -0.0 is an accepted cutoff ("off") and hashes as off.
  C::Params p = paper();
  p.trial_filter_hz = -0.0;
  C c;
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  EXPECT_EQ(c.model().params_hash(), 0xe850869fcfa286bfull);
}

// A field in use enters the hash (a learned state made with it is refused by
// a model without it), and so do the joint-space signal and the cutoff's value.
TEST(ParamsHash, NewFieldsEnterTheHashWhenUsed) {
  C::Params base = paper();
  base.sample_period = 0.02;
  C reference;
  ASSERT_EQ(reference.configure(base), ilc::Status::kOk);
  const std::uint64_t h0 = reference.model().params_hash();
  auto hash_of = [](const C::Params& p) {
    C c;
    EXPECT_EQ(c.configure(p), ilc::Status::kOk);
    return c.model().params_hash();
  };
  C::Params p = base;
  p.one_step_ahead_correction = 0.5;
  const std::uint64_t h_osa = hash_of(p);
  p = base;
  p.trial_filter_hz = 2.0;
  const std::uint64_t h_filter = hash_of(p);
  p.trial_filter_hz = 3.0;
  const std::uint64_t h_filter3 = hash_of(p);
  p = base;
  p.learning_signal = ilc::LearningSignal::kJointSpace;
  const std::uint64_t h_joint = hash_of(p);
  EXPECT_NE(h_osa, h0);
  EXPECT_NE(h_filter, h0);
  EXPECT_NE(h_filter3, h_filter);
  EXPECT_NE(h_joint, h0);
  EXPECT_NE(h_osa, h_filter);
}

// The paper's law and the options that existed before give the bits they
// gave at d731a49, with the new fields at their defaults.
TEST(ParamsHash, DefaultsKeepTheBitsOfTheLawsBefore) {
  const Hashes a = run(with_new_defaults(paper()));
  EXPECT_EQ(a.state, 0x1aa765b8b0d83466ull);
  EXPECT_EQ(a.table, 0xce5da8fe0f250b59ull);
  const Hashes b = run(with_new_defaults(real_cell()));
  EXPECT_EQ(b.state, 0x744c07665cc898e5ull);
  EXPECT_EQ(b.table, 0x6ccbdcc7950aa225ull);
  const Hashes c = run(with_new_defaults(plain()));
  EXPECT_EQ(c.state, 0x53e00e5364e5d83dull);
  EXPECT_EQ(c.table, 0x49c3deea0061ded2ull);
}
