// The persisted learned state (learned_state_codec.hpp): round trips are bit
// identical and training on after a load is training on without one; every
// single-bit flip and every truncation is rejected; each header field that
// differs is named; content that is not finite, outside the bounds or out of
// range is refused; and a rejected load leaves the destination unchanged.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/core/ilc.hpp"
#include "synthetic_plant.hpp"

namespace {

using ilc::LearnedStateStatus;
using ilc_test::SyntheticPlant;

constexpr double kTau = 0.02;

template <typename S, int K, typename Kernel = ilc::ConstantKernel<S>, int N = 2, int M = 2,
          typename Basis = ilc::TaylorBasis<S, N>>
using Ctl = ilc::IlcController<S, N, M, K, Basis, Kernel>;

struct Options {
  double k2 = 3.0;
  int length = 0;             // 0: K
  double desired_shift = 0;   // added to x_d(last sample)
  double bound_fraction = 0.5;
  bool extended = false;      // learning lead, decreasing gains: the per-row counts matter
};

// Configure c on the synthetic plant (2 x 2; larger N, M: the extra
// coordinates are constant). Initial weights: G_hat at its lower bounds.
template <typename C>
void setup(C& c, const Options& o = {}) {
  using S = typename C::Scalar;
  constexpr int N = C::kN, M = C::kM, K = C::kK;
  const SyntheticPlant plant{K * kTau};
  typename C::Params p;
  p.eps_f.setConstant(S(1e-4));
  p.eps_d = S(1e-3);
  p.eps_m = S(0.05);
  p.k2 = S(o.k2);
  p.gains.velocity.gain = S(10);
  p.gains.f_weights.gain = S(2);
  p.gains.g_weights.gain = S(2);
  p.length = o.length;
  p.sample_period = S(kTau);
  if (o.extended) {
    p.learning_lead = 1;
    p.gain_decay = S(0.5);
  }
  ASSERT_EQ(c.configure(p), ilc::Status::kOk);
  for (int k = 0; k < c.length(); ++k) {
    const double t = k * kTau;
    ilc::Vec<S, N> xd = ilc::Vec<S, N>::Zero();
    const Eigen::Vector2d d = plant.desired(t);
    xd(0) = S(d(0));
    xd(1) = S(d(1));
    if (k == c.length() - 1) xd(0) += S(o.desired_shift);
    ASSERT_EQ(c.set_desired(k, xd), ilc::Status::kOk);
    const Eigen::Matrix2d G = SyntheticPlant::g(t, d, plant.period);
    typename C::Row lo = C::Row::constant(-std::numeric_limits<S>::infinity());
    typename C::Row hi = C::Row::constant(std::numeric_limits<S>::infinity());
    typename C::Row w;
    for (int l = 0; l < N; ++l)
      for (int j = 0; j < M; ++j) {
        const double g = l < 2 && j < 2 ? G(l, j) : (l == j ? 1.0 : 0.0);
        lo.W_l[static_cast<std::size_t>(l)](0, j) = S(g - o.bound_fraction * std::abs(g));
        hi.W_l[static_cast<std::size_t>(l)](0, j) = S(g + o.bound_fraction * std::abs(g));
        w.W_l[static_cast<std::size_t>(l)](0, j) = lo.W_l[static_cast<std::size_t>(l)](0, j);
      }
    ASSERT_EQ(c.set_row_bounds(k, lo, hi), ilc::Status::kOk);
    ASSERT_EQ(c.set_row_weights(k, w), ilc::Status::kOk);
  }
}

// One trial on the plant (in double; the controller sees its scalar type).
// Returns the commands it gave, for comparisons.
template <typename C>
std::vector<double> trial(C& c) {
  using S = typename C::Scalar;
  constexpr int N = C::kN, K = C::kK;
  const SyntheticPlant plant{K * kTau};
  std::vector<double> commands;
  EXPECT_EQ(c.begin_trial(), ilc::Status::kOk);
  Eigen::Vector2d x = plant.desired(0.0);
  for (int k = 0; k < c.length(); ++k) {
    ilc::Vec<S, N> xs = ilc::Vec<S, N>::Zero();
    xs(0) = S(x(0));
    xs(1) = S(x(1));
    typename C::StepOutput out;
    const ilc::Status s = c.step(k, xs, out);
    EXPECT_EQ(s, ilc::Status::kOk) << "k=" << k;
    if (s != ilc::Status::kOk) break;
    for (int j = 0; j < C::kM; ++j) commands.push_back(static_cast<double>(out.command(j)));
    if (out.trial_finished) break;
    x = plant.advance(k * kTau, x, Eigen::Vector2d(double(out.command(0)), double(out.command(1))), kTau);
  }
  typename C::Summary sum;
  EXPECT_EQ(c.end_trial(sum), ilc::Status::kOk);
  commands.push_back(sum.events);
  commands.push_back(sum.segment_end_after);
  return commands;
}

template <typename C>
std::vector<unsigned char> save(const C& c) {
  std::vector<unsigned char> buf(C::learned_state_size());
  std::size_t size = 0;
  EXPECT_EQ(c.save_learned_state(buf.data(), buf.size(), size), LearnedStateStatus::kOk);
  EXPECT_EQ(size, buf.size());
  return buf;
}

// A controller set up like setup(o) and trained `trials` trials.
template <typename C>
std::unique_ptr<C> trained(int trials, const Options& o = {}) {
  auto c = std::make_unique<C>();
  setup(*c, o);
  for (int i = 0; i < trials; ++i) trial(*c);
  return c;
}

// Rewrite the CRC after a deliberate change (a forged but intact encoding).
void reseal(std::vector<unsigned char>& b) {
  const std::uint32_t crc = ilc::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<unsigned char>(crc >> (8 * i));
}
void put_u32(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * i));
}

