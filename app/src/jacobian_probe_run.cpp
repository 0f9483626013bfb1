#include "ilc/experiment/jacobian_probe_run.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "ilc/experiment/teach_geometry.hpp"

namespace ilc::experiment {
namespace {

constexpr double kPi = 3.14159265358979323846;

const char* feature_name(int i) {
  static const char* const n[] = {"u1",   "v1",   "u2",   "v2",   "u3",   "v3",   "u4",   "v4",
                                  "c2u1", "c2v1", "c2u2", "c2v2", "c2u3", "c2v3", "c2u4", "c2v4"};
  return i >= 0 && i < 16 ? n[i] : "?";
}

template <int N>
Eigen::Matrix<double, 6, N> pseudo_inverse(const ImageJacobianOf<N>& g) {
  const Eigen::Matrix<double, 6, 6> gram = g.transpose() * g;
  return gram.ldlt().solve(g.transpose());
}

}  // namespace

// max |lambda - 1| over the eigenvalues of G^+ J.
template <int N>
double max_eigen_deviation(const ImageJacobianOf<N>& g, const ImageJacobianOf<N>& j) {
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(pseudo_inverse<N>(g) * j, false);
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(es.eigenvalues()(i) - 1.0));
  return d;
}

probe::ProbeSettings<double> probe_settings(const ExperimentConfig& cfg, double period_s) {
  probe::ProbeSettings<double> s;
  s.design = cfg.probe.design;
  s.delta = cfg.probe.delta;
  s.frames = cfg.probe.frames;
  s.settle = cfg.probe.settle;
  s.solver_damping = cfg.probe.step_damping;
  s.secant_update = cfg.probe.secant_update;
  s.center_frames = cfg.probe.center_frames;
  s.guide_frames = cfg.probe.guide_frames;
  s.period = period_s;
  return s;
}

probe::ProbeLimits<double, 6> probe_limits(const ExperimentConfig& cfg) {
  probe::ProbeLimits<double, 6> l;
  const SensorGeometry cam = builtin_teach_geometry().sensor;
  l.joint_lower = cfg.probe.joint_lower;
  l.joint_upper = cfg.probe.joint_upper;
  l.max_velocity = cfg.probe.max_velocity;
  l.max_acceleration = cfg.probe.max_acceleration;
  l.half_width = 0.5 * cam.width_px * cam.pixel_pitch;
  l.half_height = 0.5 * cam.height_px * cam.pixel_pitch;
  l.margin = cfg.probe.margin_px * cam.pixel_pitch;
  l.prediction_slack = cfg.probe.slack_px * cam.pixel_pitch;
  return l;
}

template <int N>
std::vector<int> probe_waypoint_samples(const ExperimentConfig& cfg, const BasicTrajectory<N>& trained) {
  const int samples = static_cast<int>(trained.samples());
  const int step = std::max(1, static_cast<int>(std::lround(cfg.probe.spacing_s / trained.tau())));
  std::vector<int> k;
  for (int s = 0; s < samples && static_cast<int>(k.size()) < kMaxProbeWaypoints; s += step) k.push_back(s);
  if (k.back() != samples - 1 && static_cast<int>(k.size()) < kMaxProbeWaypoints) k.push_back(samples - 1);
  // A waypoint whose features lie near the sensor edge leaves the design
  // little room: move it (the first and the last excepted) to the sample
  // within a third of the spacing where the features lie farthest from the
  // edge, if that is closer than the margin plus the design's typical
  // excursion (50 px).
  const SensorGeometry cam = builtin_teach_geometry().sensor;
  auto edge_px = [&](int s) {
    const FeaturesOf<N>& x = trained.x_d(static_cast<std::size_t>(s));
    double d = 1e300;
    for (int i = 0; i < N; ++i) {  // every camera's (the same sensor)
      const double half = 0.5 * (i % 2 == 0 ? cam.width_px : cam.height_px) * cam.pixel_pitch;
      d = std::min(d, (half - std::abs(x(i))) / cam.pixel_pitch);
    }
    return d;
  };
  const int window = step / 3;
  for (std::size_t i = 1; i + 1 < k.size(); ++i) {
    if (edge_px(k[i]) >= cfg.probe.margin_px + 50.0) continue;
    int best = k[i];
    for (int s = k[i] - window; s <= k[i] + window; ++s)
      if (s > k[i - 1] && s < k[i + 1] && edge_px(s) > edge_px(best)) best = s;
    k[i] = best;
  }
  return k;
}

