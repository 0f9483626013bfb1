// sim.transport = canopen over the bus: the in-process loopback cell (BusPlant
// and the simulated CANopen nodes, which call the same sim::World at each
// SYNC) gives the same trials as the direct plant with the dictionary's
// quantisation, bit for bit, so the one-period actuation delay is modelled
// once and both plants see it.
#include <gtest/gtest.h>

#include "experiment_runner.hpp"
#include "experiment_session.hpp"
#include "in_process_cell.hpp"
#include "quantizing_sim_plant.hpp"

namespace ie = ilc::experiment;

TEST(ExperimentScenarioOverTheBus, CanOpenTransportBusEqualsTheQuantisedDirectPlant) {
  ie::ExperimentConfig cfg;
  ASSERT_EQ(ie::load_config_file(cfg, ILC_SOURCE_DIR "/tools/experiment/improved.conf"), "");
  cfg.trials = 4;
  ASSERT_EQ(ie::apply_setting(cfg, "sim.transport", "canopen"), "");
  const ilc::sim::WorldConfig wc = ie::world_config_for(cfg);
  ASSERT_EQ(wc.transport, ilc::sim::Transport::kCanOpen);
  ilc::sim::World reference(wc);
  ie::ExperimentRunner runner(cfg, reference.demonstration(), reference.model());
  ilc::train::InProcessCell cell(wc);
  ASSERT_TRUE(cell.plant().start_network()) << cell.plant().last_error();
  ilc::sim::World direct_world(wc);
  ilc::test::QuantizingSimPlant direct(direct_world);
  // The same configuration with the ideal transport, to show the delay changes the trials.
  ie::ExperimentConfig ideal_cfg = cfg;
  ideal_cfg.transport = ilc::sim::Transport::kIdeal;
  ilc::sim::World ideal_world(ie::world_config_for(ideal_cfg));
  ilc::test::QuantizingSimPlant ideal(ideal_world);
  for (const char* method : {"ilc", "broyden"}) {
    SCOPED_TRACE(method);
    const ie::MethodRun bus = runner.run(method, cell.plant());
    const ie::MethodRun quantised = runner.run(method, direct);
    const ie::MethodRun undelayed = runner.run(method, ideal);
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
  const auto& c = cell.plant().counters();
  EXPECT_EQ(c.reply_timeouts, 0u);
  EXPECT_EQ(c.stale_replies, 0u);
  EXPECT_EQ(c.syncs_sent, c.cycles_complete);
  cell.plant().stop_network();
}
