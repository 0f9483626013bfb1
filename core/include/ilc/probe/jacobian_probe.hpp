// The robot measures its own image Jacobian along a demonstration: an update
// step of the cycle executor (loop::TrialUpdate: begin_trial, update,
// end_trial) over the servo image (features and joint positions in, joint
// velocities or halt out), so it runs over the CANopen master exactly as the
// trials do, with only the drives and the camera.
//
// What it knows: the start joints and, at a few waypoint samples k_w of the
// demonstration, the desired features x_d(k_w). Nothing of the camera or the
// arm. At each waypoint w it
//   1. goes to the pose that shows x_d(k_w): the previous waypoint's fitted
//      model predicts it, q_c(w) = q_mean(w-1) + J(w-1)^+ (x_d(k_w) - c(w-1))
//      (one Gauss-Newton step; the start pose for w = 0);
//   2. visits the design's poses q_c(w) + delta_w s_p (probe_design.hpp), each
//      with a planned trapezoidal move (joint_move.hpp), waits until the
//      encoders stand still (two periods), lets `settle` more periods pass
//      (a camera latency beyond two frames), and averages `frames` periods
//      of features and joints;
//   3. fits J(w), its intercept c(w) and their standard errors by least
//      squares on the averaged poses (jacobian_regression.hpp).
// The first waypoint has no model yet: a pilot of tiny one-joint moves
// (pilot_delta, a few pixels) gives the rough J that plans its design.
//
// Safety (every pose, before it is visited, with the current linear model):
// every joint inside its limits by joint_margin, every feature inside the
// sensor by `margin` plus prediction_slack. Each joint's offset is the
// design's delta, shrunk until that holds (begin_waypoint); below
// min_delta_fraction of delta for a joint the probe stops. A step towards a
// waypoint is clamped inside the joint limits.
// While it moves, every measurement is checked too: a joint beyond its limit,
// a feature closer to the edge than margin / 2 (one frame's noise is a few
// tenths of a pixel), a non-finite value, or an arm that does not stand still
// within max_still_periods stops it. A stop sets `halt` and returns kError, so
// the executor stops the cell safely; failure() names the waypoint, the
// reason and the joint or feature. Velocities and accelerations are the
// planned moves' (max_velocity, max_acceleration), never more.
//
// Fixed capacity (MaxWaypoints), no heap, no I/O; the results stay in the
// object for the caller to read after the run (waypoint(w)).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "ilc/core/least_norm_solver.hpp"
#include "ilc/core/status.hpp"
#include "ilc/core/types.hpp"
#include "ilc/loop/cycle_status.hpp"
#include "ilc/loop/loop_time.hpp"
#include "ilc/probe/jacobian_regression.hpp"
#include "ilc/probe/joint_move.hpp"
#include "ilc/probe/probe_design.hpp"