template <int N>
std::string describe_probe_failure(const JacobianProbeOf<N>& probe, double period_s) {
  const auto& f = probe.failure();
  std::string s = "the probe stopped";
  if (f.waypoint >= 0 && f.waypoint < probe.waypoint_count()) {
    char b[96];
    std::snprintf(b, sizeof b, " at waypoint %d (sample %d, t = %.2f s)", f.waypoint + 1,
                  probe.waypoint(f.waypoint).sample, probe.waypoint(f.waypoint).sample * period_s);
    s += b;
  } else if (f.waypoint < 0) {
    s += " before the first waypoint";
  }
  s += std::string(": ") + probe::to_string(f.reason);
  char b[160];
  const auto& lim = probe.limits();
  if (f.reason == probe::ProbeFailure::kJointLimit && f.joint >= 0) {
    std::snprintf(b, sizeof b, " (joint %d at %.4f rad; limits %.4f .. %.4f, kept %.3f rad away)", f.joint + 1, f.value,
                  lim.joint_lower(f.joint), lim.joint_upper(f.joint), lim.joint_margin);
    s += b;
  } else if (f.reason == probe::ProbeFailure::kSensorMargin && f.feature >= 0) {
    std::snprintf(b, sizeof b, " (feature %s at %.1f um from the centre; the sensor ends at %.1f um, margin %.1f um)",
                  feature_name(f.feature), f.value * 1e6, (f.feature % 2 == 0 ? lim.half_width : lim.half_height) * 1e6,
                  lim.margin * 1e6);
    s += b;
  } else if (f.reason == probe::ProbeFailure::kSensorMargin) {
    std::snprintf(b, sizeof b, " (the design fits inside the limits and the margin only with its direction %d at %.0f %% of its amplitude; at least %.0f %% needed)",
                  f.joint + 1, 100.0 * f.value, 100.0 * probe.settings().min_delta_fraction);
    s += b;
  } else if (f.reason == probe::ProbeFailure::kFitFailed) {
    s += std::string(" (") + ilc::to_string(f.status) + ")";
  }
  return s + "; the drives were halted, nothing was written";
}

template <int N>
JacobianBoundsTable probe_bounds_table(const JacobianProbeOf<N>& probe, const ProbeSettings& settings, int samples,
                                       const std::string& file) {
  using Jacobian = ImageJacobianOf<N>;
  if (!probe.finished() || probe.waypoint_count() < 1) throw std::invalid_argument("the probe did not finish");
  JacobianBoundsTable t;
  t.file = file;
  t.cameras = N / kFeaturesPerCamera;
  t.lower.resize(static_cast<std::size_t>(samples));
  t.upper.resize(static_cast<std::size_t>(samples));
  t.estimate.resize(static_cast<std::size_t>(samples));
  std::vector<int> measured;  // the waypoints with a fit (skipped ones are interpolated over)
  for (int w = 0; w < probe.waypoint_count(); ++w)
    if (!probe.waypoint(w).skipped && !probe.waypoint(w).guide) measured.push_back(w);
  if (measured.empty()) throw std::invalid_argument("the probe measured no waypoint");
  std::size_t m = 0;
  for (int k = 0; k < samples; ++k) {
    while (m + 2 < measured.size() && probe.waypoint(measured[m + 1]).sample <= k) ++m;
    const auto& a = probe.waypoint(measured[m]);
    const auto& b = probe.waypoint(measured[std::min(m + 1, measured.size() - 1)]);
    double alpha = 0.0;
    if (b.sample > a.sample) alpha = std::clamp(static_cast<double>(k - a.sample) / (b.sample - a.sample), 0.0, 1.0);
    const Jacobian j = (1.0 - alpha) * a.fit.jacobian + alpha * b.fit.jacobian;
    const Jacobian se = a.fit.standard_error.cwiseMax(b.fit.standard_error);
    Jacobian h;
    for (int l = 0; l < N; ++l) {
      const double floor = settings.bound_floor * j.row(l).cwiseAbs().maxCoeff();
      for (int c = 0; c < 6; ++c) h(l, c) = std::max(settings.bound_sigmas * se(l, c), floor);
    }
    const auto uk = static_cast<std::size_t>(k);
    t.estimate[uk] = j;
    t.lower[uk] = j - h;
    t.upper[uk] = j + h;
  }
  return t;
}