// Load must fail with `expect` and leave the destination as it was.
template <typename C>
void expect_refused(C& dst, const std::vector<unsigned char>& b, LearnedStateStatus expect) {
  const std::uint64_t state = dst.state_hash(), model = dst.model_hash();
  EXPECT_EQ(dst.load_learned_state(b.data(), b.size()), expect) << ilc::to_string(expect);
  EXPECT_EQ(dst.state_hash(), state);
  EXPECT_EQ(dst.model_hash(), model);
}

// --- sizes --------------------------------------------------------------------------

// The paper's size (n = 8, m = 6, L = 9, K = 251): 512 weights per row.
using PaperFloat = ilc::IlcController<float, 8, 6, 251, ilc::TaylorBasis<float, 8>, ilc::ConstantKernel<float>>;
using PaperDouble = ilc::IlcController<double, 8, 6, 251, ilc::TaylorBasis<double, 8>, ilc::ConstantKernel<double>>;
static_assert(PaperFloat::learned_state_size() == 64 + 251 * 512 * 4 + 251 * 2 + 4);
static_assert(PaperFloat::learned_state_size() == 514618);
static_assert(PaperDouble::learned_state_size() == 1028666);
static_assert(ilc::learned_state_size<typename PaperDouble::Model>() == PaperDouble::learned_state_size());
using PaperDoubleFirstOrder =
    ilc::IlcController<double, 8, 6, 251, ilc::TaylorBasis<double, 8>, ilc::FirstOrderKernel<double>>;
static_assert(PaperDoubleFirstOrder::learned_state_size() == 64 + 251 * 1024 * 8 + 251 * 2 + 4);

// --- round trips, typed over the scalar ------------------------------------------------

template <typename S>
class LearnedStateRoundTrip : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LearnedStateRoundTrip, Scalars);

template <typename C>
void round_trip_then_train_on(const Options& o) {
  auto a = trained<C>(4, o);  // cut, extension, ... whatever the plant gives in 4 trials
  ASSERT_GT(a->trials_learned(0), 0);  // the per-row counts are not trivially zero
  const std::vector<unsigned char> bytes = save(*a);
  // A fresh controller of the same model, with untrained initial weights.
  auto b = std::make_unique<C>();
  setup(*b, o);
  ASSERT_NE(b->state_hash(), a->state_hash());
  ASSERT_EQ(b->load_learned_state(bytes.data(), bytes.size()), LearnedStateStatus::kOk);
  EXPECT_EQ(b->state_hash(), a->state_hash());
  EXPECT_EQ(b->table_hash(), a->table_hash());
  EXPECT_EQ(b->training().trials(), 4);
  EXPECT_EQ(b->segment_end(), a->segment_end());
  EXPECT_EQ(b->training().trajectory_complete(), a->training().trajectory_complete());
  for (int k = 0; k < C::kK; ++k) EXPECT_EQ(b->trials_learned(k), a->trials_learned(k));
  EXPECT_EQ(save(*b), bytes);  // the re-encoding is the same bytes
  // Training on: the same commands, summaries and states, trial after trial.
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(trial(*a), trial(*b)) << "trial " << i;
    EXPECT_EQ(a->state_hash(), b->state_hash()) << "trial " << i;
  }
  EXPECT_EQ(a->training().trials(), 8);
}