namespace ilc::probe {

template <typename S, int M>
struct ProbeLimits {
  Vec<S, M> joint_lower = Vec<S, M>::Constant(S(-3.14159265358979));  // [rad]
  Vec<S, M> joint_upper = Vec<S, M>::Constant(S(3.14159265358979));
  S joint_margin = S(0.01);   // [rad] kept from every limit
  S max_velocity = S(1);      // [rad/s], every joint
  S max_acceleration = S(8);  // [rad/s^2], every joint
  // The sensor, in the features' units (metres from the principal point):
  // (u, v) is on it when |u| <= half_width and |v| <= half_height.
  S half_width = S(3.2e-3);
  S half_height = S(2.4e-3);
  S margin = S(2e-4);            // every pose's features this far inside the edge (20 px of 10 um)
  // Kept beyond the margin when a pose is planned with the linear model, on
  // top of a tenth of the planned excursion (1 px).
  S prediction_slack = S(1e-5);
};

template <typename S>
struct ProbeSettings {
  DesignKind design = DesignKind::kFractionalFactorial;
  S delta = S(0.03);          // [rad] the design's offset of every joint
  int frames = 14;            // periods averaged at every pose
  // Periods to let pass once the encoders stood still for two periods, before
  // averaging: two still periods already cover a camera latency of up to two
  // frames (the frame reported at SYNC k was captured at SYNC k - L).
  int settle = 0;
  S still_tolerance = S(2e-5);  // [rad] largest change of a joint between periods that counts as still
  int max_still_periods = 50;   // after a move
  S pilot_delta = S(0.003);   // [rad] the first waypoint's one-joint pilot
  int pilot_frames = 4;
  S min_delta_fraction = S(0.25);
  S min_excursion = S(2e-5);  // [m] (2 px): enough image motion for a direction whatever its amplitude
  // Going to a waypoint: after the Gauss-Newton step, the features are
  // averaged over center_frames periods and, while the largest coordinate is
  // more than center_tolerance from x_d(k_w), another step is taken with the
  // same model, at most center_steps steps in all (J turns fast along the
  // path in its weak direction, and one step from the last waypoint can miss
  // by several pixels, putting the design beside the teacher's pose).
  int center_steps = 3;
  int center_frames = 8;
  int guide_steps = 1;   // the same at a guide waypoint (add_waypoint)
  bool secant_update = true;  // Broyden's update of the model along every measured step
  int guide_frames = 4;
  S center_tolerance = S(1e-5);  // [m] (1 px of 10 um)
  S max_step = S(0.25);          // [rad] the largest joint change of one step (the teacher's 0.3 s is below)
  S edge_guard = S(5e-5);        // [m] (5 px) how far inside the margin the steps aim (aim())
  S period = S(0.02);         // [s]
  S solver_damping = S(1e-9);  // of the Gauss-Newton step to the next waypoint
};

enum class ProbeFailure : std::uint8_t {
  kNone,
  kJointLimit,       // a planned or measured joint beyond its limit (joint())
  kSensorMargin,     // a planned or measured feature too close to the edge (feature())
  kNotStill,         // the arm did not stand still after a move
  kMoveInfeasible,   // a move could not be planned (non-finite, or too long)
  kFitFailed,        // the poses did not determine J (status())
  kNonFiniteInput,   // a measurement was NaN or Inf
  kNotConfigured,    // no waypoints, or begin_trial() before they were set
};

constexpr const char* to_string(ProbeFailure f) noexcept {
  switch (f) {
    case ProbeFailure::kNone: return "none";
    case ProbeFailure::kJointLimit: return "joint limit";
    case ProbeFailure::kSensorMargin: return "sensor margin";
    case ProbeFailure::kNotStill: return "the arm did not stand still";
    case ProbeFailure::kMoveInfeasible: return "move cannot be planned";
    case ProbeFailure::kFitFailed: return "Jacobian fit failed";
    case ProbeFailure::kNonFiniteInput: return "non-finite measurement";
    case ProbeFailure::kNotConfigured: return "not configured";
  }
  return "unknown";
}

template <typename S, int N, int M, int MaxWaypoints, typename Image>
class JacobianProbe {
 public:
  using Design = ProbeDesign<M>;
  static constexpr int kMaxPoses = Design::kMaxPoses;
  using Fit = JacobianFit<S, N, M>;
  static_assert(static_cast<int>(Image::kFeatures) == N && static_cast<int>(Image::kJoints) == M,
                "the probe's sizes must be the image's");

  struct Waypoint {
    int sample = 0;                    // k_w
    Vec<S, N> desired = Vec<S, N>::Zero();  // x_d(k_w)
    Vec<S, M> center = Vec<S, M>::Zero();   // q_c(w), as planned
    Vec<S, M> delta = Vec<S, M>::Zero();  // every joint's offset at this waypoint [rad]
    S design_fraction = S(1);  // the smallest amplitude over its plan (1: the limits took nothing)
    bool skipped = false;      // no design fitted inside the limits and the margin: not measured
    bool guide = false;        // passed through, not measured (add_waypoint)
    int poses = 0;
    std::array<Vec<S, M>, kMaxPoses> pose_joints{};    // averaged, as measured
    std::array<Vec<S, N>, kMaxPoses> pose_features{};  // averaged
    Fit fit{};
    std::uint32_t first_cycle = 0, last_cycle = 0;  // of the probe's run
  };

  // Where the cycles went.
  struct TimeUse {
    std::uint32_t moving = 0;     // planned moves
    std::uint32_t waiting = 0;    // until still, and settling
    std::uint32_t averaging = 0;  // measuring
  };