template <int N>
ProbeQuality probe_quality(const JacobianBoundsTable& table, const BasicProbeTruth<N>& truth) {
  using Jacobian = ImageJacobianOf<N>;
  ProbeQuality q;
  const std::size_t n = std::min(table.estimate.size(), truth.samples());
  q.rows.resize(n);
  std::vector<double> weakest;
  q.min_real = 1e300;
  q.max_real = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    const Jacobian g = table.estimate[k];
    const Jacobian& j = truth.jacobian(k);
    const Eigen::Matrix<double, 6, 6> a = pseudo_inverse<N>(g) * j;
    const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(a, false);
    ProbeRowQuality& r = q.rows[k];
    r.min_real = 1e300;
    r.max_real = -1e300;
    for (int i = 0; i < 6; ++i) {
      const std::complex<double> l = es.eigenvalues()(i);
      r.min_real = std::min(r.min_real, l.real());
      r.max_real = std::max(r.max_real, l.real());
      r.max_deviation = std::max(r.max_deviation, std::abs(l - 1.0));
      r.max_phase_deg = std::max(r.max_phase_deg, std::abs(std::arg(l)) * 180.0 / kPi);
    }
    const Eigen::JacobiSVD<Jacobian> svd(j, Eigen::ComputeFullU);
    const Eigen::Matrix<double, N, 1> u = svd.matrixU().col(5);  // the weakest of J's six image directions
    const Eigen::Matrix<double, 6, 1> exact = pseudo_inverse<N>(j) * u;
    r.weakest_error = (pseudo_inverse<N>(g) * u - exact).norm() / exact.norm();
    weakest.push_back(r.weakest_error);
    if (r.min_real >= 0.7 && r.max_real <= 1.3) ++q.rows_real_in_range;
    if (r.max_deviation <= 0.2) ++q.rows_within_02;
    q.min_real = std::min(q.min_real, r.min_real);
    q.max_real = std::max(q.max_real, r.max_real);
    q.max_deviation = std::max(q.max_deviation, r.max_deviation);
    q.max_phase_deg = std::max(q.max_phase_deg, r.max_phase_deg);
  }
  if (!weakest.empty()) {
    std::sort(weakest.begin(), weakest.end());
    q.median_weakest_error = weakest[weakest.size() / 2];
    q.max_weakest_error = weakest.back();
  }
  return q;
}

