#include "ilc/timing/determinism_scenario.hpp"

#include <cinttypes>
#include <cstdio>
#include <memory>

#include "ilc/core/state_hash.hpp"
#include "ilc/core/visual_servo.hpp"
#include "ilc/timing/paper_controller_setup.hpp"
#include "ilc/timing/synthetic_servo_plant.hpp"

namespace ilc::timing {

namespace {

template <typename S>
IlcScenarioOutcome run_ilc(int trials) {
  using C = ilc::vs::IlcNn<S>;
  using Plant = SyntheticServoPlant<S>;
  IlcScenarioOutcome o;
  auto c = std::make_unique<C>();  // ~3 MB for double: not on the stack
  auto plant = std::make_unique<Plant>();
  const typename C::Params p = scenario_ilc_params<C>();
  if (!ok(setup_ilc_on_plant(*c, *plant, p))) {
    ++o.status_failures;
    return o;
  }
  std::uint64_t hc = kFnv1a64Offset;
  std::uint64_t he = kFnv1a64Offset;
  for (int i = 0; i < trials; ++i) {
    if (!ok(c->begin_trial())) {
      ++o.status_failures;
      break;
    }
    typename Plant::Features x = plant->initial_state(i, p.eps_f(0));
    typename C::StepOutput out;
    for (int k = 0; k < c->length(); ++k) {
      if (!ok(c->step(k, x, out))) {
        ++o.status_failures;
        break;
      }
      hc = fnv1a64(out.command.data(), sizeof(S) * C::kM, hc);
      he = fnv1a64(&out.error_norm, sizeof(S), he);
      if (out.trial_finished) break;
      x = plant->advance(k, x, out.command);
    }
    typename C::Summary summary;
    if (!ok(c->end_trial(summary))) ++o.status_failures;
    ++o.trials;
    if (summary.events & kEventTrialStopped) ++o.cuts;
    if (summary.events & kEventSegmentExtended) ++o.extensions;
    if ((summary.events & kEventTrajectoryComplete) && o.completed_at < 0) o.completed_at = i;
  }
  o.commands = hc;
  o.errors = he;
  o.table = c->table_hash();
  o.state = c->state_hash();
  o.segment_end = c->segment_end();
  return o;
}

template <typename S>
BroydenScenarioOutcome run_broyden(int trials) {
  using B = ilc::vs::Broyden<S>;
  using Plant = SyntheticServoPlant<S>;
  BroydenScenarioOutcome o;
  auto b = std::make_unique<B>();
  auto plant = std::make_unique<Plant>();
  if (!ok(setup_broyden_on_plant<S>(*b, *plant, scenario_broyden_params<S>()))) {
    ++o.status_failures;
    return o;
  }
  std::uint64_t hc = kFnv1a64Offset;
  std::uint64_t he = kFnv1a64Offset;
  for (int i = 0; i < trials; ++i) {
    if (!ok(b->begin_trial())) {
      ++o.status_failures;
      break;
    }
    typename Plant::Features x = plant->initial_state(i, S(2) / S(100000));
    typename Plant::Joints q = Plant::Joints::Zero();
    typename B::StepOutput out;
    for (int k = 0; k < b->length(); ++k) {
      if (!ok(b->step(k, x, q, out))) {
        ++o.status_failures;
        break;
      }
      hc = fnv1a64(out.command.data(), sizeof(S) * Plant::M, hc);
      he = fnv1a64(&out.error_norm, sizeof(S), he);
      if (out.trial_finished) break;
      x = plant->advance(k, x, out.command);
      q += Plant::tau() * out.command;
    }
    typename B::Summary summary;
    if (!ok(b->end_trial(summary))) ++o.status_failures;
    ++o.trials;
  }
  o.commands = hc;
  o.errors = he;
  o.jacobian = b->state_hash();
  return o;
}

void append(std::string& out, const char* key, std::uint64_t h) {
  char line[96];
  std::snprintf(line, sizeof line, "%s %016" PRIx64 "\n", key, h);
  out += line;
}

void append_ilc(std::string& out, const char* variant, const IlcScenarioOutcome& o) {
  const std::string v(variant);
  append(out, (v + ".commands").c_str(), o.commands);
  append(out, (v + ".errors").c_str(), o.errors);
  append(out, (v + ".table").c_str(), o.table);
  append(out, (v + ".state").c_str(), o.state);
  char line[200];
  std::snprintf(line, sizeof line, "%s.events trials=%d cuts=%d extensions=%d completed_at=%d segment_end=%d failures=%d\n",
                variant, o.trials, o.cuts, o.extensions, o.completed_at, o.segment_end, o.status_failures);
  out += line;
}

void append_broyden(std::string& out, const char* variant, const BroydenScenarioOutcome& o) {
  const std::string v(variant);
  append(out, (v + ".commands").c_str(), o.commands);
  append(out, (v + ".errors").c_str(), o.errors);
  append(out, (v + ".jacobian").c_str(), o.jacobian);
  char line[120];
  std::snprintf(line, sizeof line, "%s.events trials=%d failures=%d\n", variant, o.trials, o.status_failures);
  out += line;
}

}  // namespace

IlcScenarioOutcome run_ilc_scenario_double(int trials) { return run_ilc<double>(trials); }
IlcScenarioOutcome run_ilc_scenario_float(int trials) { return run_ilc<float>(trials); }
BroydenScenarioOutcome run_broyden_scenario_double(int trials) { return run_broyden<double>(trials); }
BroydenScenarioOutcome run_broyden_scenario_float(int trials) { return run_broyden<float>(trials); }

std::string determinism_report() {
  std::string r;
  append_ilc(r, "ilc.double", run_ilc_scenario_double());
  append_ilc(r, "ilc.float", run_ilc_scenario_float());
  append_broyden(r, "broyden.double", run_broyden_scenario_double());
  append_broyden(r, "broyden.float", run_broyden_scenario_float());
  return r;
}

}  // namespace ilc::timing