  struct Failure {
    ProbeFailure reason = ProbeFailure::kNone;
    int waypoint = -1;
    int joint = -1;    // 0-based, or -1
    int feature = -1;  // 0-based coordinate (u1, v1, ...), or -1
    S value = S(0);    // the offending value [rad or m]
    Status status = Status::kOk;
  };

  JacobianProbe(Image& image, const ProbeSettings<S>& settings, const ProbeLimits<S, M>& limits) noexcept
      : image_(image), settings_(settings), limits_(limits) {}

  // Configuration (before begin_trial()). False when full or not finite.
  void set_start(const Vec<S, M>& q) noexcept { start_ = q; }
  // A guide waypoint is only passed through (its steps, no design): it keeps
  // the way from one measured waypoint to the next on the teacher's path,
  // where one long step with the last model could land on another pose that
  // shows nearly the same image.
  bool add_waypoint(int sample, const Vec<S, N>& desired, bool guide = false) noexcept {
    if (count_ >= MaxWaypoints || !all_finite(desired)) return false;
    if (count_ == 0 && guide) return false;  // the first waypoint is measured: it gives the model
    Waypoint& w = waypoints_[static_cast<std::size_t>(count_)];
    // Field by field rather than from a Waypoint{}: Eigen leaves a
    // default-constructed matrix unset, so copying a temporary would copy the
    // pose arrays' indeterminate storage.
    w.sample = sample;
    w.desired = desired;
    w.center.setZero();
    w.delta.setZero();
    w.design_fraction = S(1);
    w.skipped = false;
    w.guide = guide;
    w.poses = 0;
    for (auto& q : w.pose_joints) q.setZero();
    for (auto& x : w.pose_features) x.setZero();
    w.fit = Fit{};
    w.first_cycle = w.last_cycle = 0;
    ++count_;
    return true;
  }
  void clear_waypoints() noexcept { count_ = 0; }

  // ---- loop::TrialUpdate ------------------------------------------------

  bool begin_trial() noexcept {
    failure_ = Failure{};
    cycles_ = 0;
    time_ = TimeUse{};
    skipped_ = 0;
    finished_ = false;
    current_ = -1;
    have_previous_q_ = false;
    image_.halt = false;
    image_.command.fill(0.0);
    if (count_ == 0 || !all_finite(start_) || !(settings_.frames >= 1) || !(settings_.delta > S(0))) {
      failure_.reason = ProbeFailure::kNotConfigured;
      return false;
    }
    design_ = Design::make(settings_.design);
    pilot_ = Design::make(DesignKind::kOneAtATime);
    phase_ = Phase::kToStart;
    visit_ = -1;
    target_ = start_;
    plan_pending_ = true;
    return true;
  }

  bool end_trial() noexcept { return finished_ && failure_.reason == ProbeFailure::kNone; }

  loop::UpdateResult update(loop::Nanos, loop::Nanos) noexcept {
    if (finished_) return loop::UpdateResult::kFinished;
    if (failure_.reason != ProbeFailure::kNone) return stop();
    ++cycles_;
    Vec<S, N> x;
    Vec<S, M> q;
    for (int i = 0; i < N; ++i) x(i) = static_cast<S>(image_.features[static_cast<std::size_t>(i)]);
    for (int j = 0; j < M; ++j) q(j) = static_cast<S>(image_.joints[static_cast<std::size_t>(j)]);
    if (!all_finite(x) || !all_finite(q)) return fail(ProbeFailure::kNonFiniteInput);
    if (!measured_safe(x, q)) return stop();
    const bool still = have_previous_q_ && (q - previous_q_).cwiseAbs().maxCoeff() <= settings_.still_tolerance;
    previous_q_ = q;
    have_previous_q_ = true;

    Vec<S, M> command = Vec<S, M>::Zero();
    switch (stage_) {
      case Stage::kPlan:
        if (!move_.plan(q, target_, limits_.max_velocity, limits_.max_acceleration, settings_.period))
          return fail(ProbeFailure::kMoveInfeasible);
        stage_ = Stage::kMove;
        [[fallthrough]];
      case Stage::kMove:
        if (!move_.done()) {
          command = move_.next();
          ++time_.moving;
          break;
        }
        stage_ = Stage::kWaitStill;
        waited_ = 0;
        still_count_ = 0;
        break;  // zero from now on
      case Stage::kWaitStill:
        // Still for two periods, and not before a set-point sent in the
        // move's last period can have acted (one period of transport).
        ++waited_;
        ++time_.waiting;
        still_count_ = still ? still_count_ + 1 : 0;
        if (waited_ >= 2 && still_count_ >= 2) {
          stage_ = Stage::kSettle;
          counter_ = settings_.settle;
        } else if (waited_ > settings_.max_still_periods) {
          return fail(ProbeFailure::kNotStill);
        }
        break;
      case Stage::kSettle:
        if (counter_ > 0) {
          --counter_;
          ++time_.waiting;
          break;
        }
        stage_ = Stage::kAverage;
        sum_x_.setZero();
        sum_q_.setZero();
        counter_ = 0;
        [[fallthrough]];
      case Stage::kAverage:
        ++time_.averaging;
        sum_x_ += x;
        sum_q_ += q;
        if (++counter_ >= frames_now()) {
          if (!pose_done(sum_q_ / S(counter_), sum_x_ / S(counter_))) return stop();
          if (finished_) {
            image_.command.fill(0.0);
            image_.halt = true;
            return loop::UpdateResult::kFinished;
          }
        }
        break;
    }
    if (plan_pending_) {
      plan_pending_ = false;
      stage_ = Stage::kPlan;
    }
    for (int j = 0; j < M; ++j) image_.command[static_cast<std::size_t>(j)] = static_cast<double>(command(j));
    image_.halt = false;
    return loop::UpdateResult::kContinue;
  }

