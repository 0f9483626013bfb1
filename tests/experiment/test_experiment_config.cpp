// Configuration: every bad value is rejected with a clear message before
// anything runs, and a rejected setting leaves the configuration unchanged.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "ilc/experiment/experiment_config.hpp"

namespace ie = ilc::experiment;

TEST(ExperimentConfig, DefaultsAreThePapersValues) {
  ie::ExperimentConfig c;
  EXPECT_EQ(c.trials, 25);
  EXPECT_EQ(c.ilc.k2, 3.0);
  EXPECT_EQ(c.ilc.f, 10.0);
  EXPECT_EQ(c.ilc.f_j, 2.0);
  EXPECT_EQ(c.ilc.eps_m, 3e-4);
  EXPECT_EQ(c.ilc.eps_d, 3e-5);
  EXPECT_EQ(c.ilc.eps_f, 5e-7);
  EXPECT_EQ(c.broyden.s, 0.01);
  EXPECT_EQ(c.broyden.k, 13.0);
  EXPECT_TRUE(c.ilc.one_step_ahead);
  EXPECT_EQ(ie::validate(c), "");
}

TEST(ExperimentConfig, PaperConfFileEqualsTheDefaults) {
  ie::ExperimentConfig c, d;
  ASSERT_EQ(ie::load_config_file(c, ILC_SOURCE_DIR "/tools/experiment/paper.conf"), "");
  EXPECT_EQ(ie::describe(c), ie::describe(d));
}

TEST(ExperimentConfig, RejectsBadValuesWithTheReason) {
  ie::ExperimentConfig c;
  const std::string before = ie::describe(c);
  EXPECT_NE(ie::apply_setting(c, "trials", "0"), "");
  EXPECT_NE(ie::apply_setting(c, "trials", "ten"), "");
  EXPECT_NE(ie::apply_setting(c, "ilc.f", "nan"), "");
  EXPECT_NE(ie::apply_setting(c, "ilc.f", "-1"), "");
  EXPECT_NE(ie::apply_setting(c, "ilc.eps_m", "inf"), "");
  EXPECT_NE(ie::apply_setting(c, "ilc.one_step_ahead", "maybe"), "");
  EXPECT_NE(ie::apply_setting(c, "ilc.kernel", "constant"), "");  // removed: unused by every shipped configuration
  EXPECT_NE(ie::apply_setting(c, "methods", "ilc,pid"), "");
  EXPECT_NE(ie::apply_setting(c, "sim.latency_frames", "99"), "");
  const std::string e = ie::apply_setting(c, "ilc.nonsense", "1");
  EXPECT_NE(e.find("unknown key 'ilc.nonsense'"), std::string::npos) << e;
  EXPECT_EQ(ie::describe(c), before);
}

// The zero-phase low-passes (the trial filter in core, the demonstration's
// smoothing) need cutoff x period < 0.25: 12.5 Hz at 20 ms is refused here, not
// later by the controller's configure().
TEST(ExperimentConfig, LowpassCutoffsStopBelowAQuarterOfTheSampleRate) {
  ie::ExperimentConfig c;
  const std::string before = ie::describe(c);
  for (const char* key : {"ilc.trial_filter_hz", "demo.smoothing_hz"}) {
    const std::string e = ie::apply_setting(c, key, "12.5");
    EXPECT_NE(e.find("below 12.5 Hz"), std::string::npos) << key << ": " << e;
    EXPECT_EQ(ie::describe(c), before) << key;
  }
  EXPECT_EQ(ie::apply_setting(c, "ilc.trial_filter_hz", "12.4"), "");
  EXPECT_EQ(ie::apply_setting(c, "demo.smoothing_hz", "12.4"), "");
}

TEST(ExperimentConfig, CrossFieldValidation) {
  ie::ExperimentConfig c;
  ASSERT_EQ(ie::apply_setting(c, "ilc.eps_d", "1e-3"), "");  // larger than eps_m
  EXPECT_NE(ie::validate(c), "");
  c = ie::ExperimentConfig{};
  ASSERT_EQ(ie::apply_setting(c, "ilc.eps_f", "2e-5"), "");  // deadzone larger than Omega_D
  EXPECT_NE(ie::validate(c), "");
}

TEST(ExperimentConfig, FileErrorsNameTheLine) {
  const std::string path = testing::TempDir() + "/bad.conf";
  {
    std::ofstream f(path);
    f << "# comment\ntrials = 5\n\nilc.f = abc\n";
  }
  ie::ExperimentConfig c;
  const std::string e = ie::load_config_file(c, path);
  EXPECT_NE(e.find(":4:"), std::string::npos) << e;
  EXPECT_EQ(c.trials, 25);  // nothing applied from a bad file
  {
    std::ofstream f(path);
    f << "trials 5\n";
  }
  EXPECT_NE(ie::load_config_file(c, path).find(":1: expected 'key = value'"), std::string::npos);
  EXPECT_NE(ie::load_config_file(c, path + ".missing").find("cannot open"), std::string::npos);
}

// Regressions of an outside bad-input run.
TEST(ExperimentConfig, AConfigPathThatIsADirectoryIsAnError) {
  ie::ExperimentConfig c;
  const std::string e = ie::load_config_file(c, testing::TempDir());
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
}

TEST(ExperimentConfig, SubnormalAndOverflowingNumbersSayWhatTheyAre) {
  ie::ExperimentConfig c;
  const std::string before = ie::describe(c);
  const std::string under = ie::apply_setting(c, "ilc.eps_f", "1e-310");
  EXPECT_EQ(under.find("is not a number"), std::string::npos) << under;
  EXPECT_NE(under.find("below the smallest normal double"), std::string::npos) << under;
  EXPECT_NE(under.find("allowed: [1e-15, 1]"), std::string::npos) << under;
  const std::string over = ie::apply_setting(c, "ilc.f", "1e999");
  EXPECT_NE(over.find("overflows a double"), std::string::npos) << over;
  EXPECT_NE(ie::apply_setting(c, "ilc.solver_damping", "1e-320"), "");  // in [0, 1], but subnormal
  EXPECT_EQ(ie::describe(c), before);
}

TEST(ExperimentConfig, EmbeddedNulCharactersAreRejected) {
  ie::ExperimentConfig c;
  const std::string before = ie::describe(c);
  const std::string e = ie::apply_setting(c, "ilc.f", std::string("10\0garbage", 10));
  EXPECT_NE(e.find("NUL"), std::string::npos) << e;
  EXPECT_NE(ie::apply_setting(c, "out_dir", std::string("out\0/etc", 8)), "");
  EXPECT_NE(ie::apply_setting(c, std::string("trials\0x", 8), "3"), "");
  EXPECT_EQ(ie::describe(c), before);
  const std::string path = testing::TempDir() + "/nul.conf";
  {
    std::ofstream f(path, std::ios::binary);
    f << "trials = 3\n" << std::string("ilc.f = 10\0 # hidden\n", 21);
  }
  const std::string fe = ie::load_config_file(c, path);
  EXPECT_NE(fe.find(":2:"), std::string::npos) << fe;
  EXPECT_NE(fe.find("NUL"), std::string::npos) << fe;
  EXPECT_EQ(c.trials, 25);
}