TYPED_TEST(LearnedStateRoundTrip, PaperLawIsBitIdenticalAndTrainsOnIdentically) {
  round_trip_then_train_on<Ctl<TypeParam, 51>>(Options{});
}

TYPED_TEST(LearnedStateRoundTrip, FirstOrderKernelLeadAndDecreasingGainsAreBitIdentical) {
  Options o;
  o.extended = true;  // the per-row counts and the kernel state are part of the state
  round_trip_then_train_on<Ctl<TypeParam, 51, ilc::FirstOrderKernel<TypeParam>>>(o);
}

TYPED_TEST(LearnedStateRoundTrip, AnUntrainedStateRoundTrips) {
  using C = Ctl<TypeParam, 8>;
  C a;
  setup(a);
  const auto bytes = save(a);
  auto b = trained<C>(2);
  ASSERT_EQ(b->load_learned_state(bytes.data(), bytes.size()), LearnedStateStatus::kOk);
  EXPECT_EQ(b->state_hash(), a.state_hash());
  EXPECT_EQ(b->training().trials(), 0);
}

// --- damage -----------------------------------------------------------------------------

template <typename C>
void every_bit_flip_rejected() {
  auto src = trained<C>(3);
  const auto bytes = save(*src);
  auto dst = trained<C>(1);  // another state of the same model
  const std::uint64_t before = dst->state_hash();
  std::size_t refused = 0;
  std::vector<unsigned char> b = bytes;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      b[i] = static_cast<unsigned char>(bytes[i] ^ (1u << bit));
      const LearnedStateStatus s = dst->load_learned_state(b.data(), b.size());
      if (s != LearnedStateStatus::kOk) ++refused;
      else ADD_FAILURE() << "accepted a flip of bit " << bit << " of byte " << i;
      if (dst->state_hash() != before) {
        ADD_FAILURE() << "byte " << i << " bit " << bit << " changed the destination";
        return;
      }
    }
    b[i] = bytes[i];
  }
  EXPECT_EQ(refused, 8 * bytes.size());
  // and the undamaged encoding still loads
  EXPECT_EQ(dst->load_learned_state(bytes.data(), bytes.size()), LearnedStateStatus::kOk);
  EXPECT_EQ(dst->state_hash(), src->state_hash());
}

TEST(LearnedStateDamage, EverySingleBitFlipIsRejectedDouble) { every_bit_flip_rejected<Ctl<double, 6>>(); }
TEST(LearnedStateDamage, EverySingleBitFlipIsRejectedFloat) { every_bit_flip_rejected<Ctl<float, 6>>(); }

template <typename C>
void every_truncation_rejected() {
  auto src = trained<C>(3);
  const auto bytes = save(*src);
  auto dst = trained<C>(1);
  const std::uint64_t before = dst->state_hash();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_EQ(dst->load_learned_state(bytes.data(), n), LearnedStateStatus::kTruncated) << n << " bytes";
    ASSERT_EQ(dst->state_hash(), before) << n << " bytes";
  }
  std::vector<unsigned char> longer = bytes;
  longer.push_back(0);
  expect_refused(*dst, longer, LearnedStateStatus::kTrailingBytes);
}

TEST(LearnedStateDamage, EveryTruncationIsRejectedDouble) { every_truncation_rejected<Ctl<double, 6>>(); }
TEST(LearnedStateDamage, EveryTruncationIsRejectedFloat) { every_truncation_rejected<Ctl<float, 6>>(); }

TEST(LearnedStateDamage, OtherBytesAreNotAState) {
  auto dst = trained<Ctl<double, 6>>(1);
  std::vector<unsigned char> b(Ctl<double, 6>::learned_state_size(), 0);
  expect_refused(*dst, b, LearnedStateStatus::kBadMagic);
  auto bytes = save(*dst);
  bytes[0] ^= 0x20;  // 'I' -> 'i'
  expect_refused(*dst, bytes, LearnedStateStatus::kBadMagic);
}