  // ---- results ---------------------------------------------------------

  [[nodiscard]] int waypoint_count() const noexcept { return count_; }
  // Of them, the guides (passed through, not measured).
  [[nodiscard]] int guide_count() const noexcept {
    int g = 0;
    for (int i = 0; i < count_; ++i) g += waypoints_[static_cast<std::size_t>(i)].guide ? 1 : 0;
    return g;
  }
  [[nodiscard]] const Waypoint& waypoint(int w) const noexcept { return waypoints_[static_cast<std::size_t>(w)]; }
  [[nodiscard]] const Fit& pilot_fit() const noexcept { return pilot_fit_; }
  [[nodiscard]] const Vec<S, N>& start_features() const noexcept { return start_features_; }
  [[nodiscard]] const Failure& failure() const noexcept { return failure_; }
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  [[nodiscard]] std::uint32_t cycles() const noexcept { return cycles_; }
  [[nodiscard]] const TimeUse& time_use() const noexcept { return time_; }
  // Waypoints skipped because no design fitted there (their rows are interpolated).
  [[nodiscard]] int skipped() const noexcept { return skipped_; }
  // The waypoint being measured (-1: still going to the start or in the pilot).
  [[nodiscard]] int current_waypoint() const noexcept {
    return phase_ == Phase::kDesign || phase_ == Phase::kCenter ? current_ : -1;
  }
  [[nodiscard]] const ProbeSettings<S>& settings() const noexcept { return settings_; }
  [[nodiscard]] const ProbeLimits<S, M>& limits() const noexcept { return limits_; }

 private:
  enum class Phase : std::uint8_t { kToStart, kPilot, kCenter, kDesign };
  enum class Stage : std::uint8_t { kPlan, kMove, kWaitStill, kSettle, kAverage };

  int frames_now() const noexcept {
    if (phase_ == Phase::kToStart) return 1;
    if (phase_ == Phase::kCenter)
      return waypoints_[static_cast<std::size_t>(current_)].guide ? settings_.guide_frames : settings_.center_frames;
    return phase_ == Phase::kPilot ? settings_.pilot_frames : settings_.frames;
  }
  const Design& active_design() const noexcept { return phase_ == Phase::kPilot ? pilot_ : design_; }

