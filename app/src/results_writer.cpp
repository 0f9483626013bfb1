#include "ilc/experiment/results_writer.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ilc/core/training_events.hpp"

namespace ilc::experiment {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string events_text(const TrialResult& r, double tau) {
  std::string s;
  auto add = [&](const std::string& t) { s += (s.empty() ? "" : ", ") + t; };
  if (r.aborted) add("ABORTED: " + r.abort_reason);
  if (r.events & ilc::kEventTrialStopped) add("stopped at " + fmt("%.2f", r.cut_at * tau) + " s (segment cut)");
  if (r.events & ilc::kEventSegmentTrained) add("segment trained");
  if (r.events & ilc::kEventSegmentExtended) add("segment extended to t_f");
  if (r.events & ilc::kEventTrajectoryComplete) add("whole trajectory in Omega_D");
  return s;
}

// A Cartesian figure: printed with `f`, or `missing` when there is no ground
// truth (NaN: a real cell).
std::string mm(const char* f, double v, const char* missing) { return std::isnan(v) ? std::string(missing) : fmt(f, v); }

}  // namespace

std::string trials_csv(const std::vector<NamedRun>& runs) {
  std::string f = std::string(kTrialsHeader) + "\n";
  for (const auto& nr : runs)
    for (const auto& t : nr.run.trials) {
      char line[256];
      std::snprintf(line, sizeof line, "%s,%d,%.2f,%d,%s,%s,%.9e,%d\n", t.method.c_str(), t.trial, t.segment_end_s,
                    t.samples_tracked, mm("%.6f", t.rms_mm, "").c_str(), mm("%.6f", t.max_mm, "").c_str(),
                    t.max_feature_err, t.left_permitted_region ? 1 : 0);
      f += line;
    }
  return f;
}

std::string errors_csv(const TrialResult& trial) {
  std::string f = std::string(kErrorsHeader) + "\n";
  for (const auto& e : trial.samples) {
    char line[192];
    std::snprintf(line, sizeof line, "%.2f,%s,%s,%s,%.9e\n", e.t, mm("%.6f", 1000 * e.cartesian(0), "").c_str(),
                  mm("%.6f", 1000 * e.cartesian(1), "").c_str(), mm("%.6f", 1000 * e.cartesian(2), "").c_str(),
                  e.image_norm);
    f += line;
  }
  return f;
}

template <int N>
std::string demonstration_csv(const BasicTrajectory<N>& demo, double pixel_pitch_m) {
  std::string f = "time_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px";
  if (N == kTwoCameraFeatures) f += ",c2u1_px,c2v1_px,c2u2_px,c2v2_px,c2u3_px,c2v3_px,c2u4_px,c2v4_px";
  f += "\n";
  for (std::size_t k = 0; k < demo.samples(); ++k) {
    char line[32];
    std::snprintf(line, sizeof line, "%.2f", demo.time(k));
    f += line;
    const auto& x = demo.x_d(k);
    for (int i = 0; i < N; ++i) {
      std::snprintf(line, sizeof line, ",%.3f", x(i) / pixel_pitch_m);
      f += line;
    }
    f += '\n';
  }
  return f;
}
template std::string demonstration_csv<kFeatures>(const BasicTrajectory<kFeatures>&, double);
template std::string demonstration_csv<kTwoCameraFeatures>(const BasicTrajectory<kTwoCameraFeatures>&, double);

std::string progress_line(const TrialResult& r, int trials) {
  char b[256];
  const double tau = r.samples.size() > 1 ? r.samples[1].t - r.samples[0].t : 0.02;
  std::snprintf(b, sizeof b, "%-7s trial %3d/%d  segment 0-%.2f s  tracked %3d  rms %8s mm  max %8s mm  max|e| %.2e",
                r.method.c_str(), r.trial, trials, r.segment_end_s, r.samples_tracked, mm("%.3f", r.rms_mm, "n/a").c_str(),
                mm("%.3f", r.max_mm, "n/a").c_str(), r.max_feature_err);
  std::string s = b;
  const std::string ev = events_text(r, tau);
  if (!ev.empty()) s += "  [" + ev + "]";
  return s;
}