// --- header fields --------------------------------------------------------------------------

template <typename From, typename To>
void mismatch(LearnedStateStatus expect, const Options& from = {}, const Options& to = {}) {
  auto src = trained<From>(2, from);
  const auto bytes = save(*src);
  auto dst = trained<To>(1, to);
  expect_refused(*dst, bytes, expect);
}

TEST(LearnedStateHeader, EachDifferingFieldIsNamed) {
  using D = Ctl<double, 6>;
  mismatch<Ctl<float, 6>, D>(LearnedStateStatus::kScalarMismatch);
  mismatch<Ctl<double, 6, ilc::FirstOrderKernel<double>>, D>(LearnedStateStatus::kKernelMismatch);
  mismatch<Ctl<double, 6, ilc::ConstantKernel<double>, 3, 2>, D>(LearnedStateStatus::kNMismatch);
  mismatch<Ctl<double, 6, ilc::ConstantKernel<double>, 2, 3>, D>(LearnedStateStatus::kMMismatch);
  mismatch<Ctl<double, 6, ilc::ConstantKernel<double>, 2, 2, ilc::GaussianRbfBasis<double, 2, 4>>, D>(
      LearnedStateStatus::kLMismatch);
  mismatch<Ctl<double, 7>, D>(LearnedStateStatus::kKMismatch);
  Options shorter;
  shorter.length = 5;
  mismatch<D, D>(LearnedStateStatus::kLengthMismatch, shorter, Options{});
  Options k2;
  k2.k2 = 2.5;
  mismatch<D, D>(LearnedStateStatus::kParamsMismatch, k2, Options{});
  Options trajectory;
  trajectory.desired_shift = 1e-9;
  mismatch<D, D>(LearnedStateStatus::kModelMismatch, trajectory, Options{});
  Options bounds;
  bounds.bound_fraction = 0.4;
  mismatch<D, D>(LearnedStateStatus::kModelMismatch, bounds, Options{});
  EXPECT_STREQ(ilc::field_name(LearnedStateStatus::kParamsMismatch), "params");
  EXPECT_STREQ(ilc::field_name(LearnedStateStatus::kLengthMismatch), "length");
}

TEST(LearnedStateHeader, AnotherVersionIsNamed) {
  auto dst = trained<Ctl<double, 6>>(1);
  auto b = save(*dst);
  b[8] = 2;  // version 2, intact
  reseal(b);
  expect_refused(*dst, b, LearnedStateStatus::kVersionMismatch);
}

TEST(LearnedStateHeader, TheFormatIsLittleEndianAsDocumented) {
  using C = Ctl<double, 6>;
  auto c = trained<C>(2);
  const auto b = save(*c);
  auto u32 = [&](std::size_t at) {
    return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
           std::uint32_t(b[at + 3]) << 24;
  };
  EXPECT_EQ(std::memcmp(b.data(), "ILCS", 4), 0);
  EXPECT_EQ(u32(4), b.size());
  EXPECT_EQ(b[8] | b[9] << 8, 1);
  EXPECT_EQ(b[10], 8);
  EXPECT_EQ(b[11], 0);
  EXPECT_EQ(u32(12), 2u);
  EXPECT_EQ(u32(16), 2u);
  EXPECT_EQ(u32(20), 3u);
  EXPECT_EQ(u32(24), 6u);
  EXPECT_EQ(u32(28), 6u);
  EXPECT_EQ(static_cast<int>(u32(48)), c->segment_end());
  EXPECT_EQ(static_cast<int>(u32(52)), 2);
  EXPECT_EQ(u32(b.size() - 4), ilc::crc32(b.data(), b.size() - 4));
  // row 0's first weight, xdot_d_hat(0), as its IEEE bit pattern
  double w0;
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = bits << 8 | b[64 + static_cast<std::size_t>(i)];
  std::memcpy(&w0, &bits, 8);
  EXPECT_EQ(w0, c->table().row(0)[0]);
}

// --- content (intact encodings that no controller could have written) ------------------------

