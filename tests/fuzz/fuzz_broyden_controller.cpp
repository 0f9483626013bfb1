// Fuzz target: BroydenController's API (core/include/ilc/core/
// broyden_controller.hpp) driven by arbitrary call sequences - configure,
// set_desired, set_bounds, set_jacobian, begin_trial, step, end_trial - with
// arbitrary values, on small instantiations (tall, square and wide J; float
// and double). Invariant after every call: a rejected call leaves
// state_hash() unchanged; one that returns kOk leaves J finite, and a step's
// command and error_norm (and the trial summary's maximum) are finite.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"
#include "ilc/core/broyden_controller.hpp"

namespace {

using ilc_fuzz::Input;

template <typename S, int R, int C>
ilc::Mat<S, R, C> mat(Input& in) {
  ilc::Mat<S, R, C> m;
  switch (in.index(3)) {
    case 0: m.setConstant(in.scalar<S>()); break;
    case 1:
      m.setIdentity();
      m(in.index(R), in.index(C)) = in.scalar<S>();
      break;
    default:
      for (int c = 0; c < C; ++c)
        for (int r = 0; r < R; ++r) m(r, c) = in.scalar<S>();
  }
  return m;
}

template <typename B, typename S, int N, int M>
void run(Input& in) {
  auto b = std::make_unique<B>();
  for (int op = 0; op < 400 && !in.empty(); ++op) {
    const std::uint64_t state = b->state_hash();
    ilc::Status s = ilc::Status::kOk;
    typename B::StepOutput out;
    const int k = in.index(b->length() + 1);
    switch (in.index(9)) {
      case 0: {
        typename B::Params p;
        p.length = 2 + in.index(b->length() > 2 ? b->length() - 1 : 1);
        const int mutations = in.index(3);
        for (int m = 0; m < mutations; ++m) {
          const S v = in.scalar<S>();
          switch (in.index(5)) {
            case 0: p.s = v; break;
            case 1: p.gain = v; break;
            case 2: p.tau = v; break;
            case 3: p.eps_m = v; break;
            default: p.solver_damping = v; break;
          }
        }
        s = b->configure(p);
        break;
      }
      case 1: s = b->set_desired(k, mat<S, N, 1>(in)); break;
      case 2: {
        const auto lo = mat<S, N, M>(in), hi = mat<S, N, M>(in);
        s = b->set_bounds(k, lo, hi);
        break;
      }
      case 3: s = b->set_jacobian(mat<S, N, M>(in)); break;
      case 4: s = b->begin_trial(); break;
      case 5: {
        typename B::Summary sum;
        s = b->end_trial(sum);
        if (ilc::ok(s)) ILC_FUZZ_CHECK(ilc::is_finite(sum.max_error_norm));
        break;
      }
      case 6: {  // a whole plausible model: desired 0 everywhere, J = I
        for (int r = 0; r < b->length(); ++r) (void)b->set_desired(r, ilc::Vec<S, N>::Zero());
        (void)b->set_jacobian(ilc::Mat<S, N, M>::Identity());
        ILC_FUZZ_CHECK(ilc::all_finite(b->jacobian()));
        continue;
      }
      default: {
        const int next = in.flag() ? k : -1;
        for (int i = 0; i < (in.flag() ? 1 : b->length()); ++i) {
          const std::uint64_t st = b->state_hash();
          const ilc::Vec<S, N> x = in.flag() ? ilc::Vec<S, N>(mat<S, N, 1>(in)) : ilc::Vec<S, N>::Constant(S(1e-3) * S(i));
          const ilc::Vec<S, M> q = in.flag() ? ilc::Vec<S, M>(mat<S, M, 1>(in)) : ilc::Vec<S, M>::Constant(S(1e-2) * S(i));
          // samples 0, 1, ... of the trial, or once the fuzzed k
          const ilc::Status r = b->step(next >= 0 ? next : i, x, q, out);
          if (!ilc::ok(r)) {
            ILC_FUZZ_CHECK(b->state_hash() == st);
            break;
          }
          ILC_FUZZ_CHECK(ilc::all_finite(out.command) && ilc::is_finite(out.error_norm));
          ILC_FUZZ_CHECK(ilc::all_finite(b->jacobian()));
          if (out.trial_finished || next >= 0) break;
        }
        continue;
      }
    }
    if (!ilc::ok(s)) {
      ILC_FUZZ_CHECK(b->state_hash() == state);
    } else {
      ILC_FUZZ_CHECK(ilc::all_finite(b->jacobian()));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  switch (in.index(4)) {
    case 0: run<ilc::BroydenController<double, 3, 2, 5>, double, 3, 2>(in); break;
    case 1: run<ilc::BroydenController<double, 2, 2, 4>, double, 2, 2>(in); break;
    case 2: run<ilc::BroydenController<double, 2, 4, 4>, double, 2, 4>(in); break;  // wide J
    default: run<ilc::BroydenController<float, 8, 6, 3>, float, 8, 6>(in); break;
  }
  return 0;
}
