#include "ilc/experiment/experiment_runner.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <stdexcept>
#include <utility>

#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/jacobian_prior.hpp"
#include "ilc/core/taylor_basis.hpp"
#include "ilc/experiment/learned_state_file.hpp"

namespace ilc::experiment {
namespace {

void check(ilc::Status s, const char* what) {
  if (s != ilc::Status::kOk) throw std::runtime_error(std::string(what) + ": " + ilc::to_string(s));
}

}  // namespace

template <int N>
BasicExperimentRunner<N>::BasicExperimentRunner(const ExperimentConfig& config, const Trajectory& trajectory,
                                                const GroundTruth* truth)
    : config_(config), trajectory_(trajectory), truth_(truth), ring_(std::make_unique<Ring>()) {
  if (trajectory_.samples() < 2 || trajectory_.samples() > static_cast<std::size_t>(kMaxSamples))
    throw std::invalid_argument("the trajectory must have 2.." + std::to_string(kMaxSamples) + " samples");
  if (!trajectory_.has_bounds()) throw std::invalid_argument("the trajectory has no bounds (23): the controllers need them");
}

// The image error of sample k, and the Cartesian error the ground truth gives
// (NaN without one).
template <int N>
SampleError BasicExperimentRunner<N>::measure(int k, const std::vector<Joints>& joints, const Features& features) const {
  SampleError e;
  const auto uk = static_cast<std::size_t>(k);
  e.t = trajectory_.time(uk);
  e.cartesian = truth_ != nullptr ? truth_->cartesian_error(k, joints)
                                  : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  e.image_norm = (trajectory_.x_d(uk) - features).norm();
  return e;
}

template <int N>
void BasicExperimentRunner<N>::finish(TrialResult& r) const {
  r.samples_tracked = static_cast<int>(r.samples.size());
  r.has_cartesian = truth_ != nullptr;
  double sq = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const SampleError& e = r.samples[i];
    const double mm = 1000.0 * e.cartesian.norm();
    sq += mm * mm;
    r.max_mm = std::max(r.max_mm, mm);
    r.max_feature_err = std::max(r.max_feature_err, e.image_norm);
    const bool is_cut = r.cut_at >= 0 && static_cast<int>(i) == r.cut_at;
    if (!is_cut && e.image_norm > config_.ilc.eps_m) r.left_permitted_region = true;
  }
  r.rms_mm = r.samples.empty() ? 0 : std::sqrt(sq / static_cast<double>(r.samples.size()));
  if (!r.has_cartesian) r.rms_mm = r.max_mm = std::numeric_limits<double>::quiet_NaN();
}

namespace {

// A controller in its static storage, reconstructed in place: every run
// starts from a freshly constructed one (no table carried over), without a
// copy of the megabytes on the stack.
template <typename C>
C& fresh(C& storage) {
  std::destroy_at(&storage);
  return *std::construct_at(&storage);
}

template <typename C, typename Trajectory>
void configure_ilc(C& storage, const ExperimentConfig& config_, const Trajectory& trajectory) {
  C* c = &fresh(storage);
  const int K = static_cast<int>(trajectory.samples());
  const IlcSettings& s = config_.ilc;
  typename C::Params p;
  p.eps_f.setConstant(s.eps_f);
  p.eps_m = s.eps_m;
  p.eps_d = s.eps_d;
  p.k2 = s.k2;
  p.set_constant_gains(s.f, 0.0, s.f_j);  // F, F_f = 0 (f = 0 in visual servoing (21)), F_J
  p.one_step_ahead = s.one_step_ahead;
  p.generalisation = s.generalisation;
  p.generalisation_window = s.generalisation_window;
  p.solver_damping = s.solver_damping;
  p.innovation_pole = s.innovation_pole;
  p.sample_period = trajectory.tau();
  p.learning_lead = s.learning_lead;
  p.learning_signal = s.learning_signal;
  p.gain_decay = s.gain_decay;
  p.correction_decay = s.correction_decay;
  p.trial_filter_hz = s.trial_filter_hz;
  p.one_step_ahead_correction = s.one_step_ahead_correction;
  p.length = K;
  check(c->configure(p), "ILC configure");
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < K; ++k) check(c->set_desired(k, trajectory.x_d(static_cast<std::size_t>(k))), "ILC set_desired");
  for (int k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    // Bounds (23) on the Jacobian rows (constant term of the Taylor basis);
    // J' and xdot_d_hat unbounded, as in the paper.
    typename C::Row lo = C::Row::constant(-inf), hi = C::Row::constant(inf), w;
    if (s.velocity_prior == VelocityPrior::kDesired) w.xdot_d_hat = c->desired_velocity(k);  // the trajectory's own velocity
    // Bounds (23): a bounds file, a probe's, or the simulator's truth (trajectory.hpp).
    set_input_matrix(lo, [&](int l, int m) { return trajectory.lower(uk)(l, m); });
    set_input_matrix(hi, [&](int l, int m) { return trajectory.upper(uk)(l, m); });
    // initial weights: the measured Jacobian if there is one, else the lower bound (the paper's start)
    set_input_matrix(w, [&](int l, int m) { return trajectory.jacobian_start(uk)(l, m); });
    check(c->set_row_bounds(k, lo, hi), "ILC set_row_bounds");
    check(c->set_row_weights(k, w), "ILC set_row_weights");
  }
}

