#include "ilc/experiment/experiment_config.hpp"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_file.hpp"

namespace ilc::experiment {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string parse_double(const std::string& v, double lo, double hi, double& out) {
  if (v.empty()) return "empty value";
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (*end != '\0') return "'" + v + "' is not a number";
  std::ostringstream o;
  if (errno == ERANGE) {  // a number, but not one a double holds: say which way
    o << "'" << v << "' "
      << (std::fabs(d) > 1 ? "overflows a double (beyond 1.8e308)"
                           : "underflows: it is below the smallest normal double, 2.2e-308")
      << "; allowed: [" << lo << ", " << hi << "]";
    return o.str();
  }
  if (!std::isfinite(d)) return "'" + v + "' is not finite";
  if (d < lo || d > hi) {
    o << "'" << v << "' is outside [" << lo << ", " << hi << "]";
    return o.str();
  }
  out = d;
  return {};
}

std::string parse_int(const std::string& v, long lo, long hi, long& out) {
  if (v.empty()) return "empty value";
  char* end = nullptr;
  errno = 0;
  const long d = std::strtol(v.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return "'" + v + "' is not an integer";
  if (d < lo || d > hi) return "'" + v + "' is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  out = d;
  return {};
}

std::string parse_bool(const std::string& v, bool& out) {
  if (v == "1" || v == "true" || v == "on" || v == "yes") return out = true, std::string{};
  if (v == "0" || v == "false" || v == "off" || v == "no") return out = false, std::string{};
  return "'" + v + "' is not a boolean (true/false)";
}

struct Key {
  const char* help;
  std::function<std::string(ExperimentConfig&, const std::string&)> set;
  std::function<std::string(const ExperimentConfig&)> get;
};

std::string num(double d) {
  std::ostringstream o;
  o << d;
  return o.str();
}

// `count` comma-separated numbers (each within +-1e3), into out (unchanged on
// an error); `expected` says what they are when their count is wrong, and
// `item` names the one that is not a number.
std::string parse_list(const std::string& v, std::size_t count, std::vector<double>& out, const std::string& expected,
                       const char* item) {
  std::vector<std::string> items;
  std::stringstream ss(v);
  std::string cell;
  while (std::getline(ss, cell, ',')) items.push_back(trim(cell));
  if (!v.empty() && v.back() == ',') items.emplace_back();
  if (items.size() != count) return "expected " + expected + ", got " + std::to_string(items.size());
  std::vector<double> x(count);
  for (std::size_t j = 0; j < count; ++j) {
    const std::string e = parse_double(items[j], -1e3, 1e3, x[j]);
    if (!e.empty()) return std::string(item) + " " + std::to_string(j + 1) + ": " + e;
  }
  out = x;
  return {};
}

// Six comma-separated joint angles a,b,c,d,e,f [rad].
std::string parse_joints(const std::string& v, Joints& out) {
  std::vector<double> x;
  const std::string e = parse_list(v, 6, x, "six joint angles a,b,c,d,e,f [rad]", "joint");
  if (!e.empty()) return e;
  for (int j = 0; j < 6; ++j) out(j) = x[static_cast<std::size_t>(j)];
  return {};
}

std::string joints_text(const Joints& q) {
  std::string s = num(q(0));
  for (int j = 1; j < 6; ++j) {
    s += ',';
    s += num(q(j));
  }
  return s;
}

const std::map<std::string, Key>& keys() {
  static const std::map<std::string, Key> k = {
      {"trials", {"trials per method",
                  [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 10000, x); if (e.empty()) c.trials = int(x); return e; },
                  [](const ExperimentConfig& c) { return std::to_string(c.trials); }}},
      {"methods", {"comma-separated list of ilc, broyden, broyden-paper (Broyden with the paper's s = 0.01 and "
                   "K = 13 whatever broyden.* says: beside a Broyden tuned for the cell)",
                   [](ExperimentConfig& c, const std::string& v) {
                     std::vector<std::string> m;
                     std::stringstream ss(v);
                     std::string item;
                     while (std::getline(ss, item, ',')) {
                       item = trim(item);
                       if (item != "ilc" && item != "broyden" && item != "broyden-paper")
                         return "unknown method '" + item + "' (ilc, broyden, broyden-paper)";
                       if (std::find(m.begin(), m.end(), item) != m.end()) return "method '" + item + "' given twice";
                       m.push_back(item);
                     }
                     if (m.empty()) return std::string("no method given");
                     c.methods = m;
                     return std::string{};
                   },
                   [](const ExperimentConfig& c) { std::string s; for (auto& m : c.methods) s += (s.empty() ? "" : ",") + m; return s; }}},
      {"ilc.k2", {"K2, feedback gain of (24) [1/s]",
                  [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1e6, c.ilc.k2); },
                  [](const ExperimentConfig& c) { return num(c.ilc.k2); }}},
      {"ilc.f", {"F, desired-velocity learning gain, law (9)",
                 [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1e6, c.ilc.f); },
                 [](const ExperimentConfig& c) { return num(c.ilc.f); }}},
      {"ilc.f_j", {"F_J, Jacobian learning gain, laws (13)/(20)",
                   [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1e6, c.ilc.f_j); },
                   [](const ExperimentConfig& c) { return num(c.ilc.f_j); }}},
      {"ilc.eps_m", {"permitted region Omega_M, image-error norm [m on the sensor]",
                     [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-12, 1, c.ilc.eps_m); },
                     [](const ExperimentConfig& c) { return num(c.ilc.eps_m); }}},
      {"ilc.eps_d", {"desired region Omega_D [m on the sensor]",
                     [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-12, 1, c.ilc.eps_d); },
                     [](const ExperimentConfig& c) { return num(c.ilc.eps_d); }}},
      {"ilc.eps_f", {"deadzone width per component, eq. (4) [m on the sensor]",
                     [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-15, 1, c.ilc.eps_f); },
                     [](const ExperimentConfig& c) { return num(c.ilc.eps_f); }}},
      {"ilc.one_step_ahead", {"one-step-ahead modification of section 5 (true/false)",
                              [](ExperimentConfig& c, const std::string& v) { return parse_bool(v, c.ilc.one_step_ahead); },
                              [](const ExperimentConfig& c) { return std::string(c.ilc.one_step_ahead ? "true" : "false"); }}},
      {"ilc.generalisation", {"initialisation of new segment rows: velocity (paper: the mean xdot_d_hat of the last trained rows) or desired-velocity-offset (the desired velocity plus that mean's offset from it)",
                              [](ExperimentConfig& c, const std::string& v) {
                                if (v == "velocity") c.ilc.generalisation = ilc::Generalisation::kAverageVelocity;
                                else if (v == "desired-velocity-offset") c.ilc.generalisation = ilc::Generalisation::kDesiredVelocityOffset;
                                else return "'" + v + "' is not one of velocity, desired-velocity-offset";
                                return std::string{};
                              },
                              [](const ExperimentConfig& c) {
                                return std::string(c.ilc.generalisation == ilc::Generalisation::kAverageVelocity ? "velocity"
                                                                                                             : "desired-velocity-offset");
                              }}},
      {"ilc.generalisation_window", {"rows averaged at the end of the trained segment",
                                     [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 1000, x); if (e.empty()) c.ilc.generalisation_window = int(x); return e; },
                                     [](const ExperimentConfig& c) { return std::to_string(c.ilc.generalisation_window); }}},
      {"ilc.solver_damping", {"relative damping of the least-norm solve (see least_norm_solver.hpp)",
                              [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1, c.ilc.solver_damping); },
                              [](const ExperimentConfig& c) { return num(c.ilc.solver_damping); }}},
      {"ilc.innovation_pole", {"innovation learning: the laws learn from e_delta(k) - b e_delta(k-1); 0 <= b <= 0.999 (0: paper)",
                               [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 0.999, c.ilc.innovation_pole); },
                               [](const ExperimentConfig& c) { return num(c.ilc.innovation_pole); }}},
      {"ilc.learning_lead", {"delay-aware learning: row k-d learns from e(k); d = the loop delay in samples, 0..6 (0: paper)",
                             [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 0, 6, x); if (e.empty()) c.ilc.learning_lead = int(x); return e; },
                             [](const ExperimentConfig& c) { return std::to_string(c.ilc.learning_lead); }}},
      {"ilc.learning_signal", {"what the laws learn from: innovation (e_delta(k) - b e_delta(k-1), paper with b = 0) or joint-space (the error change the controller's own corrections do not explain, mapped into the joints through each sample's own row, then back: each sample's error is corrected where it was measured)",
                               [](ExperimentConfig& c, const std::string& v) {
                                 if (v == "innovation") c.ilc.learning_signal = ilc::LearningSignal::kInnovationPole;
                                 else if (v == "joint-space") c.ilc.learning_signal = ilc::LearningSignal::kJointSpace;
                                 else return "'" + v + "' is not one of innovation, joint-space";
                                 return std::string{};
                               },
                               [](const ExperimentConfig& c) {
                                 return std::string(c.ilc.learning_signal == ilc::LearningSignal::kJointSpace ? "joint-space"
                                                                                                             : "innovation");
                               }}},
      {"ilc.gain_decay", {"decreasing gains: each row's learning gains x 1/(1 + decay n), n = trials it learned in (0: paper)",
                          [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1000, c.ilc.gain_decay); },
                          [](const ExperimentConfig& c) { return num(c.ilc.gain_decay); }}},
      {"ilc.one_step_ahead_correction", {"scale of the one-step-ahead correction term F(0) e_delta, 0..1 (1: paper)",
                                         [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1, c.ilc.one_step_ahead_correction); },
                                         [](const ExperimentConfig& c) { return num(c.ilc.one_step_ahead_correction); }}},
      {"ilc.trial_filter_hz", {"zero-phase low-pass of each trial's xdot_d_hat increments along the rows, cutoff [Hz] below 12.5 (0: off, paper)",
                               [](ExperimentConfig& c, const std::string& v) {
                                 double d = 0;
                                 auto e = parse_double(v, 0, 12.5, d);
                                 if (!e.empty()) return e;
                                 // the filter's design needs cutoff x period < 0.25 (zero_phase_lowpass.hpp)
                                 if (d >= 12.5) return std::string("must be below 12.5 Hz (a quarter of the 50 Hz sample rate)");
                                 c.ilc.trial_filter_hz = d;
                                 return std::string{};
                               },
                               [](const ExperimentConfig& c) { return num(c.ilc.trial_filter_hz); }}},
      {"ilc.correction_decay", {"the correction terms ((K1 + K2) e and the one-step-ahead F(0) e_delta) x 1/(1 + decay n) per row (0: paper)",
                                [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1000, c.ilc.correction_decay); },
                                [](const ExperimentConfig& c) { return num(c.ilc.correction_decay); }}},
      {"ilc.velocity_prior", {"initial xdot_d_hat: zero (paper) or desired (the desired trajectory's own velocity per row)",
                              [](ExperimentConfig& c, const std::string& v) {
                                if (v == "zero") c.ilc.velocity_prior = VelocityPrior::kZero;
                                else if (v == "desired") c.ilc.velocity_prior = VelocityPrior::kDesired;
                                else return "'" + v + "' is not one of zero, desired";
                                return std::string{};
                              },
                              [](const ExperimentConfig& c) { return std::string(c.ilc.velocity_prior == VelocityPrior::kDesired ? "desired" : "zero"); }}},
      {"broyden.s", {"s of the Broyden update (22)",
                     [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-15, 1e6, c.broyden.s); },
                     [](const ExperimentConfig& c) { return num(c.broyden.s); }}},
      {"broyden.k", {"K of the Broyden control (22) [1/s]",
                     [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1e6, c.broyden.k); },
                     [](const ExperimentConfig& c) { return num(c.broyden.k); }}},
      {"sim.noise_px", {"Gaussian image noise, standard deviation [pixels]",
                        [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 100, c.noise_px); },
                        [](const ExperimentConfig& c) { return num(c.noise_px); }}},
      {"sim.latency_frames", {"camera latency [frames]",
                              [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 0, 16, x); if (e.empty()) c.latency_frames = int(x); return e; },
                              [](const ExperimentConfig& c) { return std::to_string(c.latency_frames); }}},
      {"sim.seed", {"seed of the noise streams",
                    [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 0, 2147483647L, x); if (e.empty()) c.seed = std::uint64_t(x); return e; },
                    [](const ExperimentConfig& c) { return std::to_string(c.seed); }}},
      {"sim.drive_lag_s", {"first-order lag of the joint drives [s] (0 = ideal)",
                           [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1, c.drive_lag_s); },
                           [](const ExperimentConfig& c) { return num(c.drive_lag_s); }}},
      {"sim.demonstration", {"the teacher's motion: a CSV file 'start_s,duration_s,d1,d2,d3,d4,d5,d6', one minimum-jerk "
                             "sub-movement per row [s, s, rad x 6]; a relative path is relative to the current "
                             "directory; empty = the built-in preset",
                             [](ExperimentConfig& c, const std::string& v) {
                               // Read and checked by the simulator when it builds the world
                               // (check_world: before anything runs).
                               c.demonstration_file = v;
                               return std::string{};
                             },
                             [](const ExperimentConfig& c) { return c.demonstration_file; }}},
      {"sim.start_joints", {"the teacher's (and every trial's) start pose, six joint angles a,b,c,d,e,f [rad]",
                            [](ExperimentConfig& c, const std::string& v) { return parse_joints(v, c.start_joints); },
                            [](const ExperimentConfig& c) { return joints_text(c.start_joints); }}},
      {"sim.camera_distance", {"camera distance from its look-at point along its optical axis [m], > 0.3; "
                               "0 = the built-in camera (1.685 m) as it is",
                               [](ExperimentConfig& c, const std::string& v) {
                                 double d = 0;
                                 auto e = parse_double(v, 0, 1000, d);
                                 if (!e.empty()) return e;
                                 if (d != 0.0 && !(d > kSimulatedMinCameraDistance))
                                   return "'" + v + "' must be 0 (the built-in camera) or > " + num(kSimulatedMinCameraDistance) + " m";
                                 c.camera_distance = d;
                                 return std::string{};
                               },
                               [](const ExperimentConfig& c) { return num(c.camera_distance); }}},
      {"cell.cameras", {"cameras of the cell: 1, or 2 (a second static uncalibrated camera: 16 image features, camera 1's "
                        "then camera 2's; the simulator puts it at sim.camera2)",
                        [](ExperimentConfig& c, const std::string& v) {
                          long n = 0;
                          auto e = parse_int(v, 1, 2, n);
                          if (!e.empty()) return e;
                          c.cameras = static_cast<int>(n);
                          return std::string{};
                        },
                        [](const ExperimentConfig& c) { return std::to_string(c.cameras); }}},
      {"sim.camera2", {"with cell.cameras = 2, the simulated camera 2: azimuth_deg,elevation_deg,distance_m (camera 1's "
                       "view turned by the azimuth about the vertical through its look-at point, at the elevation above "
                       "the horizontal, the distance from that point [m], > 0.3)",
                       [](ExperimentConfig& c, const std::string& v) {
                         std::vector<double> x;
                         auto e = parse_list(v, 3, x, "azimuth_deg,elevation_deg,distance_m", "value");
                         if (!e.empty()) return e;
                         if (!(x[0] >= -180.0 && x[0] <= 180.0)) return "'" + v + "': the azimuth must lie in -180 .. 180 deg";
                         if (!(x[1] > -90.0 && x[1] < 90.0)) return "'" + v + "': the elevation must lie strictly between -90 and 90 deg";
                         if (!(x[2] > kSimulatedMinCameraDistance && x[2] <= 1000.0))
                           return "'" + v + "': the distance must be > " + num(kSimulatedMinCameraDistance) + " m";
                         c.camera2 = SecondCameraView{x[0], x[1], x[2]};
                         return std::string{};
                       },
                       [](const ExperimentConfig& c) {
                         return num(c.camera2.azimuth_deg) + "," + num(c.camera2.elevation_deg) + "," + num(c.camera2.distance_m);
                       }}},
      {"sim.drive_accel_limit", {"acceleration limit of every joint drive [rad/s^2] (0 = none, ideal)",
                                 [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1e6, c.drive_accel_limit); },
                                 [](const ExperimentConfig& c) { return num(c.drive_accel_limit); }}},
      {"sim.transport", {"when a set-point acts: ideal (over [k, k+1], the paper's model) or canopen (cyclic synchronous "
                         "CANopen: the set-point computed from sample k acts over [k+1, k+2])",
                         [](ExperimentConfig& c, const std::string& v) {
                           if (v == "ideal") c.canopen_transport = false;
                           else if (v == "canopen") c.canopen_transport = true;
                           else return "'" + v + "' is not one of ideal, canopen";
                           return std::string{};
                         },
                         [](const ExperimentConfig& c) { return std::string(c.canopen_transport ? "canopen" : "ideal"); }}},
      {"sim.demonstration_latency", {"with sim.latency_frames = L > 0: camera (x_d(k) recorded through the same camera, the "
                                     "teacher's image of sample k-L) or none (x_d(k) exact at k)",
                                     [](ExperimentConfig& c, const std::string& v) {
                                       if (v == "camera") c.demonstration_through_camera = true;
                                       else if (v == "none") c.demonstration_through_camera = false;
                                       else return "'" + v + "' is not one of camera, none";
                                       return std::string{};
                                     },
                                     [](const ExperimentConfig& c) {
                                       return std::string(c.demonstration_through_camera ? "camera" : "none");
                                     }}},
      {"sim.demonstration_noise", {"the simulator's recording of the teacher: none (exact, the default) or camera (through "
                                   "the camera with its image noise sim.noise_px and latency, as a real teach)",
                                   [](ExperimentConfig& c, const std::string& v) {
                                     if (v == "camera") c.demonstration_noise = true;
                                     else if (v == "none") c.demonstration_noise = false;
                                     else return "'" + v + "' is not one of camera, none";
                                     return std::string{};
                                   },
                                   [](const ExperimentConfig& c) { return std::string(c.demonstration_noise ? "camera" : "none"); }}},
      {"demo.smoothing_hz", {"a zero-phase low-pass (second-order Butterworth, forward and backward) of the desired "
                             "trajectory before training, cutoff [Hz] below 12.5; 0 = none (docs/teach.md)",
                             [](ExperimentConfig& c, const std::string& v) {
                               double d = 0;
                               auto e = parse_double(v, 0, 12.5, d);
                               if (!e.empty()) return e;
                               if (d != 0.0 && d < 0.05) return std::string("must be 0 (none) or at least 0.05 Hz");
                               if (d >= 12.5) return std::string("must be below 12.5 Hz (a quarter of the 50 Hz sample rate)");
                               c.demo_smoothing_hz = d;
                               return std::string{};
                             },
                             [](const ExperimentConfig& c) { return num(c.demo_smoothing_hz); }}},
      {"bounds.fraction", {"half-width of the Jacobian bounds (23), relative",
                           [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 10, c.bound_fraction); },
                           [](const ExperimentConfig& c) { return num(c.bound_fraction); }}},
      {"demo.features", {"train from a recorded demonstration: a CSV file 't_s,u1_px,...,v4_px', one row per sample "
                         "in pixels (docs/teach.md; --record-demo writes one); empty = the simulator's internal recording",
                         [](ExperimentConfig& c, const std::string& v) {
                           if (v.empty()) {
                             c.demo_features_file.clear();
                             c.recorded_demonstration.reset();
                             return std::string{};
                           }
                           try {
                             c.recorded_demonstration = std::make_shared<const RecordedDemonstration>(
                                 read_demonstration_file(v, builtin_teach_geometry()));
                           } catch (const std::exception& e) {
                             return std::string(e.what());
                           }
                           c.demo_features_file = v;
                           return std::string{};
                         },
                         [](const ExperimentConfig& c) { return c.demo_features_file; }}},
      {"bounds.file", {"the bounds (23) from a CSV file 'k,lo_u1_q1,...,hi_v4_q6' [px/rad], one row per sample "
                       "(docs/teach.md); empty = the simulator's truth with bounds.fraction (simulation only)",
                       [](ExperimentConfig& c, const std::string& v) {
                         if (v.empty()) {
                           c.bounds_file.clear();
                           c.bounds_table.reset();
                           return std::string{};
                         }
                         try {
                           c.bounds_table =
                               std::make_shared<const JacobianBoundsTable>(read_bounds_file(v, builtin_teach_geometry()));
                         } catch (const std::exception& e) {
                           return std::string(e.what());
                         }
                         c.bounds_file = v;
                         return std::string{};
                       },
                       [](const ExperimentConfig& c) { return c.bounds_file; }}},
      {"probe.design", {"the probe's joint offsets: fractional-factorial (2^(6-2), 16 poses), fractional-factorial-8 "
                        "(2^(6-3), 8 poses) or one-at-a-time (12 poses)",
                        [](ExperimentConfig& c, const std::string& v) {
                          if (v == "fractional-factorial") c.probe.design = probe::DesignKind::kFractionalFactorial;
                          else if (v == "fractional-factorial-8") c.probe.design = probe::DesignKind::kFractionalFactorial8;
                          else if (v == "one-at-a-time") c.probe.design = probe::DesignKind::kOneAtATime;
                          else return "'" + v + "' is not one of fractional-factorial, fractional-factorial-8, one-at-a-time";
                          return std::string{};
                        },
                        [](const ExperimentConfig& c) { return std::string(probe::to_string(c.probe.design)); }}},
      {"probe.step_damping", {"relative damping of the probe's Gauss-Newton steps to the next waypoint (least_norm_solver.hpp)",
                              [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1, c.probe.step_damping); },
                              [](const ExperimentConfig& c) { return num(c.probe.step_damping); }}},
      {"probe.delta", {"the probe's largest offset along a direction of its design [rad]",
                       [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-4, 0.2, c.probe.delta); },
                       [](const ExperimentConfig& c) { return num(c.probe.delta); }}},
      {"probe.frames", {"camera frames averaged at every probe pose",
                        [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 1000, x); if (e.empty()) c.probe.frames = int(x); return e; },
                        [](const ExperimentConfig& c) { return std::to_string(c.probe.frames); }}},
      {"probe.settle", {"periods to wait at a probe pose after the arm stood still for two (a camera latency beyond two frames)",
                        [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 0, 100, x); if (e.empty()) c.probe.settle = int(x); return e; },
                        [](const ExperimentConfig& c) { return std::to_string(c.probe.settle); }}},
      {"probe.spacing", {"time between the probe's waypoints along the demonstration [s]",
                         [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0.02, 10, c.probe.spacing_s); },
                         [](const ExperimentConfig& c) { return num(c.probe.spacing_s); }}},
      {"probe.guides", {"guide waypoints the probe passes through between two measured ones (keeps it on the teacher's path)",
                        [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 0, 6, x); if (e.empty()) c.probe.guides = int(x); return e; },
                        [](const ExperimentConfig& c) { return std::to_string(c.probe.guides); }}},
      {"probe.secant_update", {"Broyden's update of the probe's model along its steps between waypoints (true/false)",
                               [](ExperimentConfig& c, const std::string& v) { return parse_bool(v, c.probe.secant_update); },
                               [](const ExperimentConfig& c) { return std::string(c.probe.secant_update ? "true" : "false"); }}},
      {"probe.center_frames", {"frames the probe averages after a step to a waypoint",
                               [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 1000, x); if (e.empty()) c.probe.center_frames = int(x); return e; },
                               [](const ExperimentConfig& c) { return std::to_string(c.probe.center_frames); }}},
      {"probe.guide_frames", {"frames the probe averages after a step to a guide waypoint",
                              [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 1000, x); if (e.empty()) c.probe.guide_frames = int(x); return e; },
                              [](const ExperimentConfig& c) { return std::to_string(c.probe.guide_frames); }}},
      {"probe.max_velocity", {"joint velocity limit of the probe's moves [rad/s]",
                              [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-3, 10, c.probe.max_velocity); },
                              [](const ExperimentConfig& c) { return num(c.probe.max_velocity); }}},
      {"probe.max_acceleration", {"joint acceleration limit of the probe's moves [rad/s^2]",
                                  [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 1e-3, 1000, c.probe.max_acceleration); },
                                  [](const ExperimentConfig& c) { return num(c.probe.max_acceleration); }}},
      {"probe.margin_px", {"every probe pose keeps its features this far inside the sensor [px]",
                           [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 200, c.probe.margin_px); },
                           [](const ExperimentConfig& c) { return num(c.probe.margin_px); }}},
      {"probe.slack_px", {"kept beyond the margin (and a tenth of the planned excursion) when the probe plans a pose with its linear model [px]",
                          [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 100, c.probe.slack_px); },
                          [](const ExperimentConfig& c) { return num(c.probe.slack_px); }}},
      {"probe.bound_sigmas", {"bounds (23) from a probe: the estimate -+ this many of its standard errors",
                              [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 100, c.probe.bound_sigmas); },
                              [](const ExperimentConfig& c) { return num(c.probe.bound_sigmas); }}},
      {"probe.bound_floor", {"... and at least this fraction of the row's largest |J|",
                             [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 10, c.probe.bound_floor); },
                             [](const ExperimentConfig& c) { return num(c.probe.bound_floor); }}},
      {"probe.max_cycles", {"the probe's robot time at most, in control periods (9000 = 3 min at 20 ms)",
                            [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 100, 1000000, x); if (e.empty()) c.probe.max_cycles = int(x); return e; },
                            [](const ExperimentConfig& c) { return std::to_string(c.probe.max_cycles); }}},
      {"probe.joint_lower", {"the lower joint limits a probe pose keeps 0.01 rad from, a,b,c,d,e,f [rad] (default: the simulated arm's)",
                             [](ExperimentConfig& c, const std::string& v) { return parse_joints(v, c.probe.joint_lower); },
                             [](const ExperimentConfig& c) { return joints_text(c.probe.joint_lower); }}},
      {"probe.joint_upper", {"the upper joint limits, a,b,c,d,e,f [rad] (default: the simulated arm's)",
                             [](ExperimentConfig& c, const std::string& v) { return parse_joints(v, c.probe.joint_upper); },
                             [](const ExperimentConfig& c) { return joints_text(c.probe.joint_upper); }}},
      {"out_dir", {"output directory",
                   [](ExperimentConfig& c, const std::string& v) { if (v.empty()) return std::string("empty path"); c.out_dir = v; return std::string{}; },
                   [](const ExperimentConfig& c) { return c.out_dir; }}},
  };
  return k;
}

}  // namespace