std::string summary_table(const std::vector<NamedRun>& runs, const ExperimentConfig& config) {
  const MethodRun* ilc = nullptr;
  const MethodRun* bro = nullptr;
  const MethodRun* paper = nullptr;  // Broyden with the paper's s and K, beside one tuned for the cell
  for (const auto& nr : runs) {
    if (nr.method == "ilc") ilc = &nr.run;
    if (nr.method == "broyden") bro = &nr.run;
    if (nr.method == "broyden-paper") paper = &nr.run;
  }
  if (bro == nullptr) std::swap(bro, paper);  // the paper's alone takes Broyden's column
  std::ostringstream o;
  o << "trial | ILC-NN: segment end [s]  rms [mm]  max [mm] | Broyden: rms [mm]  max [mm]\n";
  o << "------+--------------------------------------------+---------------------------\n";
  for (int i = 0; i < config.trials; ++i) {
    char b[200];
    std::string left = "                                           ";
    std::string right;
    if (ilc && i < static_cast<int>(ilc->trials.size())) {
      const auto& t = ilc->trials[static_cast<std::size_t>(i)];
      std::snprintf(b, sizeof b, " %10.2f%s  %10s  %9s", t.segment_end_s, t.cut_at >= 0 ? "*" : " ",
                    mm("%.3f", t.rms_mm, "n/a").c_str(), mm("%.3f", t.max_mm, "n/a").c_str());
      left = b;
      left.resize(43, ' ');
    }
    if (bro && i < static_cast<int>(bro->trials.size())) {
      const auto& t = bro->trials[static_cast<std::size_t>(i)];
      std::snprintf(b, sizeof b, " %10s  %9s", mm("%.3f", t.rms_mm, "n/a").c_str(), mm("%.3f", t.max_mm, "n/a").c_str());
      right = b;
    }
    std::snprintf(b, sizeof b, "%5d |%s |%s\n", i + 1, left.c_str(), right.c_str());
    o << b;
  }
  o << "(* the trial left Omega_M and stopped there: the segment was cut)\n";
  if (ilc && !ilc->trials.empty() && ilc->trials.front().trial != 1)
    o << "(ILC-NN resumed from its --state file: row i is its trial " << ilc->trials.front().trial - 1
      << " + i; Broyden's trials are 1..N)\n";
  if (ilc && !ilc->trials.empty()) {
    const auto& last = ilc->trials.back();
    bool any_left = false;
    for (const auto& t : ilc->trials) any_left = any_left || t.left_permitted_region;
    o << "ILC-NN: left the permitted region during training: " << (any_left ? "YES" : "no") << "\n";
    o << "ILC-NN: whole 5 s inside Omega_D first at trial "
      << (ilc->first_trial_all_in_omega_d > 0 ? std::to_string(ilc->first_trial_all_in_omega_d) : std::string("(not reached)"))
      << "\n";
    o << "ILC-NN: last trial tracked " << last.samples_tracked << " samples, rms " << mm("%.3f", last.rms_mm, "n/a")
      << " mm, max " << mm("%.3f", last.max_mm, "n/a") << " mm\n";
  }
  if (bro && !bro->trials.empty()) {
    const auto& last = bro->trials.back();
    o << "Broyden: last trial rms " << mm("%.3f", last.rms_mm, "n/a") << " mm, max " << mm("%.3f", last.max_mm, "n/a")
      << " mm\n";
  }
  if (paper && !paper->trials.empty()) {
    const auto& last = paper->trials.back();
    o << "Broyden with the paper's s = 0.01, K = 13: last trial rms " << mm("%.3f", last.rms_mm, "n/a") << " mm, max "
      << mm("%.3f", last.max_mm, "n/a") << " mm\n";
  }
  if (ilc && bro && !ilc->trials.empty() && !bro->trials.empty() && ilc->trials.back().rms_mm > 0) {
    const bool resumed = ilc->trials.front().trial != 1;
    o << "ratio of final RMS, Broyden / ILC-NN: " << fmt("%.1f", bro->trials.back().rms_mm / ilc->trials.back().rms_mm)
      << (resumed ? "x (ILC-NN trial " + std::to_string(ilc->trials.back().trial) + ", Broyden trial " +
                        std::to_string(bro->trials.back().trial) + ")\n"
                  : "x (trial " + std::to_string(config.trials) + ")\n");
  }
  if (ilc && paper && !ilc->trials.empty() && !paper->trials.empty() && ilc->trials.back().rms_mm > 0)
    o << "ratio of final RMS, Broyden with the paper's s and K / ILC-NN: "
      << fmt("%.1f", paper->trials.back().rms_mm / ilc->trials.back().rms_mm) << "x\n";
  bool cartesian = false;
  for (const auto& nr : runs)
    for (const auto& t : nr.run.trials) cartesian = cartesian || t.has_cartesian;
  if (!runs.empty() && !cartesian)
    o << "n/a: the Cartesian errors (rms and max [mm] here and in trials.csv, ex/ey/ez in errors_*.csv, the Broyden / "
         "ILC-NN ratio) need the simulator's ground truth, which a real cell does not have; the image errors, the "
         "regions and the segments are measured\n";
  return o.str();
}

}  // namespace ilc::experiment