  // A pose has been averaged (or, to start, the start reached): record it and
  // choose the next target. False when the probe must stop (failure_ set).
  bool pose_done(const Vec<S, M>& q, const Vec<S, N>& x) noexcept {
    if (phase_ == Phase::kToStart) {
      phase_ = Phase::kPilot;
      current_ = 0;
      waypoints_[0].first_cycle = cycles_;
      center_ = start_;
      start_features_ = x;
      amp_now_ = Vec<S, M>::Constant(settings_.pilot_delta);
      visit_ = 0;
      return next_target();
    }
    if (phase_ == Phase::kCenter) return center_reached(q, x);
    const int p = visit_;
    pose_q_[static_cast<std::size_t>(p)] = q;
    pose_x_[static_cast<std::size_t>(p)] = x;
    if (phase_ == Phase::kDesign) {
      Waypoint& w = waypoints_[static_cast<std::size_t>(current_)];
      w.pose_joints[static_cast<std::size_t>(p)] = q;
      w.pose_features[static_cast<std::size_t>(p)] = x;
    }
    ++visit_;
    if (visit_ < active_design().poses) return next_target();
    // Every pose of this design: fit.
    Fit fit;
    const Status s = fit_jacobian<S, N, M, kMaxPoses>(pose_q_, pose_x_, active_design().poses, fit);
    if (!ok(s)) {
      failure_.status = s;
      return fail_bool(ProbeFailure::kFitFailed);
    }
    if (phase_ == Phase::kPilot) {
      pilot_fit_ = fit;
      model_ = fit;
      phase_ = Phase::kDesign;
      return begin_waypoint(start_);
    }
    Waypoint& w = waypoints_[static_cast<std::size_t>(current_)];
    w.fit = fit;
    w.poses = active_design().poses;
    model_ = fit;
    // The pose that shows the next waypoint's features: Gauss-Newton steps of
    // the model just fitted, from its centre.
    return next_waypoint(fit.q_mean, fit.intercept);
  }

  // Closes waypoint current_ and starts the way to the next one from the pose
  // q that shows x (or finishes the probe after the last).
  bool next_waypoint(const Vec<S, M>& q, const Vec<S, N>& x) noexcept {
    waypoints_[static_cast<std::size_t>(current_)].last_cycle = cycles_;
    if (current_ + 1 >= count_) {
      finished_ = true;
      return true;
    }
    ++current_;
    waypoints_[static_cast<std::size_t>(current_)].first_cycle = cycles_;
    center_step_ = 0;
    return step_towards(q, x);
  }

  // Where the steps aim: the current waypoint's x_d, each coordinate pulled
  // inside the margin by edge_guard. A teacher may come as close as the
  // margin; a step whose model is wrong would overshoot beyond it, and near
  // the edge the steps approach from the inside instead (the centre then
  // lies up to edge_guard from the teacher's image).
  Vec<S, N> aim() const noexcept {
    Vec<S, N> t = waypoints_[static_cast<std::size_t>(current_)].desired;
    for (int i = 0; i < N; ++i) {
      const S inner = half(i) - limits_.margin - settings_.edge_guard;
      if (t(i) > inner) t(i) = inner;
      if (t(i) < -inner) t(i) = -inner;
    }
    return t;
  }

  // One Gauss-Newton step from q (where the features are x) towards the
  // current waypoint's aim(), then go there and measure (kCenter).
  bool step_towards(const Vec<S, M>& q, const Vec<S, N>& x) noexcept {
    const Vec<S, N> r = aim() - x;
    // Levenberg-Marquardt: the damping grows tenfold until no joint moves by
    // more than max_step. A direction the camera barely sees (the arm's
    // redundancy around the depth axis) would otherwise take a step of
    // radians for a few pixels.
    Vec<S, M> step;
    S damping = settings_.solver_damping;
    for (int attempt = 0;; ++attempt) {
      if (!ok(least_norm_solve(model_.jacobian, r, damping, step))) {
        failure_.status = Status::kRankDeficient;
        return fail_bool(ProbeFailure::kFitFailed);
      }
      if (step.cwiseAbs().maxCoeff() <= settings_.max_step || attempt >= 12) break;
      damping *= S(10);
    }
    best_q_ = q;
    best_x_ = x;
    best_residual_ = r.cwiseAbs().maxCoeff();
    direction_ = step;
    step_scale_ = S(1);
    return move_along();
  }