template <int N>
std::string probe_report(const BasicProbeRun<N>& run, const ExperimentConfig& cfg, const JacobianBoundsTable* table,
                         const BasicProbeTruth<N>* truth) {
  const JacobianProbeOf<N>& p = *run.probe;
  const double tau = run.period_s;
  const SensorGeometry cam = builtin_teach_geometry().sensor;
  std::string o;
  char b[320];
  std::snprintf(b, sizeof b,
                "probe: %d waypoints every %.2f s along the demonstration and %d guides between them; design %s, delta %.4f "
                "rad, %d frames per pose; moves at most %.2f rad/s, %.2f rad/s^2\n",
                p.waypoint_count() - p.guide_count(), cfg.probe.spacing_s, p.guide_count(), probe::to_string(p.settings().design), cfg.probe.delta,
                cfg.probe.frames, cfg.probe.max_velocity, cfg.probe.max_acceleration);
  o += b;
  std::snprintf(b, sizeof b,
                "robot time: %llu cycles = %.1f s = %.2f min (limit probe.max_cycles = %d); the return to the start "
                "before it: %llu cycles\n",
                static_cast<unsigned long long>(run.cycles), static_cast<double>(run.cycles) * tau,
                static_cast<double>(run.cycles) * tau / 60.0,
                cfg.probe.max_cycles, static_cast<unsigned long long>(run.return_cycles));
  o += b;
  std::snprintf(b, sizeof b, "cycles moving %u, waiting for the arm to stand still %u, averaging %u\n",
                p.time_use().moving, p.time_use().waiting, p.time_use().averaging);
  o += b;
  if (!run.ok) return o + "result: " + run.failure + "\n";
  int poses = 0;
  double min_measured_margin = 1e300;
  for (int w = 0; w < p.waypoint_count(); ++w) {
    const auto& wp = p.waypoint(w);
    if (wp.skipped || wp.guide) continue;
    poses += wp.poses;
    for (int i = 0; i < wp.poses; ++i)
      for (int c = 0; c < N; ++c) {
        const double half = 0.5 * (c % 2 == 0 ? cam.width_px : cam.height_px) * cam.pixel_pitch;
        min_measured_margin = std::min(min_measured_margin,
                                       (half - std::abs(wp.pose_features[static_cast<std::size_t>(i)](c))) / cam.pixel_pitch);
      }
  }
  std::snprintf(b, sizeof b, "waypoints skipped (no design fitted inside the margin and the limits; interpolated over): %d\n",
                p.skipped());
  o += b;
  std::snprintf(b, sizeof b, "poses: %d (and %d of the pilot at the start); smallest margin to the sensor edge: %.1f px measured",
                poses, 2 * 6, min_measured_margin);
  o += b;
  if (truth != nullptr) {
    const ProbePoseTruth t = truth->pose_truth(p);
    std::snprintf(b, sizeof b, ", %.1f px true (simulation); smallest distance to a joint limit %.3f rad (true arm)\n",
                  t.min_margin_px, t.min_joint_clearance);
    o += b;
  } else {
    o += "; the true features and the arm's limits need the simulator (not available on a real cell)\n";
  }
  // In simulation: how far the probe's centre lies from the pose the teacher
  // showed at that sample (the seen pose), and how well J(w) matches the true
  // J at its own centre (the estimate) and at the teacher's pose (what the
  // rows use): the two sources of a row's error.
  o += truth != nullptr
           ? "waypoint,sample,t_s,design_fraction,cycles,residual_px_max,se_px_per_rad_max,reached_px,centre_from_teacher_rad,"
             "dev_at_centre,dev_at_teacher\n"
           : "waypoint,sample,t_s,design_fraction,cycles,residual_px_max,se_px_per_rad_max,reached_px\n";
  for (int w = 0; w < p.waypoint_count(); ++w) {
    const auto& wp = p.waypoint(w);
    if (wp.guide) continue;
    if (wp.skipped) {
      std::snprintf(b, sizeof b, "%d,%d,%.2f,skipped\n", w + 1, wp.sample, wp.sample * tau);
      o += b;
      continue;
    }
    // reached_px: how far the fitted features at the probe's centre lie from x_d(k_w) (largest coordinate)
    std::snprintf(b, sizeof b, "%d,%d,%.2f,%.4f,%u,%.3f,%.2f,%.2f", w + 1, wp.sample, wp.sample * tau, wp.design_fraction,
                  wp.last_cycle - wp.first_cycle, wp.fit.residual_sigma.maxCoeff() / cam.pixel_pitch,
                  wp.fit.standard_error.maxCoeff() / cam.pixel_pitch,
                  (wp.fit.intercept - wp.desired).cwiseAbs().maxCoeff() / cam.pixel_pitch);
    o += b;
    if (truth != nullptr) {
      const auto uk = static_cast<std::size_t>(wp.sample);
      const double off = (wp.fit.q_mean - truth->seen_pose(uk)).norm();
      std::snprintf(b, sizeof b, ",%.4f,%.3f,%.3f", off,
                    max_eigen_deviation<N>(wp.fit.jacobian, truth->jacobian_at(wp.fit.q_mean)),
                    max_eigen_deviation<N>(wp.fit.jacobian, truth->jacobian(uk)));
      o += b;
    }
    o += '\n';
  }
  if (table == nullptr) return o;
  if (truth == nullptr) return o + "quality against the truth: needs the simulator (not available on a real cell)\n";
  const ProbeQuality q = probe_quality<N>(*table, *truth);
  const int n = static_cast<int>(q.rows.size());
  std::snprintf(b, sizeof b,
                "quality against the truth (simulation), eigenvalues of G_hat^+ J per row: Re in [0.7, 1.3] on %d / %d "
                "rows; |lambda - 1| <= 0.2 on %d / %d rows (%.1f %%); Re %.3f .. %.3f; max |lambda - 1| %.3f; max "
                "|phase| %.1f deg; weakest-direction error of G_hat^+ median %.3f, max %.3f\n",
                q.rows_real_in_range, n, q.rows_within_02, n, 100.0 * q.rows_within_02 / std::max(1, n), q.min_real,
                q.max_real, q.max_deviation, q.max_phase_deg, q.median_weakest_error, q.max_weakest_error);
  o += b;
  o += "k,min_re,max_re,max_abs_lambda_minus_1,max_phase_deg,weakest_error\n";
  for (int k = 0; k < n; ++k) {
    const ProbeRowQuality& r = q.rows[static_cast<std::size_t>(k)];
    std::snprintf(b, sizeof b, "%d,%.4f,%.4f,%.4f,%.2f,%.4f\n", k, r.min_real, r.max_real, r.max_deviation,
                  r.max_phase_deg, r.weakest_error);
    o += b;
  }
  return o;
}