namespace ilc::experiment {
namespace {

std::string us_cell(loop::Nanos ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", loop::to_microseconds(ns));
  return b;
}

std::string stats_line(const char* what, const LoopStatistics& s) {
  char b[512];
  auto pct = [](const auto& h, std::uint32_t p) { return loop::to_microseconds(h.percentile(p)); };
  std::snprintf(b, sizeof b,
                "  %s: %llu cycles, %u overruns, %u skipped, %u log drops; p50/p99/max [us]: read %.1f/%.1f/%.1f, "
                "update %.1f/%.1f/%.1f, write %.1f/%.1f/%.1f, wake-up %.1f/%.1f/%.1f\n",
                what, static_cast<unsigned long long>(s.cycles), s.overruns, s.skipped, s.log_drops,
                pct(s.read_time, 50000), pct(s.read_time, 99000), loop::to_microseconds(s.read_time.max()),
                pct(s.update_time, 50000), pct(s.update_time, 99000), loop::to_microseconds(s.update_time.max()),
                pct(s.write_time, 50000), pct(s.write_time, 99000), loop::to_microseconds(s.write_time.max()),
                pct(s.wake_latency, 50000), pct(s.wake_latency, 99000), loop::to_microseconds(s.wake_latency.max()));
  return b;
}

}  // namespace

std::string cycles_csv(const std::vector<NamedRun>& runs, loop::Nanos period) {
  std::string f =
      "method,trial,sample,counter,halted,wake_latency_us,read_us,update_us,write_us,work_us,sync_to_replies_us,"
      "sync_to_setpoints_us,sync_lateness_us,sync_period_jitter_us\n";
  for (const NamedRun& nr : runs) {
    const std::vector<CycleRow>& rows = nr.run.cycles;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const CycleRow& c = rows[i];
      const bool bus = c.sync_counter != 0;
      const loop::Nanos written = c.release + c.wake_latency + c.work_time;
      f += nr.method + "," + std::to_string(c.trial) + "," + std::to_string(c.sample) + "," +
           std::to_string(c.sync_counter) + "," + (c.halted ? "1" : "0") + "," + us_cell(c.wake_latency) + "," +
           us_cell(c.read_time) + "," + us_cell(c.update_time) + "," + us_cell(c.write_time) + "," +
           us_cell(c.work_time) + "," + (bus ? us_cell(c.last_reply_rx - c.sync_sent) : "") + "," +
           (bus ? us_cell(written - c.sync_sent) : "") + "," + (period > 0 ? us_cell(c.wake_latency) : "") + ",";
      const bool has_previous = i > 0 && rows[i - 1].trial == c.trial && rows[i - 1].sample + 1 == c.sample;
      if (period > 0 && bus && has_previous) {
        const loop::Nanos d = c.sync_sent - rows[i - 1].sync_sent - period;
        f += us_cell(d < 0 ? -d : d);
      }
      f += "\n";
    }
  }
  return f;
}

std::string loop_report(const NamedRun& nr) {
  std::string s = nr.method + " loop (the executor's own measurements):\n";
  if (nr.run.trial_loop) s += stats_line("trial cycles", *nr.run.trial_loop);
  if (nr.run.return_loop && nr.run.return_loop->cycles > 0) s += stats_line("return moves", *nr.run.return_loop);
  return s;
}

}  // namespace ilc::experiment
