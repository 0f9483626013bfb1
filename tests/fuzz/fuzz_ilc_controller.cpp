// Fuzz target: IlcController's API (core/include/ilc/core/ilc_controller.hpp)
// driven by arbitrary call sequences - configure, set_desired, set_row_bounds,
// set_row_weights, begin_trial, step, end_trial - with arbitrary values (NaN,
// Inf, subnormals, huge), on several small instantiations (sizes, float and
// double, both kernels, Taylor and Gaussian bases, tall and wide G).
// The documented invariant, checked after every call:
//   - a rejected call leaves state_hash() and model_hash() unchanged;
//   - a call that returns kOk leaves the whole table finite, and a step's
//     command and error_norm are finite.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"
#include "ilc/core/ilc.hpp"

namespace {

using ilc_fuzz::Input;

template <typename C>
bool table_finite(const C& c) {
  using S = typename C::Scalar;
  for (int k = 0; k < C::kK; ++k) {
    const S* p = c.table().row(k);
    for (int i = 0; i < C::Table::kRowScalars; ++i)
      if (!ilc::is_finite(p[i])) return false;
  }
  return true;
}

template <typename S, int R>
ilc::Vec<S, R> vec(Input& in, bool near_zero) {
  ilc::Vec<S, R> v;
  for (int i = 0; i < R; ++i) v(i) = near_zero ? S(static_cast<int>(in.byte() % 9) - 4) * S(1e-5) : in.scalar<S>();
  return v;
}

template <typename C>
typename C::Row row(Input& in) {
  using S = typename C::Scalar;
  typename C::Row r;
  switch (in.index(4)) {
    case 0: return C::Row::constant(in.scalar<S>());
    case 1: {  // one special element in a sane row
      S flat[C::kWeights];
      for (int e = 0; e < C::kWeights; ++e) flat[e] = S(0);
      flat[in.index(C::kWeights)] = in.scalar<S>();
      r.from_flat(flat);
      return r;
    }
    case 2: {  // G_hat = I-ish (so that steps succeed), the rest small
      for (int l = 0; l < C::kN && l < C::kM; ++l) r.W_l[static_cast<std::size_t>(l)](0, l) = S(1);
      r.xdot_d_hat(in.index(C::kN)) = in.scalar<S>();
      return r;
    }
    default: {
      S flat[C::kWeights];
      for (int e = 0; e < C::kWeights; ++e) flat[e] = in.scalar<S>();
      r.from_flat(flat);
      return r;
    }
  }
}

template <typename C>
typename C::Params params(Input& in) {
  using S = typename C::Scalar;
  typename C::Params p;
  p.eps_f.setConstant(S(1e-4));
  p.eps_d = S(1e-3);
  p.eps_m = S(0.05);
  p.length = 2 + in.index(C::kK - 1);
  p.initial_segment_end = in.flag() ? -1 : 1 + in.index(p.length - 1);
  p.one_step_ahead = in.flag();
  p.generalisation = static_cast<ilc::Generalisation>(in.index(3));
  p.generalisation_window = 1 + in.index(3);
  const int mutations = in.index(4);
  for (int m = 0; m < mutations; ++m) {
    const S v = in.scalar<S>();
    switch (in.index(12)) {
      case 0: p.eps_f(in.index(C::kN)) = v; break;
      case 1: p.eps_m = v; break;
      case 2: p.eps_d = v; break;
      case 3: p.k2 = v; break;
      case 4: p.k1(in.index(C::kN)) = v; break;
      case 5: p.gains.velocity.gain = v; break;
      case 6: p.gains.f_weights.gain = v; break;
      case 7: p.gains.g_weights.gain = v; break;
      case 8: p.innovation_pole = v; break;
      case 9: p.solver_damping = v; break;
      case 10:
        if constexpr (requires { p.gains.velocity.zero; }) p.gains.velocity.zero = v;
        break;
      default: p.length = static_cast<int>(in.byte()) - 8; break;
    }
  }
  return p;
}

template <typename C>
typename C::BasisParams basis_params(Input& in) {
  using S = typename C::Scalar;
  typename C::BasisParams b{};
  if constexpr (requires { b.widths; }) {
    if (in.flag()) b.widths(in.index(static_cast<int>(b.widths.size()))) = in.scalar<S>();
    if (in.flag()) b.offsets(in.index(C::kN), in.index(static_cast<int>(b.widths.size()))) = in.scalar<S>();
  }
  return b;
}

template <typename C>
void run(Input& in) {
  using S = typename C::Scalar;
  auto c = std::make_unique<C>();
  for (int op = 0; op < 400 && !in.empty(); ++op) {
    const std::uint64_t state = c->state_hash(), model = c->model_hash();
    ilc::Status s = ilc::Status::kOk;
    bool stepped = false;
    typename C::StepOutput out;
    const int k = in.index(C::kK + 1) - (in.byte() == 0 ? 1 : 0);  // mostly 0..K, sometimes -1
    switch (in.index(10)) {
      case 0: s = c->configure(params<C>(in), basis_params<C>(in)); break;
      case 1: s = c->set_desired(k, vec<S, C::kN>(in, false)); break;
      case 2: {  // a whole plausible model at once: desired 0, G_hat = I, unbounded
        for (int r = 0; r < C::kK; ++r) {
          (void)c->set_desired(r, ilc::Vec<S, C::kN>::Zero());
          typename C::Row w;
          for (int l = 0; l < C::kN && l < C::kM; ++l) w.W_l[static_cast<std::size_t>(l)](0, l) = S(1);
          (void)c->set_row_weights(r, w);
        }
        ILC_FUZZ_CHECK(table_finite(*c));
        continue;
      }
      case 3: {
        const typename C::Row lo = row<C>(in), hi = row<C>(in);
        s = c->set_row_bounds(k, lo, hi);
        break;
      }
      case 4: s = c->set_row_weights(k, row<C>(in)); break;
      case 5: s = c->begin_trial(); break;
      case 6: {  // the next sample, near the desired value
        const int next = c->training().next_sample();
        s = c->step(in.flag() ? next : k, c->desired().at(next < C::kK ? next : 0) + vec<S, C::kN>(in, true), out);
        stepped = true;
        break;
      }
      case 7:
        s = c->step(c->training().next_sample(), vec<S, C::kN>(in, false), out);
        stepped = true;
        break;
      case 8: {
        typename C::Summary sum;
        s = c->end_trial(sum);
        if (ilc::ok(s)) ILC_FUZZ_CHECK(ilc::is_finite(sum.max_error_norm));
        break;
      }
      default: {  // a run of near-desired steps to the end of the trial
        for (int i = 0; i < C::kK; ++i) {
          const std::uint64_t st = c->state_hash();
          const int next = c->training().next_sample();
          const ilc::Status r =
              c->step(next, c->desired().at(next < C::kK ? next : 0) + vec<S, C::kN>(in, true), out);
          if (!ilc::ok(r)) {
            ILC_FUZZ_CHECK(c->state_hash() == st);
            break;
          }
          ILC_FUZZ_CHECK(ilc::all_finite(out.command) && ilc::is_finite(out.error_norm));
          ILC_FUZZ_CHECK(table_finite(*c));
          if (out.trial_finished) break;
        }
        continue;
      }
    }
    if (!ilc::ok(s)) {
      ILC_FUZZ_CHECK(c->state_hash() == state);
      ILC_FUZZ_CHECK(c->model_hash() == model);
    } else {
      ILC_FUZZ_CHECK(table_finite(*c));
      if (stepped) ILC_FUZZ_CHECK(ilc::all_finite(out.command) && ilc::is_finite(out.error_norm));
    }
  }
}

template <typename S, int N, int M, int K, typename Kernel>
using Taylor = ilc::IlcController<S, N, M, K, ilc::TaylorBasis<S, N>, Kernel>;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  switch (in.index(6)) {
    case 0: run<Taylor<double, 2, 2, 4, ilc::ConstantKernel<double>>>(in); break;
    case 1: run<Taylor<double, 3, 2, 5, ilc::FirstOrderKernel<double>>>(in); break;
    case 2: run<Taylor<double, 2, 3, 4, ilc::ConstantKernel<double>>>(in); break;  // wide G (n < m)
    case 3: run<Taylor<float, 8, 6, 3, ilc::ConstantKernel<float>>>(in); break;
    case 4: run<Taylor<float, 4, 2, 6, ilc::FirstOrderKernel<float>>>(in); break;
    default:
      run<ilc::IlcController<double, 2, 2, 4, ilc::GaussianRbfBasis<double, 2, 3>, ilc::ConstantKernel<double>>>(in);
      break;
  }
  return 0;
}
