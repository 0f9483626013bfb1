// sim.transport = canopen over the bus: the in-process loopback cell (the
// CANopen master and the simulated slaves, which call the same sim::World at
// each SYNC) gives the same trials as the direct plant with the dictionary's
// quantisation, bit for bit, so the one-period actuation delay is modelled
// once and both plants see it.
#include <gtest/gtest.h>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/experiment/experiment_session.hpp"
#include "ilc/sim/in_process_cell.hpp"

namespace ie = ilc::experiment;

TEST(ExperimentScenarioOverTheBus, CanOpenTransportBusEqualsTheQuantisedDirectPlant) {
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.trials = 4;
  ASSERT_EQ(ie::apply_setting(cfg, "sim.transport", "canopen"), "");
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ASSERT_EQ(wc.transport, ilc::sim::Transport::kCanOpen);
  ilc::sim::World reference(wc);
  ie::SimulatedRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::sim::InProcessCell cell(wc);
  ASSERT_TRUE(cell.bring_up());
  ilc::sim::World direct_world(wc);
  // The same configuration with the ideal transport, to show the delay changes the trials.
  ie::ExperimentConfig ideal_cfg = cfg;
  ideal_cfg.canopen_transport = false;
  ilc::sim::World ideal_world(ie::world_config_for(ideal_cfg));
  for (const char* method : {"ilc", "broyden"}) {
    SCOPED_TRACE(method);
    const ie::MethodRun bus = ie::run_in_process(runner, method, cell);
    const ie::MethodRun quantised = ie::run_direct(runner, method, direct_world, ilc::sim::Quantisation::kDictionary);
    const ie::MethodRun undelayed = ie::run_direct(runner, method, ideal_world, ilc::sim::Quantisation::kDictionary);
    ASSERT_EQ(bus.trials.size(), 4u);
    ASSERT_EQ(quantised.trials.size(), 4u);
    for (std::size_t i = 0; i < bus.trials.size(); ++i) {
      const ie::TrialResult& x = bus.trials[i];
      const ie::TrialResult& y = quantised.trials[i];
      EXPECT_FALSE(x.aborted) << x.abort_reason;
      ASSERT_EQ(x.samples.size(), y.samples.size()) << "trial " << i + 1;
      EXPECT_EQ(x.segment_end, y.segment_end);
      EXPECT_EQ(x.rms_mm, y.rms_mm) << "trial " << i + 1;  // bit-identical, not close
      EXPECT_EQ(x.max_feature_err, y.max_feature_err) << "trial " << i + 1;
      for (std::size_t k = 0; k < x.samples.size(); ++k) {
        ASSERT_EQ(x.samples[k].image_norm, y.samples[k].image_norm) << "trial " << i + 1 << " sample " << k;
        ASSERT_EQ(x.samples[k].cartesian, y.samples[k].cartesian) << "trial " << i + 1 << " sample " << k;
      }
    }
    EXPECT_NE(bus.trials[0].rms_mm, undelayed.trials[0].rms_mm);
  }
  const auto& c = cell.master().counters();
  EXPECT_EQ(cell.hardware().counters().reply_timeouts, 0u);
  EXPECT_EQ(c.stale_replies, 0u);
  EXPECT_EQ(c.syncs_sent, cell.hardware().counters().cycles_complete);
  cell.shut_down();
}