template <typename Broyden, typename Trajectory>
void configure_broyden(Broyden& storage, const BroydenSettings& settings, const ExperimentConfig& config_,
                       const Trajectory& trajectory) {
  Broyden* b = &fresh(storage);
  const int K = static_cast<int>(trajectory.samples());
  typename Broyden::Params p;
  p.s = settings.s;
  p.gain = settings.k;
  p.tau = trajectory.tau();
  p.eps_m = config_.ilc.eps_m;
  p.length = K;
  p.solver_damping = settings.solver_damping;
  check(b->configure(p), "Broyden configure");
  for (int k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    check(b->set_desired(k, trajectory.x_d(uk)), "Broyden set_desired");
    check(b->set_bounds(k, trajectory.lower(uk), trajectory.upper(uk)), "Broyden set_bounds");
  }
  check(b->set_jacobian(trajectory.jacobian_start(0)), "Broyden set_jacobian");  // the estimate, or the lower bound
}

}  // namespace

template <int N>
typename BasicExperimentRunner<N>::Ilc& ilc_storage() {
  static typename BasicExperimentRunner<N>::Ilc c;  // 3.1 MB (N = 8): static, as on a controller board
  return c;
}
template <int N>
typename BasicExperimentRunner<N>::Broyden& broyden_storage() {
  static typename BasicExperimentRunner<N>::Broyden b;
  return b;
}
template <int N>
typename BasicExperimentRunner<N>::Broyden& broyden_paper_storage() {
  static typename BasicExperimentRunner<N>::Broyden b;
  return b;
}

template <int N>
void BasicExperimentRunner<N>::set_state_file(std::string path) {
  check_state_path(path);
  state_file_ = std::move(path);
}

namespace {

// Configure the ILC-NN controller afresh, then resume it from the state file
// if there is one; returns the trials the file held.
template <typename C, typename Trajectory>
int prepare_ilc(C& c, const ExperimentConfig& config, const Trajectory& trajectory, const std::string& state_file) {
  configure_ilc(c, config, trajectory);
  if (state_file.empty() || !load_learned_state_file(state_file, c)) return -1;
  return c.training().trials();
}

}  // namespace

template <int N>
void BasicExperimentRunner<N>::prepare(const std::string& method) {
  if (method == "ilc") {
    const int resumed = prepare_ilc(ilc_storage<N>(), config_, trajectory_, state_file_);
    state_table_hash_ = ilc_storage<N>().table_hash();
    ilc_resumed_trials_ = resumed < 0 ? 0 : resumed;
    state_trial_ = resumed;
    ilc_prepared_ = true;
    return;
  }
  if (method == "broyden") {
    configure_broyden(broyden_storage<N>(), config_.broyden, config_, trajectory_);
    broyden_prepared_ = true;
    return;
  }
  if (method == "broyden-paper") {
    configure_broyden(broyden_paper_storage<N>(), BroydenSettings{}, config_, trajectory_);  // s = 0.01, K = 13
    broyden_paper_prepared_ = true;
    return;
  }
  throw std::invalid_argument("unknown method " + method);
}

