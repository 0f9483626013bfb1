// See firmware_experiment.hpp. Everything here is float and double arithmetic on fixed-size
// objects: no libm call except sqrt (inside the controller and the RMS) and round (the CAN
// codecs), no heap, no I/O.
#include "firmware_experiment.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "ilc/canopen/simulated_cell_boot.hpp"
#include "ilc/core/jacobian_prior.hpp"
#include "line_buffer.hpp"

namespace ilc::firmware {
namespace {

constexpr int kN = vs::kFeatures;  // 8 image coordinates: 4 cube corners
constexpr int kM = vs::kJoints;    // 6 joint velocities
using Line = LineBuffer<192>;

// Six drives and a camera (no world node), configured over SDO at bring-up
// (identity checked, heartbeat, timeouts, 0x6007, mode 9) as a cell file would:
// constant data, built by the compiler, copied once into the master.
constexpr canopen::MasterConfig kMasterConfig = [] {
  canopen::MasterConfig c = canopen::MasterConfig::cell(false);
  c.boot = canopen::simulated_cell_boot();
  return c;
}();

canopen::SlaveCellConfig cell_config() {
  canopen::SlaveCellConfig c;
  c.world_node = false;
  return c;
}

loop::ExecutorConfig executor_config() {
  loop::ExecutorConfig c;
  c.period = loop::milliseconds(20);
  c.start_delay = c.period;
  c.histogram_bin = loop::kNanosPerMilli;
  return c;
}

// An IlcController (the M4 images): its model is built here, at run time, from
// demonstration.hpp; its data starts with the Jacobian weights at their lower bounds,
// everything else at zero (paper section 5).
template <int K>
bool prepare(vs::IlcNn<float, K>& controller, int samples) {
  using Controller = vs::IlcNn<float, K>;
  using Row = typename Controller::Row;
  using StoredParams = typename Controller::Model::StoredParams;
  const typename Controller::Params params(experiment_params<StoredParams>(samples));  // exact, field by field
  if (!ok(controller.configure(params))) return false;
  return for_each_demonstration_sample(samples, kBoundMarginRatio, [&](int k, const DemonstrationSample& d) {
    Vec<float, kN> xd;
    for (int i = 0; i < kN; ++i) xd(i) = d.desired[static_cast<std::size_t>(i)];
    if (!ok(controller.set_desired(k, xd))) return false;
    Row lower = Row::constant(-std::numeric_limits<float>::infinity());
    Row upper = Row::constant(std::numeric_limits<float>::infinity());
    Row initial;
    const auto at = [](int l, int c) { return static_cast<std::size_t>(l * kM + c); };
    set_input_matrix(lower, [&](int l, int c) { return d.lower[at(l, c)]; });
    set_input_matrix(upper, [&](int l, int c) { return d.upper[at(l, c)]; });
    set_input_matrix(initial, [&](int l, int c) { return d.lower[at(l, c)]; });  // the paper's start (paper_element_prior)
    if (!ok(controller.set_row_bounds(k, lower, upper))) return false;
    return ok(controller.set_row_weights(k, initial));
  });
}

// An IlcTrainer (the M7 image): its model is complete and constant (built by the compiler
// from the same demonstration.hpp); only the data is initialised, to the same weights.
template <typename Model>
bool prepare(IlcTrainer<Model>& trainer, int samples) {
  const Model& model = trainer.model();
  if (!model.ready() || model.length() != samples) return false;
  if (!ok(trainer.reset())) return false;
  for (int k = 0; k < samples; ++k) {
    const float* lower = model.bounds().lower_stored(k);
    typename Model::Row initial;  // the paper's start: the lower bounds (paper_element_prior)
    set_input_matrix(initial, [&](int l, int c) { return lower[l * kM + c]; });
    if (!ok(trainer.set_row_weights(k, initial))) return false;
  }
  return true;
}

void emit(LineSink sink, Line& line) {
  line.append('\n');
  sink(line.c_str());
  line.clear();
}

}  // namespace

template <typename Controller>
void RecordingUpdate<Controller>::annotate(SampleError& e) const noexcept {
  e.sample = sample_;
  float sq = 0.0f;
  if (sample_ >= 0 && sample_ < c_.length()) {
    Vec<float, kN> x;
    for (int i = 0; i < kN; ++i) x(i) = static_cast<float>(image_.features[static_cast<std::size_t>(i)]);
    const Vec<float, kN> err = Vec<float, kN>(c_.desired().at(sample_)) - x;
    sq = err.squaredNorm();
  }
  e.error_sq = sq;
}

template <typename Profile>
ExperimentRig<Profile>::ExperimentRig(Controller& controller) noexcept
    : cell(medium, master_bus, cell_bus, plant, kMasterConfig, canopen::CellConfig{}, cell_config()),
      update(controller, cell.image()),
      mover(cell.image(), canopen::ReturnMoveConfig{}),
      sequencer(cell.hardware(), update, mover, cell.trigger(), executor_config()) {}

template <typename Profile>
int run_experiment(ExperimentController<Profile>& controller, ExperimentRig<Profile>& rig, LineSink sink) {
  using Controller = ExperimentController<Profile>;
  Line line;
  line.append("ilc-firmware profile=").append(Profile::kName);
  line.append(" n=").append_unsigned(Controller::kN).append(" m=").append_unsigned(Controller::kM);
  line.append(" L=").append_unsigned(Controller::kL).append(" K=").append_unsigned(Controller::kK);
  line.append(" trials=").append_unsigned(Profile::kTrials).append(" scalar=float");
  emit(sink, line);

  if (!prepare(controller, Profile::kSamples)) {
    line.append("result=fail reason=configure");
    emit(sink, line);
    return 1;
  }
  if (!rig.cell.hardware().bring_up()) {
    line.append("result=fail reason=bring-up fault=").append_unsigned(static_cast<unsigned>(rig.cell.master().fault().code));
    emit(sink, line);
    return 1;
  }

  float first_rms = 0.0f;
  float last_rms = 0.0f;
  int complete_at = 0;  // trial whose summary first reported the whole trajectory in Omega_D
  std::uint64_t return_cycles = 0;
  for (int trial = 0; trial < Profile::kTrials; ++trial) {
    // The trial, then, outside the loop, its records: their squared errors summed in cycle order.
    float sum_squares = 0.0f;
    const auto report = loop::run_trial_loop(
        rig.sequencer, trial, Profile::kSamples + 1, 2000, rig.ring,
        [&sum_squares](const loop::CycleRecord<SampleError>& r) noexcept { sum_squares += r.payload.error_sq; });
    const loop::TrialOutcome& o = report.outcome;
    return_cycles += o.move.cycles;
    const int tracked = static_cast<int>(report.records);
    const TrialSummary<float>& s = report.summary;
    const float rms = tracked > 0 ? std::sqrt(sum_squares / static_cast<float>(tracked)) : 0.0f;
    if (o.stage != loop::TrialStage::kDone || tracked == 0 || !is_finite(rms)) {
      line.append("result=fail reason=trial ").append_unsigned(static_cast<unsigned>(trial + 1));
      line.append(" stage=").append_unsigned(static_cast<unsigned>(o.stage));
      line.append(" exit=").append_unsigned(static_cast<unsigned>(o.run.exit));
      line.append(" fault=").append_unsigned(static_cast<unsigned>(rig.cell.master().fault().code));
      emit(sink, line);
      return 1;
    }
    if (trial == 0) first_rms = rms;
    last_rms = rms;
    if (complete_at == 0 && (s.events & kEventTrajectoryComplete) != 0) complete_at = trial + 1;
    line.append("trial=").append_unsigned(static_cast<unsigned>(trial + 1));
    line.append(" tracked=").append_unsigned(static_cast<unsigned>(s.samples_tracked));
    line.append(" segment_end=").append_unsigned(static_cast<unsigned>(s.segment_end_after));
    line.append(" events=").append_hex(s.events, 2);
    line.append(" rms=").append_float(rms);
    line.append(" max=").append_float(s.max_error_norm);
    emit(sink, line);
  }
  rig.cell.hardware().shut_down();

  // What ran underneath: the loop's cycles and the bus's, the same on every target.
  const auto& st = rig.sequencer.executor().statistics();
  line.append("loop cycles=").append_unsigned(static_cast<unsigned>(st.cycles));
  line.append(" overruns=").append_unsigned(st.overruns);
  line.append(" return_cycles=").append_unsigned(static_cast<unsigned>(return_cycles));
  line.append(" syncs=").append_unsigned(static_cast<unsigned>(rig.cell.master().counters().syncs_sent));
  line.append(" frames=").append_unsigned(static_cast<unsigned>(rig.master_bus.statistics().tx_frames +
                                                               rig.cell_bus.statistics().tx_frames));
  line.append(" faults=").append_unsigned(static_cast<unsigned>(rig.cell.master().counters().faults));
  emit(sink, line);

  line.append("table_bytes=").append_unsigned(Controller::Data::table_bytes());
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

template class RecordingUpdate<ExperimentController<SmallProfile>>;
template class RecordingUpdate<ExperimentController<PaperProfile>>;
template class RecordingUpdate<ExperimentController<M7PaperProfile>>;
template class ExperimentRig<SmallProfile>;
template class ExperimentRig<PaperProfile>;
template class ExperimentRig<M7PaperProfile>;
template int run_experiment<SmallProfile>(ExperimentController<SmallProfile>&, ExperimentRig<SmallProfile>&, LineSink);
template int run_experiment<PaperProfile>(ExperimentController<PaperProfile>&, ExperimentRig<PaperProfile>&, LineSink);
template int run_experiment<M7PaperProfile>(ExperimentController<M7PaperProfile>&, ExperimentRig<M7PaperProfile>&,
                                            LineSink);

}  // namespace ilc::firmware
