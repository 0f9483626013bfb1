// ilc-step-cost: the instruction count of single step() calls of the
// paper-sized controllers (one camera, n = 8), of the one-camera constant
// basis (vs::IlcNnConstantBasis, L = 1) and of the two-camera ones
// (vs::two_camera, n = 16, on SyntheticServoPlant<S, 16>: IlcNn with the
// constant basis, L = 1, the application's, and IlcNnTaylor, L = 17), for
// samples spread along a trial, measured exactly by valgrind's callgrind
// (tools/timing/step_cost_report.py runs it):
//
//   valgrind --tool=callgrind --collect-atstart=no ... ilc-step-cost
//
// Every measured call is bracketed by CALLGRIND_TOGGLE_COLLECT, and followed
// by CALLGRIND_DUMP_STATS_AT("<label>"), so each dump holds exactly the
// instructions of that one call (the dump also zeroes the counters). Outside
// valgrind the client requests are a few no-op instructions and the program
// just runs the plan and checks every step returned kOk.
//
// The plan (labels "<controller> k=<k> kind=<kind>", controller ilc-<scalar>,
// broyden-<scalar>, ilc8c-<scalar> for the one-camera constant basis, and
// ilc16-<scalar> (constant basis), ilc16t-<scalar> (first-order basis),
// broyden16-<scalar> for two cameras):
//   ILC-NN float and double, measurements x = x_d + delta, open loop:
//     trial 0        a whole trial, not measured (warms the table, resolves
//                    lazy bindings, fills caches: none of which callgrind
//                    counts anyway, but the table is no longer all zero)
//     trial 1        k = 0 (kind first), 18 samples spread over the trial with
//                    |delta_j| < eps_f (kind inside: learning signal zero) or
//                    eps_f < |delta_j|, ||delta|| < eps_M (kind outside), and
//                    the segment's last sample k = 250 (kind last: learns,
//                    no solve, u = 0)
//     trial 2        a normal sample, then ||delta|| > eps_M at k = 120
//                    (kind cut: the trial stops, nothing learned)
//   Broyden float and double: k = 0 (kind first: no secant update yet),
//     normal samples, the last sample (kind last: no solve).
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <valgrind/callgrind.h>

#include "ilc/core/visual_servo.hpp"
#include "ilc/timing/paper_controller_setup.hpp"
#include "ilc/timing/synthetic_servo_plant.hpp"