  // Go to best_q_ + step_scale_ * direction_ (kCenter), shortened near the
  // sensor edge: with the model wrong by a fifth of the image motion it
  // predicts, no feature may land inside the margin,
  // |x_i + a d_i| + 0.2 a |d_i| <= half - margin (d = J step); and never
  // beyond a joint's limit (less its margin).
  bool move_along() noexcept {
    ++center_step_;
    const Vec<S, M> step = step_scale_ * direction_;
    const Vec<S, N> d = model_.jacobian * step;
    S a = S(1);
    for (int i = 0; i < N; ++i) {
      const S room = half(i) - limits_.margin;
      const S toward = (best_x_(i) >= S(0) ? d(i) : -d(i)) + S(0.2) * std::fabs(d(i));
      const S slack = room - std::fabs(best_x_(i));
      if (toward > S(0) && slack < toward) a = std::fmin(a, std::fmax(slack, S(0)) / toward);
    }
    a = std::fmax(a, S(0.1));
    target_ = best_q_ + a * step;
    for (int j = 0; j < M; ++j)
      target_(j) = std::fmin(std::fmax(target_(j), limits_.joint_lower(j) + limits_.joint_margin),
                             limits_.joint_upper(j) - limits_.joint_margin);
    phase_ = Phase::kCenter;
    plan_pending_ = true;
    return true;
  }

  // The features at a step's pose are measured. A step that brought the
  // features closer to x_d is kept and the next one is taken from there; one
  // that did not is halved and taken again from the best pose so far (a
  // backtracking line search: the model is the last waypoint's, and where J
  // turns fast a full step can miss by more than it gains). After
  // center_steps moves, or once within center_tolerance, the design is
  // planned around the best pose. x_d(k_w) keeps the margin (the teacher
  // did), so a pose near it may lie up to center_tolerance inside it. A
  // waypoint whose design fits nowhere inside the limits and the margin (a
  // teacher close to the edge) is skipped: its rows are interpolated from
  // its neighbours, and nothing unsafe is visited.
  bool center_reached(const Vec<S, M>& q, const Vec<S, N>& x) noexcept {
    const Vec<S, N> r = aim() - x;
    for (int i = 0; i < N; ++i)
      if (std::fabs(x(i)) > half(i) - limits_.margin + settings_.center_tolerance) return fail_feature(i, x(i));
    const S residual = r.cwiseAbs().maxCoeff();
    // Broyden's secant update of the model along the step just measured: the
    // model is the last measured waypoint's, and between waypoints J turns,
    // fastest in its weak direction, which is where the residual lies once
    // the strong directions are matched.
    if (settings_.secant_update) {
      const Vec<S, M> dq = q - best_q_;
      const S dq2 = dq.squaredNorm();
      if (dq2 > settings_.still_tolerance * settings_.still_tolerance) {
        const Vec<S, N> miss = (x - best_x_) - model_.jacobian * dq;
        model_.jacobian += miss * dq.transpose() / dq2;
      }
    }
    Waypoint& here = waypoints_[static_cast<std::size_t>(current_)];
    const int steps = here.guide ? settings_.guide_steps : settings_.center_steps;
    if (residual < best_residual_) {
      if (center_step_ < steps && residual > settings_.center_tolerance) return step_towards(q, x);
      best_q_ = q;
      best_x_ = x;
      best_residual_ = residual;
    } else if (center_step_ < steps && best_residual_ > settings_.center_tolerance) {
      step_scale_ *= S(0.5);
      return move_along();
    }
    model_.intercept = best_x_;  // the model's prediction at the centre, as measured
    model_.q_mean = best_q_;
    if (here.guide) {  // passed: on to the next waypoint from here
      here.center = best_q_;
      return next_waypoint(best_q_, best_x_);
    }
    phase_ = Phase::kDesign;
    design_fits_ = true;
    if (begin_waypoint(best_q_)) return true;
    if (design_fits_) return false;  // another failure: stop
    failure_ = Failure{};
    Waypoint& w = waypoints_[static_cast<std::size_t>(current_)];
    w.skipped = true;
    ++skipped_;
    return next_waypoint(best_q_, best_x_);
  }