std::string apply_setting(ExperimentConfig& cfg, const std::string& key, const std::string& value) {
  // A NUL would silently cut the text where C functions (strtod, fopen) read it.
  if (key.find('\0') != std::string::npos) return "a key contains a NUL character";
  if (value.find('\0') != std::string::npos) return trim(key) + ": the value contains a NUL character";
  const auto it = keys().find(trim(key));
  if (it == keys().end()) return "unknown key '" + trim(key) + "'";
  ExperimentConfig copy = cfg;  // nothing changes on error
  const std::string e = it->second.set(copy, trim(value));
  if (!e.empty()) return trim(key) + ": " + e;
  cfg = copy;
  return {};
}

std::string load_config_file(ExperimentConfig& cfg, const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return path + ": is a directory, not a configuration file";
  std::ifstream in(path);
  if (!in) return path + ": cannot open";
  ExperimentConfig copy = cfg;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) return path + ":" + std::to_string(n) + ": expected 'key = value'";
    const std::string e = apply_setting(copy, line.substr(0, eq), line.substr(eq + 1));
    if (!e.empty()) return path + ":" + std::to_string(n) + ": " + e;
  }
  if (in.bad()) return path + ": read error after line " + std::to_string(n);
  cfg = copy;
  return {};
}

std::string validate(const ExperimentConfig& c) {
  if (!(c.ilc.eps_d < c.ilc.eps_m)) return "ilc.eps_d must be smaller than ilc.eps_m";
  const int n = 8 * c.cameras;  // image features
  if (!(c.ilc.eps_d > std::sqrt(static_cast<double>(n)) * c.ilc.eps_f))
    return "ilc.eps_d must exceed the deadzone's norm sqrt(" + std::to_string(n) + ") * ilc.eps_f (paper section 4)";
  if (c.recorded_demonstration && c.recorded_demonstration->cameras != c.cameras)
    return "demo.features " + c.demo_features_file + " holds " + std::to_string(c.recorded_demonstration->cameras) +
           " camera(s), cell.cameras is " + std::to_string(c.cameras);
  if (c.bounds_table && c.bounds_table->cameras != c.cameras)
    return "bounds.file " + c.bounds_file + " holds the Jacobians of " + std::to_string(c.bounds_table->cameras) +
           " camera(s), cell.cameras is " + std::to_string(c.cameras);
  if (c.methods.empty()) return "no method";
  for (int j = 0; j < 6; ++j)
    if (!(c.probe.joint_lower(j) < c.probe.joint_upper(j)))
      return "probe.joint_lower must lie below probe.joint_upper (joint " + std::to_string(j + 1) + ")";
  return {};
}

std::string describe(const ExperimentConfig& cfg) {
  std::ostringstream o;
  for (const auto& [name, key] : keys()) o << "  " << name << " = " << key.get(cfg) << "    # " << key.help << "\n";
  return o.str();
}

}  // namespace ilc::experiment
