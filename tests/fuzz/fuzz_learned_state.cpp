// Fuzz target: the learned-state decoder (core/include/ilc/core/learned_state_codec.hpp),
// the parser of --state files. Input: one mode byte, then the bytes to decode.
//   mode bit 0: decode as given, or with the trailing CRC-32 rewritten to match
//               (so that the header and content checks behind the CRC are
//               reached, not only the CRC);
//   mode bit 1: into a double controller (K = 6, constant kernel) or a float
//               one (K = 5, first-order kernel: kernel state in the rows).
// The invariants, checked for every input:
//   - decoding never crashes or reads out of bounds (ASan/UBSan);
//   - a rejected decode leaves state_hash() and model_hash() unchanged;
//   - an accepted one leaves a finite table inside the model's bounds, and
//     re-encoding it gives back exactly the input bytes.
//
// The seeds in corpus/learned_state/ are valid encodings of both controllers
// (trained a few trials on a synthetic plant) and a few corruptions of them,
// written by this file built as a program:
//   c++ -std=c++20 -ffp-contract=off -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_ALIGN_BYTES=0
//       -DEIGEN_MAX_STATIC_ALIGN_BYTES=0 -DILC_EIGEN_CONFIGURED=1 -DILC_FUZZ_SEED_WRITER
//       -Itests/fuzz -Icore/include -isystem /usr/include/eigen3 tests/fuzz/fuzz_learned_state.cpp
//       -o /tmp/seeds && /tmp/seeds tests/fuzz/corpus/learned_state     (one command line)
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "fuzz_check.hpp"
#include "ilc/core/ilc.hpp"