  // Plans the design of waypoint current_ around `center` with the current
  // model: pose p is center + diag(a) s_p, every joint's offset a_j <= delta
  // as large as the limits and the margin allow. A joint's room to its
  // limits caps its own a_j; a feature near the sensor edge caps the joints
  // that move it: the design's worst excursion of feature i, bounded by
  // sum_j |J_ij| a_j, must fit in its room (L_i - |c_i| - slack) / 1.1 (L_i
  // = half the sensor - margin: a tenth of the planned excursion is kept for
  // the model's own error), and for the most violated row the offsets are
  // water-filled down (the largest contributions cut to a common level
  // first) until every row fits, so the joints that hardly move that feature
  // keep their full delta. A joint below min_delta_fraction of delta whose
  // offset also moves the image by less than min_excursion cannot be
  // measured: the waypoint is skipped (center_reached).
  bool begin_waypoint(const Vec<S, M>& center) noexcept {
    Waypoint& w = waypoints_[static_cast<std::size_t>(current_)];
    w.center = center;
    failure_.waypoint = current_;
    // A centre beyond a limit is a fault (the steps are clamped inside); one
    // at the limit's margin leaves its joint no room: the design cannot fit.
    for (int j = 0; j < M; ++j) {
      if (center(j) < limits_.joint_lower(j) || center(j) > limits_.joint_upper(j)) return fail_joint(j, center(j));
      if (center(j) < limits_.joint_lower(j) + limits_.joint_margin ||
          center(j) > limits_.joint_upper(j) - limits_.joint_margin) {
        design_fits_ = false;
        failure_.joint = j;
        failure_.value = center(j);
        return fail_bool(ProbeFailure::kJointLimit);
      }
    }
    Vec<S, M> amp = Vec<S, M>::Constant(settings_.delta);
    const Mat<S, N, M>& image = model_.jacobian;
    const Vec<S, N> c = model_.predict(center);
    for (int i = 0; i < N; ++i)
      if (std::fabs(c(i)) > half(i) - limits_.margin) return fail_feature(i, c(i));
    // Rows 0..N-1: the features; N..N+M-1: the joints.
    for (int pass = 0; pass < N + M; ++pass) {
      int worst = -1;
      S worst_ratio = S(1);
      for (int r = 0; r < N + M; ++r) {
        S total = S(0);
        for (int k = 0; k < M; ++k) total += coefficient(image, r, k) * amp(k);
        const S room = row_room(c, center, r);
        const S ratio = room > S(0) ? total / room : (total > S(0) ? S(1e30) : S(0));
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst = r;
        }
      }
      if (worst < 0) break;
      water_fill(image, worst, row_room(c, center, worst), amp);
    }
    // A direction is still measured when it keeps min_delta_fraction of its
    // planned amplitude or moves the image by min_excursion (a strong
    // direction needs little joint motion for a good signal).
    S smallest = S(1);
    int direction = -1;
    bool measurable = true;
    for (int k = 0; k < M; ++k) {
      const S motion = amp(k) * image.col(k).norm();
      if (amp(k) / settings_.delta < smallest) {
        smallest = amp(k) / settings_.delta;
        direction = k;
      }
      if (amp(k) / settings_.delta < settings_.min_delta_fraction && motion < settings_.min_excursion) {
        measurable = false;
        direction = k;
      }
    }
    if (!measurable) {
      failure_.value = smallest;
      failure_.joint = direction;
      design_fits_ = false;
      return fail_bool(ProbeFailure::kSensorMargin);
    }
    w.delta = amp;
    w.design_fraction = smallest;
    center_ = center;
    amp_now_ = amp;
    visit_ = 0;
    return next_target();
  }

  // Row r's contribution per unit offset of joint k (a feature: |J_rk|; a joint: its own offset).
  static S coefficient(const Mat<S, N, M>& image, int row, int k) noexcept {
    return row < N ? std::fabs(image(row, k)) : (row - N == k ? S(1) : S(0));
  }
  S row_room(const Vec<S, N>& c, const Vec<S, M>& center, int row) const noexcept {
    // A feature's room: up to the margin, less the slack for the model's own
    // error (a tenth of what is planned, plus prediction_slack).
    if (row < N)
      return std::fmax(S(0), (half(row) - limits_.margin - std::fabs(c(row)) - limits_.prediction_slack) / S(1.1));
    const int j = row - N;
    return std::fmax(S(0), std::fmin(limits_.joint_upper(j) - limits_.joint_margin - center(j),
                                      center(j) - limits_.joint_lower(j) - limits_.joint_margin));
  }

