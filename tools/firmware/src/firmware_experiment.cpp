// See firmware_experiment.hpp. Everything here is plain float arithmetic on fixed-size Eigen
// objects: no libm call except sqrt (inside the controller and the RMS), no heap, no I/O.
#include "firmware_experiment.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "line_buffer.hpp"

namespace ilc::firmware {
namespace {

constexpr int kN = vs::kFeatures;  // 8 image coordinates: 4 cube corners
constexpr int kM = vs::kJoints;    // 6 joint velocities
constexpr float kTau = 0.02f;      // sample period, s

using Features = Vec<float, kN>;
using Joints = Vec<float, kM>;
using Jacobian = Mat<float, kN, kM>;
using Line = LineBuffer<192>;

// The camera-robot system the controller does not know: features move as
//   x(k+1) = x(k) + tau J(t_k) u(k),
// an interaction matrix that varies linearly in time (the arm's configuration changes along the
// motion) and does not depend on x. Entries are a few 1e-3 (image-plane metres per radian):
//   J(t) = (1 + 0.08 t/s) J_a + t J_b,
// J_a's upper 6x6 block diagonally dominant (full column rank for every t), J_b only in the
// last two rows. All constants are small integers scaled by float literals: exactly the same
// float values on every target.
struct VisualServoPlant {
  static Jacobian jacobian(int k) {
    const float t = static_cast<float>(k) * kTau;
    const float scale = 1.0f + 0.08f * t;
    Jacobian J;
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kM; ++j) {
        const float pattern = static_cast<float>((3 * i + 5 * j + 2) % 7 - 3) / 3.0f;  // in [-1, 1]
        float a;
        if (i < kM) {
          a = (i == j ? 1.0f : 0.0f) + 0.15f * pattern;  // off-diagonal row sum <= 0.75 < 1
        } else {
          a = 0.2f + 0.6f * pattern;
        }
        float b = 0.0f;
        if (i >= kM) b = 0.0005f * static_cast<float>((i + 2 * j) % 5 - 2);
        J(i, j) = scale * (0.01f * a) + t * b;
      }
    }
    return J;
  }

  static Features advance(int k, const Features& x, const Joints& u) {
    const Jacobian J = jacobian(k);
    Features dx;
    dx.noalias() = J * u;
    return x + kTau * dx;
  }

  // Image coordinates of 4 cube corners at the start: a 2 cm square around the optical axis.
  static Features start() {
    Features x;
    x << -0.010f, -0.010f, 0.010f, -0.010f, 0.010f, 0.010f, -0.010f, 0.010f;
    return x;
  }
};

// The teacher's joint velocities during the demonstration: a minimum-jerk displacement of each
// joint plus a zero-mean lateral term (so the feature paths are curved), as polynomials in
// s = t / T only (no trigonometric functions, whose last bit differs between C libraries).
// The displacement grows with the duration (mean joint speeds of 0.05-0.25 rad/s), so a short
// table replays a short, proportionally smaller motion.
Joints teacher_velocity(int k, int samples) {
  constexpr float mean_speed[kM] = {0.20f, -0.15f, 0.10f, 0.25f, -0.10f, 0.05f};  // rad/s
  constexpr float lateral[kM] = {0.05f, 0.08f, -0.06f, 0.02f, 0.07f, -0.04f};     // rad/s
  const float s = static_cast<float>(k) / static_cast<float>(samples - 1);
  const float bell = 30.0f * s * s * (1.0f - s) * (1.0f - s);  // d/ds of 10s^3 - 15s^4 + 6s^5
  const float odd = 2.0f * bell * (1.0f - 2.0f * s);           // integrates to 0 over [0, 1]
  Joints u;
  for (int j = 0; j < kM; ++j) u(j) = mean_speed[j] * bell + lateral[j] * odd;
  return u;
}

template <typename Controller>
bool configure(Controller& controller, int samples) {
  typename Controller::Params params;  // the paper's values (ilc_params.hpp)
  params.length = samples;
  if (!ok(controller.configure(params))) return false;

  // The demonstration: the teacher's motion played through the true plant.
  Features xd = VisualServoPlant::start();
  using Row = typename Controller::Row;
  for (int k = 0; k < samples; ++k) {
    if (!ok(controller.set_desired(k, xd))) return false;
    // Bounded identification (23): the zeroth-order Jacobian weights within +-50 % of the true
    // J(x_d(t)); first-order terms and the desired velocity unbounded; the Jacobian weights
    // start at their lower bounds, everything else at zero (paper section 5).
    const Jacobian J = VisualServoPlant::jacobian(k);
    Row lower = Row::constant(-std::numeric_limits<float>::infinity());
    Row upper = Row::constant(std::numeric_limits<float>::infinity());
    Row initial;
    for (int l = 0; l < kN; ++l) {
      for (int c = 0; c < kM; ++c) {
        const float j = J(l, c);
        const float margin = 0.5f * std::abs(j);
        lower.W_l[static_cast<std::size_t>(l)](0, c) = j - margin;
        upper.W_l[static_cast<std::size_t>(l)](0, c) = j + margin;
        initial.W_l[static_cast<std::size_t>(l)](0, c) = j - margin;
      }
    }
    if (!ok(controller.set_row_bounds(k, lower, upper))) return false;
    if (!ok(controller.set_row_weights(k, initial))) return false;
    xd = VisualServoPlant::advance(k, xd, teacher_velocity(k, samples));
  }
  return true;
}