TEST(LearnedStateContent, NonFiniteOutOfBoundsAndOutOfRangeAreRefused) {
  using C = Ctl<double, 6>;
  auto dst = trained<C>(1);
  const auto good = save(*trained<C>(2));
  constexpr std::size_t kRows = 64;
  constexpr std::size_t kRowBytes = C::Table::kRowScalars * sizeof(double);
  auto forged = [&](auto&& change, LearnedStateStatus expect) {
    auto b = good;
    change(b);
    reseal(b);
    expect_refused(*dst, b, expect);
  };
  auto put_f64 = [](std::vector<unsigned char>& b, std::size_t at, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(bits >> (8 * i));
  };
  // The first W_l element (G_hat(0, 0)) of row 3 is bounded: offset n + n L.
  const std::size_t g00 = kRows + 3 * kRowBytes + (2 + 2 * 3) * sizeof(double);
  forged([&](auto& b) { put_f64(b, g00, std::numeric_limits<double>::quiet_NaN()); },
         LearnedStateStatus::kNonFiniteContent);
  forged([&](auto& b) { put_f64(b, kRows, std::numeric_limits<double>::infinity()); },
         LearnedStateStatus::kNonFiniteContent);
  forged([&](auto& b) { put_f64(b, g00, 1e6); }, LearnedStateStatus::kOutsideBounds);
  forged([&](auto& b) { put_u32(b, 48, 6); }, LearnedStateStatus::kOutOfRangeContent);           // segment end = length
  forged([&](auto& b) { put_u32(b, 48, 0xFFFFFFFFu); }, LearnedStateStatus::kOutOfRangeContent);  // -1
  forged([&](auto& b) { put_u32(b, 52, 0x80000000u); }, LearnedStateStatus::kOutOfRangeContent);  // negative trials
  forged([&](auto& b) { put_u32(b, 56, 7); }, LearnedStateStatus::kOutOfRangeContent);            // next sample
  forged([&](auto& b) { b[60] = 2; }, LearnedStateStatus::kOutOfRangeContent);                    // complete flag
  forged([&](auto& b) { b[62] = 1; }, LearnedStateStatus::kOutOfRangeContent);                    // reserved
  forged(
      [&](auto& b) {
        b[60] = 1;  // complete with a segment that does not end at the last sample
        put_u32(b, 48, 2);
      },
      LearnedStateStatus::kOutOfRangeContent);
  // A forged total size with a matching CRC over the shorter range.
  auto b = good;
  b.resize(b.size() - 2);
  put_u32(b, 4, static_cast<std::uint32_t>(b.size()));
  reseal(b);
  expect_refused(*dst, b, LearnedStateStatus::kTruncated);
}

// --- preconditions --------------------------------------------------------------------------

TEST(LearnedStatePreconditions, OnlyBetweenTrialsAndIntoABufferThatFits) {
  using C = Ctl<double, 6>;
  auto c = trained<C>(2);
  const auto bytes = save(*c);
  std::vector<unsigned char> small(bytes.size() - 1, 0xAB);
  std::size_t size = 0;
  EXPECT_EQ(c->save_learned_state(small.data(), small.size(), size), LearnedStateStatus::kBufferTooSmall);
  EXPECT_EQ(small, std::vector<unsigned char>(bytes.size() - 1, 0xAB));  // nothing written
  ASSERT_EQ(c->begin_trial(), ilc::Status::kOk);
  std::vector<unsigned char> buf(bytes.size());
  EXPECT_EQ(c->save_learned_state(buf.data(), buf.size(), size), LearnedStateStatus::kNotIdle);
  expect_refused(*c, bytes, LearnedStateStatus::kNotIdle);
}

// A data object trained against a model elsewhere is encoded against its own
// model only: with another model of another length it is not bound.
TEST(LearnedStatePreconditions, DataOfAnotherLengthIsNotBound) {
  using C = Ctl<double, 6>;
  auto c = trained<C>(1);
  Options shorter;
  shorter.length = 4;
  C other;
  setup(other, shorter);
  std::vector<unsigned char> buf(C::learned_state_size());
  std::size_t size = 0;
  EXPECT_EQ(ilc::encode_learned_state(other.model(), c->data(), buf.data(), buf.size(), size),
            LearnedStateStatus::kNotBound);
}

}  // namespace
