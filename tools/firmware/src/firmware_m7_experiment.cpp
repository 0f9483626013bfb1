// See firmware_m7_experiment.hpp. The trial loop and the printed figures are those of
// firmware_experiment.cpp's run_experiment, with IlcTrainer (a const model and its data) in
// place of IlcController and the in-image cell of paper_cell.hpp.
#include "firmware_m7_experiment.hpp"

#include <cmath>
#include <cstdint>

#include "line_buffer.hpp"

namespace ilc::firmware {
namespace {

constexpr int kTrials = 25;  // the paper's Fig. 6 shows 25 trials

using Features = Vec<float, cell::kN>;
using Joints = Vec<float, cell::kM>;
using Trainer = IlcTrainer<PaperModel>;
using Line = LineBuffer<192>;

Features advance(int k, const Features& x, const Joints& u) {
  cell::Features xa{};
  cell::Joints ua{};
  for (int i = 0; i < cell::kN; ++i) xa[static_cast<std::size_t>(i)] = x(i);
  for (int j = 0; j < cell::kM; ++j) ua[static_cast<std::size_t>(j)] = u(j);
  const cell::Features next = cell::advance(k, xa, ua);
  Features r;
  for (int i = 0; i < cell::kN; ++i) r(i) = next[static_cast<std::size_t>(i)];
  return r;
}

Features start() {
  const cell::Features s = cell::start();
  Features r;
  for (int i = 0; i < cell::kN; ++i) r(i) = s[static_cast<std::size_t>(i)];
  return r;
}

// The paper's initialisation (section 5): the Jacobian weights at their lower bounds.
bool initialise(Trainer& trainer) {
  if (!ok(trainer.reset())) return false;
  const PaperModel& model = trainer.model();
  for (int k = 0; k < model.length(); ++k) {
    const float* lower = model.bounds().lower_stored(k);
    PaperModel::Row initial;
    for (int l = 0; l < cell::kN; ++l)
      for (int c = 0; c < cell::kM; ++c) initial.W_l[static_cast<std::size_t>(l)](0, c) = lower[l * cell::kM + c];
    if (!ok(trainer.set_row_weights(k, initial))) return false;
  }
  return true;
}

struct TrialResult {
  bool ok = false;
  float rms = 0.0f;  // sqrt(mean over the tracked samples of ||x_d(k) - x(k)||^2)
  TrialSummary<float> summary{};
};

TrialResult run_trial(Trainer& trainer) {
  TrialResult result;
  if (!ok(trainer.begin_trial())) return result;
  Features x = start();  // the arm is reset to the demonstration's start
  float sum_squares = 0.0f;
  int tracked = 0;
  for (int k = 0; k < trainer.length(); ++k) {
    Trainer::StepOutput out;
    if (!ok(trainer.step(k, x, out))) return result;
    const Features e = Features(trainer.desired().at(k)) - x;
    sum_squares += e.squaredNorm();
    ++tracked;
    if (out.trial_finished) break;
    x = advance(k, x, out.command);
  }
  if (!ok(trainer.end_trial(result.summary))) return result;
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

int run_m7_experiment(const PaperModel& model, PaperData& data, LineSink sink) {
  Trainer trainer(model, data);
  Line line;
  line.append("ilc-firmware profile=m7_paper");
  line.append(" n=").append_unsigned(PaperModel::kN).append(" m=").append_unsigned(PaperModel::kM);
  line.append(" L=").append_unsigned(PaperModel::kL).append(" K=").append_unsigned(PaperModel::kK);
  line.append(" trials=").append_unsigned(kTrials).append(" scalar=float");
  emit(sink, line);

  if (!initialise(trainer)) {
    line.append("result=fail reason=configure");
    emit(sink, line);
    return 1;
  }

  float first_rms = 0.0f;
  float last_rms = 0.0f;
  int complete_at = 0;  // trial whose summary first reported the whole trajectory in Omega_D
  for (int trial = 0; trial < kTrials; ++trial) {
    const TrialResult r = run_trial(trainer);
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

  line.append("table_bytes=").append_unsigned(PaperData::table_bytes());
  line.append(" table_fnv1a64=").append_hex(trainer.table_hash(), 16);
  line.append(" state_fnv1a64=").append_hex(trainer.state_hash(), 16);
  emit(sink, line);

  const bool learned = last_rms < first_rms && complete_at > 0;
  line.append(learned ? "result=ok" : "result=fail reason=not-learned");
  line.append(" complete_at_trial=").append_unsigned(static_cast<unsigned>(complete_at));
  line.append(" first_rms=").append_float(first_rms).append(" last_rms=").append_float(last_rms);
  emit(sink, line);
  return learned ? 0 : 1;
}

}  // namespace ilc::firmware