namespace {

template <typename S, int K, typename Kernel>
using Taylor = ilc::IlcController<S, 2, 2, K, ilc::TaylorBasis<S, 2>, Kernel>;
using Double = Taylor<double, 6, ilc::ConstantKernel<double>>;
using Float = Taylor<float, 5, ilc::FirstOrderKernel<float>>;

// A fixed model: a curved desired path, G_hat bounded around a rotation-ish
// matrix, initial weights at the lower bounds; then `trials` trials on a
// linear plant x(k+1) = x(k) + tau G u(k) (deterministic).
template <typename C>
void build(C& c, int trials) {
  using S = typename C::Scalar;
  typename C::Params p;
  p.eps_f.setConstant(S(1e-4));
  p.eps_d = S(1e-3);
  p.eps_m = S(0.5);
  p.gains.velocity.gain = S(10);
  p.gains.f_weights.gain = S(2);
  p.gains.g_weights.gain = S(2);
  p.sample_period = S(0.02);
  (void)c.configure(p);
  const S G[2][2] = {{S(1.0), S(0.2)}, {S(-0.1), S(0.8)}};
  for (int k = 0; k < C::kK; ++k) {
    ilc::Vec<S, 2> xd;
    xd << S(0.05) * S(k), S(0.01) * S(k * k);
    (void)c.set_desired(k, xd);
    typename C::Row lo = C::Row::constant(-std::numeric_limits<S>::infinity());
    typename C::Row hi = C::Row::constant(std::numeric_limits<S>::infinity());
    typename C::Row w;
    for (int l = 0; l < 2; ++l)
      for (int j = 0; j < 2; ++j) {
        const S g = G[l][j];
        lo.W_l[static_cast<std::size_t>(l)](0, j) = g - S(0.5) * (g < 0 ? -g : g);
        hi.W_l[static_cast<std::size_t>(l)](0, j) = g + S(0.5) * (g < 0 ? -g : g);
        w.W_l[static_cast<std::size_t>(l)](0, j) = lo.W_l[static_cast<std::size_t>(l)](0, j);
      }
    (void)c.set_row_bounds(k, lo, hi);
    (void)c.set_row_weights(k, w);
  }
  for (int t = 0; t < trials; ++t) {
    if (c.begin_trial() != ilc::Status::kOk) return;
    ilc::Vec<S, 2> x = c.desired().at(0);
    for (int k = 0; k < C::kK; ++k) {
      typename C::StepOutput out;
      if (c.step(k, x, out) != ilc::Status::kOk || out.trial_finished) break;
      x(0) += S(0.02) * (G[0][0] * out.command(0) + G[0][1] * out.command(1));
      x(1) += S(0.02) * (G[1][0] * out.command(0) + G[1][1] * out.command(1));
    }
    typename C::Summary sum;
    (void)c.end_trial(sum);
  }
}

template <typename C>
std::vector<unsigned char> encode(const C& c) {
  std::vector<unsigned char> b(C::learned_state_size());
  std::size_t size = 0;
  (void)c.save_learned_state(b.data(), b.size(), size);
  return b;
}

[[maybe_unused]] void reseal(std::vector<unsigned char>& b) {
  if (b.size() < 4) return;
  const std::uint32_t crc = ilc::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<unsigned char>(crc >> (8 * i));
}

template <typename C>
bool table_inside_bounds(const C& c) {
  for (int k = 0; k < C::kK; ++k) {
    const auto* row = c.table().row(k);
    for (int i = 0; i < C::Table::kRowScalars; ++i) {
      if (!ilc::is_finite(row[i])) return false;
      if (i < C::kWeights && !(row[i] >= c.bounds().lower(k, i) && row[i] <= c.bounds().upper(k, i))) return false;
    }
  }
  return true;
}

template <typename C>
void check(C& c, const std::vector<unsigned char>& pristine, const std::vector<unsigned char>& input) {
  const std::uint64_t state = c.state_hash(), model = c.model_hash();
  const ilc::LearnedStateStatus s = c.load_learned_state(input.data(), input.size());
  ILC_FUZZ_CHECK(c.model_hash() == model);
  if (s != ilc::LearnedStateStatus::kOk) {
    ILC_FUZZ_CHECK(c.state_hash() == state);
    return;
  }
  ILC_FUZZ_CHECK(table_inside_bounds(c));
  ILC_FUZZ_CHECK(encode(c) == input);
  // back to the pristine state for the next input (it always loads)
  ILC_FUZZ_CHECK(c.load_learned_state(pristine.data(), pristine.size()) == ilc::LearnedStateStatus::kOk);
}

struct Fixture {
  Fixture() {
    build(*d, 3);
    build(*f, 3);
    d_bytes = encode(*d);
    f_bytes = encode(*f);
  }
  std::unique_ptr<Double> d = std::make_unique<Double>();
  std::unique_ptr<Float> f = std::make_unique<Float>();
  std::vector<unsigned char> d_bytes, f_bytes;
};

}  // namespace

#ifndef ILC_FUZZ_SEED_WRITER

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fx;
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  std::vector<unsigned char> input(data + 1, data + size);
  if (mode & 1) reseal(input);
  if (mode & 2) check(*fx.f, fx.f_bytes, input);
  else check(*fx.d, fx.d_bytes, input);
  return 0;
}

#else  // the seed writer

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
void write(const std::string& dir, const char* name, std::uint8_t mode, const std::vector<unsigned char>& b) {
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::perror(path.c_str());
  if (f == nullptr) std::exit(1);
  std::fputc(mode, f);
  std::fwrite(b.data(), 1, b.size(), f);
  if (std::fclose(f) != 0) std::exit(1);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  Fixture fx;
  write(dir, "valid_double", 0, fx.d_bytes);
  write(dir, "valid_float_first_order", 2, fx.f_bytes);
  auto b = fx.d_bytes;
  b[b.size() / 2] ^= 0x10;
  write(dir, "bit_flip_double", 0, b);
  write(dir, "resealed_changed_weight", 1, b);
  b = fx.d_bytes;
  b.resize(b.size() - 7);
  write(dir, "truncated_double", 0, b);
  b = fx.d_bytes;
  b[28] = 5;  // trajectory length 5
  write(dir, "resealed_other_length", 1, b);
  b = fx.f_bytes;
  b[48] = 0xFF;  // segment end out of range
  write(dir, "resealed_float_segment_end", 3, b);
  write(dir, "float_into_double", 0, fx.f_bytes);
  return 0;
}

#endif
