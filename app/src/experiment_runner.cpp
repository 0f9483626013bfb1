#include "ilc/experiment/experiment_runner.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <stdexcept>
#include <utility>

#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/first_order_kernel.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/jacobian_prior.hpp"
#include "ilc/core/taylor_basis.hpp"
#include "ilc/experiment/learned_state_file.hpp"

namespace ilc::experiment {
namespace {

constexpr int kN = ExperimentRunner::kN;
constexpr int kM = ExperimentRunner::kM;
constexpr int kMaxSamples = ExperimentRunner::kMaxSamples;

void check(ilc::Status s, const char* what) {
  if (s != ilc::Status::kOk) throw std::runtime_error(std::string(what) + ": " + ilc::to_string(s));
}

template <typename Kernel>
typename Kernel::Params kernel_params(const IlcSettings& s, double gain) {
  typename Kernel::Params p{};
  p.gain = gain;
  if constexpr (requires { p.zero; }) p.zero = s.kernel_zero;
  return p;
}

}  // namespace

ExperimentRunner::ExperimentRunner(const ExperimentConfig& config, const sim::Demonstration& demonstration,
                                   const sim::ImageFeatureModel& model)
    : config_(config), demo_(demonstration), model_(model), ring_(std::make_unique<Ring>()) {
  if (demo_.samples() < 2 || demo_.samples() > static_cast<std::size_t>(kMaxSamples))
    throw std::invalid_argument("demonstration must have 2.." + std::to_string(kMaxSamples) + " samples");
}

// The image error of sample k, and the Cartesian error of the pose the camera
// saw at sample k. When the demonstration was recorded through the camera
// (sim.demonstration_latency = camera, the default), x_d(k) shows the
// teacher's pose at sample k - L and the camera's frame of sample k shows the
// robot's pose at k - L, so those two poses are compared: the teacher's last L
// poses were never recorded, and the robot's last L poses are never seen.
// Without latency, or with an exact recording (none), the poses at k.
SampleError ExperimentRunner::measure(int k, const std::vector<Joints>& joints, const Features& features) const {
  SampleError e;
  const auto uk = static_cast<std::size_t>(k);
  const int seen = config_.demonstration_latency == sim::DemonstrationLatency::kCamera
                       ? std::max(0, k - config_.latency_frames)
                       : k;
  const auto us = static_cast<std::size_t>(seen);
  e.t = demo_.time(uk);
  e.cartesian = model_.corners_in_world(joints[us]).col(0) - demo_.point1(us);
  e.image_norm = (demo_.x_d(uk) - features).norm();
  return e;
}

void ExperimentRunner::finish(TrialResult& r) const {
  r.samples_tracked = static_cast<int>(r.samples.size());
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

template <typename Kernel>
void configure_ilc(ExperimentRunner::Ilc<Kernel>& storage, const ExperimentConfig& config_,
                   const sim::Demonstration& demo_) {
  using C = ExperimentRunner::Ilc<Kernel>;
  C* c = &fresh(storage);
  const int K = static_cast<int>(demo_.samples());
  const IlcSettings& s = config_.ilc;
  typename C::Params p;
  p.eps_f.setConstant(s.eps_f);
  p.eps_m = s.eps_m;
  p.eps_d = s.eps_d;
  p.k2 = s.k2;
  p.gains.velocity = kernel_params<Kernel>(s, s.f);
  p.gains.f_weights = kernel_params<Kernel>(s, 0.0);  // f = 0 in visual servoing (21)
  p.gains.g_weights = kernel_params<Kernel>(s, s.f_j);
  p.one_step_ahead = s.one_step_ahead;
  switch (s.generalisation) {
    case GeneralisationChoice::kNone: p.generalisation = ilc::Generalisation::kNone; break;
    case GeneralisationChoice::kAverageVelocity: p.generalisation = ilc::Generalisation::kAverageVelocity; break;
    case GeneralisationChoice::kAverageVelocityAndWeights:
      p.generalisation = ilc::Generalisation::kAverageVelocityAndWeights;
      break;
    case GeneralisationChoice::kDesiredVelocityOffset: p.generalisation = ilc::Generalisation::kDesiredVelocityOffset; break;
  }
  p.generalisation_window = s.generalisation_window;
  p.solver_damping = s.solver_damping;
  p.innovation_pole = s.innovation_pole;
  p.sample_period = demo_.time(1) - demo_.time(0);
  p.learning_lead = s.learning_lead;
  switch (s.learning_signal) {
    case LearningSignalChoice::kInnovationPole: p.learning_signal = ilc::LearningSignal::kInnovationPole; break;
    case LearningSignalChoice::kClosedLoop: p.learning_signal = ilc::LearningSignal::kClosedLoop; break;
    case LearningSignalChoice::kJointSpace: p.learning_signal = ilc::LearningSignal::kJointSpace; break;
  }
  p.gain_decay = s.gain_decay;
  p.correction_decay = s.correction_decay;
  p.trial_filter_hz = s.trial_filter_hz;
  p.one_step_ahead_correction = s.one_step_ahead_correction;
  p.length = K;
  check(c->configure(p), "ILC configure");
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, kN, 1> vmax = Eigen::Matrix<double, kN, 1>::Zero();
  for (int k = 0; k < K; ++k) vmax = vmax.cwiseMax(demo_.xdot_d(static_cast<std::size_t>(k)).cwiseAbs());
  for (int k = 0; k < K; ++k) check(c->set_desired(k, demo_.x_d(static_cast<std::size_t>(k))), "ILC set_desired");
  for (int k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    // Bounds (23) on the Jacobian rows (constant term of the Taylor basis);
    // J' and xdot_d_hat unbounded, as in the paper.
    const auto& J = demo_.jacobian(uk);
    typename C::Row lo = C::Row::constant(-inf), hi = C::Row::constant(inf), w;
    if (s.velocity_bound >= 0) {  // bounded identification (18) of the desired velocity
      for (int h = 0; h < kN; ++h) {
        const double v = demo_.xdot_d(uk)(h);
        lo.xdot_d_hat(h) = v - s.velocity_bound * vmax(h);
        hi.xdot_d_hat(h) = v + s.velocity_bound * vmax(h);
        w.xdot_d_hat(h) = std::min(std::max(0.0, lo.xdot_d_hat(h)), hi.xdot_d_hat(h));
      }
    }
    if (s.velocity_prior == VelocityPrior::kDesired) {  // the desired trajectory's own velocity, inside (18)
      const auto v = c->desired_velocity(k);
      for (int h = 0; h < kN; ++h) w.xdot_d_hat(h) = std::min(std::max(v(h), lo.xdot_d_hat(h)), hi.xdot_d_hat(h));
    }
    if (demo_.has_given_bounds()) {  // a bounds file (docs/teach.md)
      set_input_matrix(lo, [&](int l, int m) { return demo_.jacobian_min(uk)(l, m); });
      set_input_matrix(hi, [&](int l, int m) { return demo_.jacobian_max(uk)(l, m); });
    } else {  // the simulator's truth, as the paper
      set_input_matrix(lo, [&](int l, int m) { return paper_element_prior(J(l, m), config_.bound_fraction).lower; });
      set_input_matrix(hi, [&](int l, int m) { return paper_element_prior(J(l, m), config_.bound_fraction).upper; });
    }
    // initial weights: the measured Jacobian if there is one, else the lower bound (the paper's start)
    set_input_matrix(w, [&](int l, int m) {
      return demo_.has_jacobian_prior() ? demo_.jacobian_start(uk)(l, m) : lo.W_l[static_cast<std::size_t>(l)](0, m);
    });
    check(c->set_row_bounds(k, lo, hi), "ILC set_row_bounds");
    check(c->set_row_weights(k, w), "ILC set_row_weights");
  }
}

void configure_broyden(ExperimentRunner::Broyden& storage, const BroydenSettings& settings,
                       const ExperimentConfig& config_, const sim::Demonstration& demo_) {
  using Broyden = ExperimentRunner::Broyden;
  Broyden* b = &fresh(storage);
  const int K = static_cast<int>(demo_.samples());
  Broyden::Params p;
  p.s = settings.s;
  p.gain = settings.k;
  p.tau = demo_.time(1) - demo_.time(0);
  p.eps_m = config_.ilc.eps_m;
  p.length = K;
  p.solver_damping = settings.solver_damping;
  check(b->configure(p), "Broyden configure");
  for (int k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    check(b->set_desired(k, demo_.x_d(uk)), "Broyden set_desired");
    const auto& J = demo_.jacobian(uk);
    if (demo_.has_given_bounds()) {  // a bounds file (docs/teach.md)
      check(b->set_bounds(k, demo_.jacobian_min(uk), demo_.jacobian_max(uk)), "Broyden set_bounds");
    } else {
      check(b->set_bounds(k, J - config_.bound_fraction * J.cwiseAbs(), J + config_.bound_fraction * J.cwiseAbs()),
            "Broyden set_bounds");
    }
  }
  if (demo_.has_given_bounds()) {
    check(b->set_jacobian(demo_.jacobian_start(0)), "Broyden set_jacobian");  // the estimate, or the lower bound
  } else {
    const auto& J0 = demo_.jacobian(0);
    check(b->set_jacobian(J0 - config_.bound_fraction * J0.cwiseAbs()), "Broyden set_jacobian");
  }
}

}  // namespace

ExperimentRunner::Ilc<ConstantKernel<double>>& ilc_constant_storage() {
  static ExperimentRunner::Ilc<ConstantKernel<double>> c;  // 3.1 MB: static, as on a controller board
  return c;
}
ExperimentRunner::Ilc<FirstOrderKernel<double>>& ilc_first_order_storage() {
  static ExperimentRunner::Ilc<FirstOrderKernel<double>> c;
  return c;
}
ExperimentRunner::Broyden& broyden_storage() {
  static ExperimentRunner::Broyden b;
  return b;
}
ExperimentRunner::Broyden& broyden_paper_storage() {
  static ExperimentRunner::Broyden b;
  return b;
}

void ExperimentRunner::set_state_file(std::string path) {
  check_state_path(path);
  state_file_ = std::move(path);
}

namespace {

// Configure the ILC-NN controller afresh, then resume it from the state file
// if there is one; returns the trials the file held.
template <typename Kernel>
int prepare_ilc(ExperimentRunner::Ilc<Kernel>& c, const ExperimentConfig& config, const sim::Demonstration& demo,
                const std::string& state_file) {
  configure_ilc(c, config, demo);
  if (state_file.empty() || !load_learned_state_file(state_file, c)) return -1;
  return c.training().trials();
}

}  // namespace

void ExperimentRunner::prepare(const std::string& method) {
  if (method == "ilc") {
    int resumed = -1;
    if (config_.ilc.kernel == KernelChoice::kFirstOrder) {
      resumed = prepare_ilc(ilc_first_order_storage(), config_, demo_, state_file_);
      state_table_hash_ = ilc_first_order_storage().table_hash();
    } else {
      resumed = prepare_ilc(ilc_constant_storage(), config_, demo_, state_file_);
      state_table_hash_ = ilc_constant_storage().table_hash();
    }
    ilc_resumed_trials_ = resumed < 0 ? 0 : resumed;
    state_trial_ = resumed;
    ilc_prepared_ = true;
    return;
  }
  if (method == "broyden") {
    configure_broyden(broyden_storage(), config_.broyden, config_, demo_);
    broyden_prepared_ = true;
    return;
  }
  if (method == "broyden-paper") {
    configure_broyden(broyden_paper_storage(), BroydenSettings{}, config_, demo_);  // s = 0.01, K = 13
    broyden_paper_prepared_ = true;
    return;
  }
  throw std::invalid_argument("unknown method " + method);
}

void ExperimentRunner::prepare_all() {
  for (const std::string& m : config_.methods) prepare(m);
}

bool ExperimentRunner::take_prepared(const std::string& method) {
  bool* flag = method == "ilc"             ? &ilc_prepared_
              : method == "broyden"         ? &broyden_prepared_
              : method == "broyden-paper"   ? &broyden_paper_prepared_
                                            : nullptr;
  if (flag == nullptr) throw std::invalid_argument("unknown method " + method);
  const bool was = *flag;
  *flag = false;
  return was;
}

std::string ExperimentRunner::abort_reason(const loop::TrialOutcome& o, int sample, ilc::Status status,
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

void ExperimentRunner::save_state_after_trial(int trial) {
  try {
    if (config_.ilc.kernel == KernelChoice::kFirstOrder) {
      save_learned_state_file(state_file_, ilc_first_order_storage());
      state_table_hash_ = ilc_first_order_storage().table_hash();
    } else {
      save_learned_state_file(state_file_, ilc_constant_storage());
      state_table_hash_ = ilc_constant_storage().table_hash();
    }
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

}  // namespace ilc::experiment