struct TrialResult {
  bool ok = false;
  float rms = 0.0f;  // sqrt(mean over the tracked samples of ||x_d(k) - x(k)||^2)
  TrialSummary<float> summary{};
};

template <typename Controller>
TrialResult run_trial(Controller& controller) {
  TrialResult result;
  if (!ok(controller.begin_trial())) return result;
  Features x = VisualServoPlant::start();  // the arm is reset to the demonstration's start
  float sum_squares = 0.0f;
  int tracked = 0;
  for (int k = 0; k < controller.length(); ++k) {
    typename Controller::StepOutput out;
    if (!ok(controller.step(k, x, out))) return result;
    const Features e = Features(controller.desired().at(k)) - x;
    sum_squares += e.squaredNorm();
    ++tracked;
    if (out.trial_finished) break;
    x = VisualServoPlant::advance(k, x, out.command);
  }
  if (!ok(controller.end_trial(result.summary))) return result;
  result.rms = std::sqrt(sum_squares / static_cast<float>(tracked));
  result.ok = is_finite(result.rms);
  return result;
}

void emit(LineSink sink, Line& line) {
  line.append('\n');
  sink(line.c_str());
  line.clear();
}

}  // namespace

template <typename Profile>
int run_experiment(ExperimentController<Profile>& controller, LineSink sink) {
  using Controller = ExperimentController<Profile>;
  Line line;
  line.append("ilc-firmware profile=").append(Profile::kName);
  line.append(" n=").append_unsigned(Controller::kN).append(" m=").append_unsigned(Controller::kM);
  line.append(" L=").append_unsigned(Controller::kL).append(" K=").append_unsigned(Controller::kK);
  line.append(" trials=").append_unsigned(Profile::kTrials).append(" scalar=float");
  emit(sink, line);

  if (!configure(controller, Profile::kSamples)) {
    line.append("result=fail reason=configure");
    emit(sink, line);
    return 1;
  }

  float first_rms = 0.0f;
  float last_rms = 0.0f;
  int complete_at = 0;  // trial whose summary first reported the whole trajectory in Omega_D
  for (int trial = 0; trial < Profile::kTrials; ++trial) {
    const TrialResult r = run_trial(controller);
    if (!r.ok) {
      line.append("result=fail reason=trial ").append_unsigned(static_cast<unsigned>(trial + 1));
      emit(sink, line);
      return 1;
    }
    if (trial == 0) first_rms = r.rms;
    last_rms = r.rms;
    if (complete_at == 0 && (r.summary.events & kEventTrajectoryComplete) != 0) complete_at = trial + 1;
    line.append("trial=").append_unsigned(static_cast<unsigned>(trial + 1));
    line.append(" tracked=").append_unsigned(static_cast<unsigned>(r.summary.samples_tracked));
    line.append(" segment_end=").append_unsigned(static_cast<unsigned>(r.summary.segment_end_after));
    line.append(" events=").append_hex(r.summary.events, 2);
    line.append(" rms=").append_float(r.rms);
    line.append(" max=").append_float(r.summary.max_error_norm);
    emit(sink, line);
  }

  line.append("table_bytes=").append_unsigned(Controller::table_bytes());
  line.append(" table_fnv1a64=").append_hex(controller.table_hash(), 16);
  line.append(" state_fnv1a64=").append_hex(controller.state_hash(), 16);
  emit(sink, line);

  // The run is valid when the controller learned: the error went down and segmented training
  // brought the whole trajectory into the desired region Omega_D.
  const bool learned = last_rms < first_rms && complete_at > 0;
  line.append(learned ? "result=ok" : "result=fail reason=not-learned");
  line.append(" complete_at_trial=").append_unsigned(static_cast<unsigned>(complete_at));
  line.append(" first_rms=").append_float(first_rms).append(" last_rms=").append_float(last_rms);
  emit(sink, line);
  return learned ? 0 : 1;
}

template int run_experiment<SmallProfile>(ExperimentController<SmallProfile>&, LineSink);
template int run_experiment<PaperProfile>(ExperimentController<PaperProfile>&, LineSink);

}  // namespace ilc::firmware
