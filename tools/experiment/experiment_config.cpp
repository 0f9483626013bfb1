#include "experiment_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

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

const std::map<std::string, Key>& keys() {
  static const std::map<std::string, Key> k = {
      {"trials", {"trials per method",
                  [](ExperimentConfig& c, const std::string& v) { long x; auto e = parse_int(v, 1, 10000, x); if (e.empty()) c.trials = int(x); return e; },
                  [](const ExperimentConfig& c) { return std::to_string(c.trials); }}},
      {"methods", {"comma-separated list of ilc, broyden",
                   [](ExperimentConfig& c, const std::string& v) {
                     std::vector<std::string> m;
                     std::stringstream ss(v);
                     std::string item;
                     while (std::getline(ss, item, ',')) {
                       item = trim(item);
                       if (item != "ilc" && item != "broyden") return "unknown method '" + item + "' (ilc, broyden)";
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
      {"ilc.generalisation", {"initialisation of new segment rows: none, velocity (paper), velocity+weights",
                              [](ExperimentConfig& c, const std::string& v) {
                                if (v == "none") c.ilc.generalisation = GeneralisationChoice::kNone;
                                else if (v == "velocity") c.ilc.generalisation = GeneralisationChoice::kAverageVelocity;
                                else if (v == "velocity+weights") c.ilc.generalisation = GeneralisationChoice::kAverageVelocityAndWeights;
                                else return "'" + v + "' is not one of none, velocity, velocity+weights";
                                return std::string{};
                              },
                              [](const ExperimentConfig& c) {
                                switch (c.ilc.generalisation) {
                                  case GeneralisationChoice::kNone: return std::string("none");
                                  case GeneralisationChoice::kAverageVelocity: return std::string("velocity");
                                  default: return std::string("velocity+weights");
                                }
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
      {"ilc.velocity_bound", {"bounds (18) on xdot_d_hat: finite-difference velocity +- this x max|velocity| (-1: unbounded, paper)",
                              [](ExperimentConfig& c, const std::string& v) {
                                double d = 0;
                                auto e = parse_double(v, -1, 100, d);
                                if (e.empty()) c.ilc.velocity_bound = d < 0 ? -1.0 : d;
                                return e;
                              },
                              [](const ExperimentConfig& c) { return num(c.ilc.velocity_bound); }}},
      {"broyden.solver_damping", {"relative damping of Broyden's least-norm solve",
                                  [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 1, c.broyden.solver_damping); },
                                  [](const ExperimentConfig& c) { return num(c.broyden.solver_damping); }}},
      {"ilc.kernel", {"learning kernel: constant (paper) or first-order",
                      [](ExperimentConfig& c, const std::string& v) {
                        if (v == "constant") c.ilc.kernel = KernelChoice::kConstant;
                        else if (v == "first-order") c.ilc.kernel = KernelChoice::kFirstOrder;
                        else return "'" + v + "' is not one of constant, first-order";
                        return std::string{};
                      },
                      [](const ExperimentConfig& c) { return std::string(c.ilc.kernel == KernelChoice::kConstant ? "constant" : "first-order"); }}},
      {"ilc.kernel_zero", {"zero a of the first-order kernel, -1 < a < 1",
                           [](ExperimentConfig& c, const std::string& v) { return parse_double(v, -0.999999, 0.999999, c.ilc.kernel_zero); },
                           [](const ExperimentConfig& c) { return num(c.ilc.kernel_zero); }}},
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
      {"bounds.fraction", {"half-width of the Jacobian bounds (23), relative",
                           [](ExperimentConfig& c, const std::string& v) { return parse_double(v, 0, 10, c.bound_fraction); },
                           [](const ExperimentConfig& c) { return num(c.bound_fraction); }}},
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
  if (!(c.ilc.eps_d > std::sqrt(8.0) * c.ilc.eps_f))
    return "ilc.eps_d must exceed the deadzone's norm sqrt(8) * ilc.eps_f (paper section 4)";
  if (c.methods.empty()) return "no method";
  return {};
}

std::string describe(const ExperimentConfig& cfg) {
  std::ostringstream o;
  for (const auto& [name, key] : keys()) o << "  " << name << " = " << key.get(cfg) << "    # " << key.help << "\n";
  return o.str();
}

}  // namespace ilc::experiment