namespace {

using ilc::Status;

enum class Band { kInside, kOutside, kCut };

// delta(k): a fixed pattern per band, all basic arithmetic.
template <typename S, int N>
ilc::Vec<S, N> perturbation(int k, Band band, S eps_f, S eps_m) {
  ilc::Vec<S, N> d;
  for (int j = 0; j < N; ++j) {
    const S sign = ((k + j) % 2 == 0) ? S(1) : S(-1);
    const S frac = S(3 + (k * 5 + j * 3) % 6) / S(10);  // 0.3 .. 0.8
    switch (band) {
      case Band::kInside: d(j) = sign * frac * eps_f; break;                       // |d_j| < eps_f
      case Band::kOutside: d(j) = sign * (S(2) + frac) * S(5) * eps_f; break;      // 11.5..14 eps_f: ||d|| < 0.53 eps_M (n = 8), < 0.75 eps_M (n = 16)
      case Band::kCut: d(j) = sign * eps_m; break;                                 // ||d|| = sqrt(n) eps_M
    }
  }
  return d;
}

int failures = 0;

template <typename S>
const char* scalar_name() {
  return sizeof(S) == 4 ? "float" : "double";
}

// name: the label's controller ("ilc-float", "ilc16-double", ...).
template <typename C>
void run_ilc(const char* family) {
  using S = typename C::Scalar;
  using Plant = ilc::timing::SyntheticServoPlant<S, C::kN>;
  auto plant = std::make_unique<Plant>();
  auto c = std::make_unique<C>();
  const typename C::Params p = ilc::timing::scenario_ilc_params<C>();
  if (!ok(ilc::timing::setup_ilc_on_plant(*c, *plant, p))) {
    std::fprintf(stderr, "ilc-step-cost: setting up the %s-%s controller failed\n", family, scalar_name<S>());
    ++failures;
    return;
  }
  const S eps_f = p.eps_f(0);
  const S eps_m = p.eps_m;
  typename C::StepOutput out;
  typename C::Summary summary;
  char label[96];

  auto band_of = [](int k) { return (k / 3) % 2 == 0 ? Band::kInside : Band::kOutside; };
  auto step = [&](int k, Band band, bool measure, const char* kind) {
    const typename Plant::Features x = plant->desired(k) + perturbation<S, C::kN>(k, band, eps_f, eps_m);
    Status s;
    if (measure) {
      CALLGRIND_TOGGLE_COLLECT;
      s = c->step(k, x, out);
      CALLGRIND_TOGGLE_COLLECT;
      std::snprintf(label, sizeof label, "%s-%s k=%d kind=%s", family, scalar_name<S>(), k, kind);
      CALLGRIND_DUMP_STATS_AT(label);
      std::printf("sample %s\n", label);
    } else {
      s = c->step(k, x, out);
    }
    if (!ok(s)) {
      std::fprintf(stderr, "ilc-step-cost: %s-%s step(%d) returned '%s'\n", family, scalar_name<S>(), k,
                   ilc::to_string(s));
      ++failures;
    }
    return s;
  };

  // trial 0: warm-up, whole trial
  c->begin_trial();
  for (int k = 0; k < c->length(); ++k) {
    if (!ok(step(k, band_of(k), false, ""))) break;
    if (out.trial_finished) break;
  }
  c->end_trial(summary);

  // trial 1: first, 18 spread samples, last
  const int spread[] = {1, 13, 27, 40, 54, 67, 81, 94, 108, 121, 135, 148, 162, 175, 189, 202, 229, 249};
  c->begin_trial();
  std::size_t next = 0;
  for (int k = 0; k < c->length(); ++k) {
    const bool last = k == c->segment_end();
    const bool measure = k == 0 || last || (next < std::size(spread) && spread[next] == k);
    if (measure && k != 0 && !last) ++next;
    const Band band = band_of(k);
    const char* kind = k == 0 ? "first" : last ? "last" : band == Band::kInside ? "inside" : "outside";
    if (!ok(step(k, band, measure, kind))) break;
    if (out.trial_finished) break;
  }
  c->end_trial(summary);
  if (next != std::size(spread) || !out.trial_finished || out.stopped) {
    std::fprintf(stderr, "ilc-step-cost: %s-%s trial 1 did not run as planned (%zu samples, finished %d)\n", family,
                 scalar_name<S>(), next, out.trial_finished ? 1 : 0);
    ++failures;
  }

  // trial 2: a normal sample, then the cut at k = 120
  c->begin_trial();
  for (int k = 0; k <= 120; ++k) {
    const Band band = k == 120 ? Band::kCut : band_of(k);
    const bool measure = k == 60 || k == 120;
    const char* kind = k == 120 ? "cut" : band == Band::kInside ? "inside" : "outside";
    if (!ok(step(k, band, measure, kind))) break;
    if (out.trial_finished) break;
  }
  if (!out.stopped) {
    std::fprintf(stderr, "ilc-step-cost: %s-%s trial 2 was not cut at k = 120\n", family, scalar_name<S>());
    ++failures;
  }
  c->end_trial(summary);
}

template <typename B>
void run_broyden(const char* family) {
  using S = typename B::Scalar;
  using Plant = ilc::timing::SyntheticServoPlant<S, B::kN>;
  auto plant = std::make_unique<Plant>();
  auto b = std::make_unique<B>();
  const auto p = ilc::timing::scenario_broyden_params<S>();
  if (!ok(ilc::timing::setup_broyden_on_plant<S>(*b, *plant, p))) {
    std::fprintf(stderr, "ilc-step-cost: setting up %s-%s failed\n", family, scalar_name<S>());
    ++failures;
    return;
  }
  const S eps_f = S(2) / S(100000);
  typename B::StepOutput out;
  typename B::Summary summary;
  char label[96];
  const int spread[] = {0, 1, 13, 27, 54, 81, 108, 135, 162, 189, 229, 249, 250};
  for (int trial = 0; trial < 2; ++trial) {  // trial 0 warms up, trial 1 is measured
    b->begin_trial();
    typename Plant::Joints q = Plant::Joints::Zero();
    std::size_t next = 0;
    for (int k = 0; k < b->length(); ++k) {
      const Band band = (k / 3) % 2 == 0 ? Band::kInside : Band::kOutside;
      const typename Plant::Features x = plant->desired(k) + perturbation<S, B::kN>(k, band, eps_f, S(1));
      const bool measure = trial == 1 && next < std::size(spread) && spread[next] == k;
      Status s;
      if (measure) {
        ++next;
        CALLGRIND_TOGGLE_COLLECT;
        s = b->step(k, x, q, out);
        CALLGRIND_TOGGLE_COLLECT;
        const char* kind = k == 0 ? "first" : k == b->length() - 1 ? "last" : "normal";
        std::snprintf(label, sizeof label, "%s-%s k=%d kind=%s", family, scalar_name<S>(), k, kind);
        CALLGRIND_DUMP_STATS_AT(label);
        std::printf("sample %s\n", label);
      } else {
        s = b->step(k, x, q, out);
      }
      if (!ok(s)) {
        std::fprintf(stderr, "ilc-step-cost: %s-%s step(%d) returned '%s'\n", family, scalar_name<S>(), k,
                     ilc::to_string(s));
        ++failures;
        break;
      }
      if (out.trial_finished) break;
      q += Plant::tau() * out.command;
    }
    b->end_trial(summary);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::printf(
          "usage: ilc-step-cost\n\n"
          "Runs step() of the paper-size controllers (ILC-NN and Broyden, float and double, n = 8) and\n"
          "of the one-camera constant basis (L = 1) and the two-camera ones (n = 16, L = 1 and L = 17)\n"
          "for the samples of docs/timing.md, \"3.\"; under valgrind\n"
          "--tool=callgrind each sample is one callgrind dump (tools/bench reads them). It takes no\n"
          "options but --help.\n");
      return 0;
    }
    std::fprintf(stderr, "ilc-step-cost: unknown option '%s' (see --help)\n", argv[i]);
    return 2;
  }
  std::printf("ilc-step-cost: %s\n", RUNNING_ON_VALGRIND ? "under valgrind (one callgrind dump per sample)"
                                                          : "not under valgrind (plan only, no counts)");
  run_ilc<ilc::vs::IlcNn<float>>("ilc");
  run_ilc<ilc::vs::IlcNn<double>>("ilc");
  run_broyden<ilc::vs::Broyden<float>>("broyden");
  run_broyden<ilc::vs::Broyden<double>>("broyden");
  run_ilc<ilc::vs::IlcNnConstantBasis<float>>("ilc8c");
  run_ilc<ilc::vs::IlcNnConstantBasis<double>>("ilc8c");
  run_ilc<ilc::vs::two_camera::IlcNn<float>>("ilc16");
  run_ilc<ilc::vs::two_camera::IlcNn<double>>("ilc16");
  run_ilc<ilc::vs::two_camera::IlcNnTaylor<float>>("ilc16t");
  run_ilc<ilc::vs::two_camera::IlcNnTaylor<double>>("ilc16t");
  run_broyden<ilc::vs::two_camera::Broyden<float>>("broyden16");
  run_broyden<ilc::vs::two_camera::Broyden<double>>("broyden16");
  if (failures) {
    std::fprintf(stderr, "ilc-step-cost: %d failure(s)\n", failures);
    return 1;
  }
  return 0;
}