  // Caps the contributions C_rk a_k of row r at the level t where they sum to
  // `room` (bisection on t; fixed 60 halvings).
  void water_fill(const Mat<S, N, M>& image, int r, S room, Vec<S, M>& amp) const noexcept {
    Vec<S, M> a;
    S hi = S(0);
    for (int k = 0; k < M; ++k) {
      a(k) = coefficient(image, r, k);
      hi = std::fmax(hi, a(k) * amp(k));
    }
    S lo = S(0);
    for (int it = 0; it < 60; ++it) {
      const S t = S(0.5) * (lo + hi);
      S sum = S(0);
      for (int k = 0; k < M; ++k) sum += std::fmin(a(k) * amp(k), t);
      (sum > room ? hi : lo) = t;
    }
    for (int k = 0; k < M; ++k)
      if (a(k) > S(0) && a(k) * amp(k) > lo) amp(k) = lo / a(k);
  }

  bool next_target() noexcept {
    const auto& signs = active_design().signs[static_cast<std::size_t>(visit_)];
    for (int j = 0; j < M; ++j) target_(j) = center_(j) + amp_now_(j) * S(signs[static_cast<std::size_t>(j)]);
    plan_pending_ = true;
    return true;
  }

  S half(int i) const noexcept { return i % 2 == 0 ? limits_.half_width : limits_.half_height; }

  // Every measurement: joints inside the limits, features inside the sensor
  // by half the margin.
  bool measured_safe(const Vec<S, N>& x, const Vec<S, M>& q) noexcept {
    for (int j = 0; j < M; ++j)
      if (q(j) < limits_.joint_lower(j) || q(j) > limits_.joint_upper(j)) return fail_joint(j, q(j));
    for (int i = 0; i < N; ++i)
      if (std::fabs(x(i)) > half(i) - S(0.5) * limits_.margin) return fail_feature(i, x(i));
    return true;
  }

  bool fail_joint(int j, S v) noexcept {
    failure_.joint = j;
    failure_.value = v;
    return fail_bool(ProbeFailure::kJointLimit);
  }
  bool fail_feature(int i, S v) noexcept {
    failure_.feature = i;
    failure_.value = v;
    return fail_bool(ProbeFailure::kSensorMargin);
  }
  bool fail_bool(ProbeFailure f) noexcept {
    failure_.reason = f;
    failure_.waypoint = current_;
    return false;
  }
  loop::UpdateResult fail(ProbeFailure f) noexcept {
    (void)fail_bool(f);
    return stop();
  }
  loop::UpdateResult stop() noexcept {
    image_.command.fill(0.0);
    image_.halt = true;
    return loop::UpdateResult::kError;
  }

  Image& image_;
  ProbeSettings<S> settings_;
  ProbeLimits<S, M> limits_;
  Vec<S, M> start_ = Vec<S, M>::Zero();
  std::array<Waypoint, MaxWaypoints> waypoints_{};
  int count_ = 0;

  Design design_{};
  Design pilot_{};
  Phase phase_ = Phase::kToStart;
  Stage stage_ = Stage::kPlan;
  bool plan_pending_ = false;
  int current_ = -1;
  int visit_ = -1;
  Vec<S, M> center_ = Vec<S, M>::Zero();
  Vec<S, N> start_features_ = Vec<S, N>::Zero();
  Vec<S, M> amp_now_ = Vec<S, M>::Zero();
  Vec<S, M> target_ = Vec<S, M>::Zero();
  JointMove<S, M> move_{};
  std::array<Vec<S, M>, kMaxPoses> pose_q_{};
  std::array<Vec<S, N>, kMaxPoses> pose_x_{};
  Fit model_{};
  Fit pilot_fit_{};
  Vec<S, N> sum_x_ = Vec<S, N>::Zero();
  Vec<S, M> sum_q_ = Vec<S, M>::Zero();
  int counter_ = 0;
  int waited_ = 0;
  int still_count_ = 0;
  int center_step_ = 0;
  Vec<S, M> best_q_ = Vec<S, M>::Zero();  // the centre steps' best pose and its features
  Vec<S, N> best_x_ = Vec<S, N>::Zero();
  S best_residual_ = S(0);
  Vec<S, M> direction_ = Vec<S, M>::Zero();
  S step_scale_ = S(1);
  bool design_fits_ = true;
  int skipped_ = 0;
  Vec<S, M> previous_q_ = Vec<S, M>::Zero();
  bool have_previous_q_ = false;
  bool finished_ = false;
  std::uint32_t cycles_ = 0;
  TimeUse time_{};
  Failure failure_{};
};

}  // namespace ilc::probe