std::string probe_option_conflict(const ExperimentConfig& cfg, const std::string& probe_path,
                                  const std::string& record_path, const std::string& state_path) {
  if (probe_path.empty()) return {};
  if (!record_path.empty()) return "--probe and --record-demo exclude each other";
  if (!cfg.bounds_file.empty()) return "--probe measures the bounds (23); --bounds / bounds.file gives them: use one";
  if (!state_path.empty() && std::filesystem::exists(state_path))
    return "--probe measures new bounds, which the learned state in " + state_path +
           " was not trained with: resume with --bounds " + probe_path + " (the earlier probe's file)";
  return {};
}

template double max_eigen_deviation<kFeatures>(const ImageJacobianOf<kFeatures>&, const ImageJacobianOf<kFeatures>&);
template std::vector<int> probe_waypoint_samples<kFeatures>(const ExperimentConfig&, const BasicTrajectory<kFeatures>&);
template std::string describe_probe_failure<kFeatures>(const JacobianProbeOf<kFeatures>&, double);
template JacobianBoundsTable probe_bounds_table<kFeatures>(const JacobianProbeOf<kFeatures>&, const ProbeSettings&, int,
                                                        const std::string&);
template ProbeQuality probe_quality<kFeatures>(const JacobianBoundsTable&, const BasicProbeTruth<kFeatures>&);
template std::string probe_report<kFeatures>(const BasicProbeRun<kFeatures>&, const ExperimentConfig&, const JacobianBoundsTable*,
                                          const BasicProbeTruth<kFeatures>*);
template double max_eigen_deviation<kTwoCameraFeatures>(const ImageJacobianOf<kTwoCameraFeatures>&, const ImageJacobianOf<kTwoCameraFeatures>&);
template std::vector<int> probe_waypoint_samples<kTwoCameraFeatures>(const ExperimentConfig&, const BasicTrajectory<kTwoCameraFeatures>&);
template std::string describe_probe_failure<kTwoCameraFeatures>(const JacobianProbeOf<kTwoCameraFeatures>&, double);
template JacobianBoundsTable probe_bounds_table<kTwoCameraFeatures>(const JacobianProbeOf<kTwoCameraFeatures>&, const ProbeSettings&, int,
                                                        const std::string&);
template ProbeQuality probe_quality<kTwoCameraFeatures>(const JacobianBoundsTable&, const BasicProbeTruth<kTwoCameraFeatures>&);
template std::string probe_report<kTwoCameraFeatures>(const BasicProbeRun<kTwoCameraFeatures>&, const ExperimentConfig&, const JacobianBoundsTable*,
                                          const BasicProbeTruth<kTwoCameraFeatures>*);

}  // namespace ilc::experiment