template <int N>
void BasicExperimentRunner<N>::prepare_all() {
  for (const std::string& m : config_.methods) prepare(m);
}

template <int N>
bool BasicExperimentRunner<N>::take_prepared(const std::string& method) {
  bool* flag = method == "ilc"             ? &ilc_prepared_
              : method == "broyden"         ? &broyden_prepared_
              : method == "broyden-paper"   ? &broyden_paper_prepared_
                                            : nullptr;
  if (flag == nullptr) throw std::invalid_argument("unknown method " + method);
  const bool was = *flag;
  *flag = false;
  return was;
}

template <int N>
std::string BasicExperimentRunner<N>::abort_reason(const loop::TrialOutcome& o, int sample, ilc::Status status,
                                           const RunSetup& setup) const {
  const std::string why = setup.fault_text ? setup.fault_text() : std::string();
  const std::string detail = why.empty() ? "" : ": " + why;
  const std::string at = " at sample " + std::to_string(sample);
  switch (o.stage) {
    case loop::TrialStage::kDone: return "";
    case loop::TrialStage::kReturnFailed:
      if (o.move.exit == loop::LoopExit::kCycleLimit)
        return "the return to the start did not arrive within " + std::to_string(o.move.cycles) + " cycles" + detail;
      return std::string("return to the start failed (") + loop::to_string(o.move.exit) + ")" + detail;
    case loop::TrialStage::kPrepareFailed: return "plant reset failed" + detail;
    case loop::TrialStage::kBeginFailed: return std::string("controller: ") + ilc::to_string(status) + " at begin_trial";
    case loop::TrialStage::kEndFailed: return "the trial could not be ended" + detail;
    case loop::TrialStage::kRunFailed: break;
  }
  switch (o.run.exit) {
    case loop::LoopExit::kReadError: return "no measurement" + at + detail;
    case loop::LoopExit::kUpdateError: return std::string("controller: ") + ilc::to_string(status) + at;
    case loop::LoopExit::kWriteError: return "plant rejected the command" + std::string(" at sample ") + std::to_string(sample - 1) + detail;
    case loop::LoopExit::kStopRequested: return "interrupted at sample " + std::to_string(sample > 0 ? sample - 1 : 0);
    default: return std::string(loop::to_string(o.run.exit)) + at + detail;
  }
}

template <int N>
void BasicExperimentRunner<N>::save_state_after_trial(int trial) {
  try {
    save_learned_state_file(state_file_, ilc_storage<N>());
    state_table_hash_ = ilc_storage<N>().table_hash();
    state_trial_ = trial;
  } catch (const StateFileError& e) {
    state_error_ = std::string(e.what()) + " after ILC-NN trial " + std::to_string(trial) +
                   "; the file holds the state before that trial; the run stopped";
  }
}

std::vector<int> trials_to_trace(const MethodRun& run) {
  std::vector<int> t;
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    const bool first = i == 0;
    const bool last = i + 1 == run.trials.size();
    const bool new_segment = i > 0 && run.trials[i].segment_end != run.trials[i - 1].segment_end;
    if (first || last || new_segment) t.push_back(run.trials[i].trial);
  }
  return t;
}

template class BasicExperimentRunner<kFeatures>;
template class BasicExperimentRunner<kTwoCameraFeatures>;
template BasicExperimentRunner<kFeatures>::Ilc& ilc_storage<kFeatures>();
template BasicExperimentRunner<kTwoCameraFeatures>::Ilc& ilc_storage<kTwoCameraFeatures>();
template BasicExperimentRunner<kFeatures>::Broyden& broyden_storage<kFeatures>();
template BasicExperimentRunner<kTwoCameraFeatures>::Broyden& broyden_storage<kTwoCameraFeatures>();
template BasicExperimentRunner<kFeatures>::Broyden& broyden_paper_storage<kFeatures>();
template BasicExperimentRunner<kTwoCameraFeatures>::Broyden& broyden_paper_storage<kTwoCameraFeatures>();

}  // namespace ilc::experiment
