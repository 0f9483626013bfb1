// The teaching files (docs/teach.md): a recorded demonstration and a bounds
// file. Every malformed file stops the run before anything runs, with an
// error naming the file, the line and the column; the writers' text reads
// back to what was written (within the CSV's printed precision).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ilc/experiment/simulated/simulated_cells.hpp"
#include "ilc/experiment/simulated/simulated_run.hpp"
#include "ilc/experiment/bounds_file.hpp"
#include "ilc/experiment/demonstration_file.hpp"
#include "ilc/experiment/demonstration_recorder.hpp"
#include "ilc/experiment/output_directory.hpp"
#include "ilc/experiment/experiment_config.hpp"
#include "ilc/experiment/experiment_options.hpp"
#include "ilc/experiment/numeric_csv.hpp"
#include "ilc/experiment/training_inputs.hpp"
#include "ilc/sim/world.hpp"

namespace ie = ilc::experiment;
namespace fs = std::filesystem;

namespace {

const ie::TeachGeometry& geometry() {
  static const ie::TeachGeometry g = ie::builtin_teach_geometry();
  return g;
}
const ilc::sim::World& world() {
  static const ilc::sim::World w{ilc::sim::WorldConfig{}};
  return w;
}

// The simulator's demonstration as a file's text, and as lines to edit.
std::string good_demo() {
  static const std::string t = [] {
    std::vector<ilc::sim::FeatureVector> x;
    for (std::size_t k = 0; k < world().demonstration().samples(); ++k) x.push_back(world().demonstration().x_d(k));
    return ie::demonstration_file_text(x, geometry().tau, geometry().sensor);
  }();
  return t;
}
std::string good_bounds() {
  static const std::string t = ie::bounds_file_text(ie::simulator_bounds_table(world().demonstration()), geometry().sensor.pixel_pitch);
  return t;
}
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> l;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t nl = text.find('\n', from);
    l.push_back(text.substr(from, nl - from));
    from = nl + 1;
  }
  return l;
}
std::string joined(const std::vector<std::string>& l) {
  std::string t;
  for (const auto& s : l) t += s + "\n";
  return t;
}
// Replaces cell `column` (1-based) of line `line` (1-based).
std::string with_cell(const std::string& text, std::size_t line, std::size_t column, const std::string& cell) {
  auto l = lines_of(text);
  std::string& s = l.at(line - 1);
  std::size_t b = 0;
  for (std::size_t c = 1; c < column; ++c) b = s.find(',', b) + 1;
  const std::size_t e = s.find(',', b);
  s.replace(b, e == std::string::npos ? std::string::npos : e - b, cell);
  return joined(l);
}

// The error of parsing `text` as a demonstration (or bounds) file: its
// message must name the file, and line:column when given.
std::string demo_error(const std::string& text, std::size_t line, std::size_t column) {
  try {
    (void)ie::parse_demonstration_file(text, "demo.csv", geometry());
  } catch (const ie::InputFileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    const std::string where = "demo.csv" + (line ? ":" + std::to_string(line) : std::string()) +
                              (column ? ":" + std::to_string(column) : std::string());
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}
std::string bounds_error(const std::string& text, std::size_t line, std::size_t column) {
  try {
    (void)ie::parse_bounds_file(text, "bounds.csv", geometry());
  } catch (const ie::InputFileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bounds.csv", 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

class TeachFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ilc_teach_files_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

}  // namespace

TEST(DemonstrationFile, ReadsBackWhatWasWrittenInPixelsOfTheSimulatedCamera) {
  const ie::RecordedDemonstration d = ie::parse_demonstration_file(good_demo(), "demo.csv", geometry());
  ASSERT_EQ(d.features.size(), world().demonstration().samples());
  double worst = 0;
  for (std::size_t k = 0; k < d.features.size(); ++k) {
    worst = std::max(worst, (d.features[k] - world().demonstration().x_d(k)).cwiseAbs().maxCoeff());
    EXPECT_NEAR(d.time[k], static_cast<double>(k) * geometry().tau, 1e-9);
  }
  EXPECT_LE(worst, 0.5e-6 * geometry().sensor.pixel_pitch + 1e-15);  // 6 decimals of a pixel
  // The conversion: px = width/2 + u / pitch (principal point at the sensor centre, 10 um pixels).
  const auto first = lines_of(good_demo())[1];
  const double u1_px = std::stod(first.substr(first.find(',') + 1));
  EXPECT_NEAR(u1_px, 320.0 + world().demonstration().x_d(0)(0) / 10e-6, 1e-6);
}

TEST(DemonstrationFile, WrongHeader) {
  auto l = lines_of(good_demo());
  l[0] = "t_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4";
  EXPECT_NE(demo_error(joined(l), 1, 9).find("header must be exactly"), std::string::npos);
  l[0] = "t,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px,v4_px";
  EXPECT_NE(demo_error(joined(l), 1, 1).find("(t_s)"), std::string::npos);
  l[0] = "t_s,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px,u4_px";  // a column missing
  EXPECT_NE(demo_error(joined(l), 1, 9).find("missing"), std::string::npos);
  l[0] = std::string(ie::kDemonstrationFileHeader) + ",extra";
  EXPECT_NE(demo_error(joined(l), 1, 10).find("10 columns, expected 9"), std::string::npos);
}

TEST(DemonstrationFile, NonNumericCell) {
  EXPECT_NE(demo_error(with_cell(good_demo(), 5, 3, "abc"), 5, 3).find("'abc' is not a number"), std::string::npos);
  EXPECT_NE(demo_error(with_cell(good_demo(), 5, 3, "12.5px"), 5, 3).find("not a number"), std::string::npos);
  EXPECT_NE(demo_error(with_cell(good_demo(), 7, 2, "0x1p8"), 7, 2).find("not a number"), std::string::npos);
  EXPECT_NE(demo_error(with_cell(good_demo(), 7, 2, " "), 7, 2).find("empty cell"), std::string::npos);
}

TEST(DemonstrationFile, NanAndInfinity) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-Infinity", "1e999"}) {
    const std::string e = demo_error(with_cell(good_demo(), 10, 4, bad), 10, 4);
    EXPECT_TRUE(e.find("not finite") != std::string::npos || e.find("overflows") != std::string::npos) << e;
    EXPECT_NE(e.find("(u2_px)"), std::string::npos) << e;
  }
}

TEST(DemonstrationFile, TooFewRows) {
  auto l = lines_of(good_demo());
  const std::vector<std::string> two(l.begin(), l.begin() + 3);
  EXPECT_NE(demo_error(joined(two), 3, 0).find("exactly 251"), std::string::npos);
  const std::vector<std::string> one(l.begin(), l.begin() + 2);
  EXPECT_NE(demo_error(joined(one), 2, 0).find("at least 2"), std::string::npos);
  const std::vector<std::string> header_only(l.begin(), l.begin() + 1);
  EXPECT_NE(demo_error(joined(header_only), 1, 0).find("at least 2"), std::string::npos);
  l.pop_back();  // 250 rows
  EXPECT_NE(demo_error(joined(l), 251, 0).find("250 sample rows"), std::string::npos);
}

TEST(DemonstrationFile, NonUniformTimeStep) {
  // Row 41 (line 42) 2 us late: outside the 1 us tolerance; 0.5 us is inside.
  EXPECT_NE(demo_error(with_cell(good_demo(), 42, 1, "0.800002"), 42, 1).find("sample period 0.02"), std::string::npos);
  EXPECT_NO_THROW((void)ie::parse_demonstration_file(with_cell(good_demo(), 42, 1, "0.8000005"), "d", geometry()));
  EXPECT_NE(demo_error(with_cell(good_demo(), 3, 1, "0"), 3, 1).find("advances by 0 s"), std::string::npos);
}

TEST(DemonstrationFile, PointOffTheSensor) {
  EXPECT_NE(demo_error(with_cell(good_demo(), 20, 6, "640.5"), 20, 6).find("off the sensor (0 .. 640 px)"),
            std::string::npos);
  EXPECT_NE(demo_error(with_cell(good_demo(), 20, 9, "-0.1"), 20, 9).find("(v4_px)"), std::string::npos);
  EXPECT_NE(demo_error(with_cell(good_demo(), 20, 3, "480.01"), 20, 3).find("0 .. 480 px"), std::string::npos);
  EXPECT_NO_THROW((void)ie::parse_demonstration_file(with_cell(good_demo(), 20, 6, "640"), "d", geometry()));
}

TEST(DemonstrationFile, ExtraAndMissingColumnsAndNul) {
  auto l = lines_of(good_demo());
  l[8] += ",1.0";
  EXPECT_NE(demo_error(joined(l), 9, 10).find("10 cells, expected 9"), std::string::npos);
  l = lines_of(good_demo());
  l[8] = l[8].substr(0, l[8].rfind(','));
  EXPECT_NE(demo_error(joined(l), 9, 8).find("8 cells, expected 9"), std::string::npos);
  std::string nul = good_demo();
  nul.insert(nul.find('\n') + 3, 1, '\0');  // inside line 2's first cell
  EXPECT_NE(demo_error(nul, 2, 1).find("NUL"), std::string::npos);
  EXPECT_NE(demo_error("", 0, 0).find("empty file"), std::string::npos);
  EXPECT_NE(demo_error("\n\r\n", 0, 0).find("empty file"), std::string::npos);
}

TEST(DemonstrationFile, CrLfAndBomAndBlankLinesAreAccepted) {
  std::string crlf;
  for (const auto& l : lines_of(good_demo())) crlf += l + "\r\n\n";
  const auto d = ie::parse_demonstration_file("\xEF\xBB\xBF" + crlf, "d", geometry());
  EXPECT_EQ(d.features.size(), 251u);
}

TEST_F(TeachFiles, MissingFileDirectoryAndEmptyFile) {
  auto msg = [](const std::string& path) {
    try {
      (void)ie::read_demonstration_file(path, geometry());
    } catch (const ie::InputFileError& e) {
      EXPECT_EQ(e.line(), 0u);
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << path << " accepted";
    return std::string();
  };
  EXPECT_NE(msg((dir_ / "none.csv").string()).find("cannot open"), std::string::npos);
  EXPECT_NE(msg(dir_.string()).find("is a directory"), std::string::npos);
  EXPECT_NE(msg(write("empty.csv", "")).find("empty file"), std::string::npos);
  EXPECT_NE(msg("/dev/null").find("not a regular file"), std::string::npos);
  EXPECT_EQ(ie::read_demonstration_file(write("good.csv", good_demo()), geometry()).features.size(), 251u);
}

TEST(BoundsFile, ReadsBackTheSimulatorsBounds) {
  const ie::JacobianBoundsTable t = ie::parse_bounds_file(good_bounds(), "b.csv", geometry());
  ASSERT_EQ(t.lower.size(), 251u);
  double worst = 0;
  for (std::size_t k = 0; k < t.lower.size(); ++k) {
    const auto& lo = world().demonstration().jacobian_min(k);
    const auto& hi = world().demonstration().jacobian_max(k);
    worst = std::max(worst, ((t.lower[k] - lo).cwiseAbs().maxCoeff()) / lo.cwiseAbs().maxCoeff());
    worst = std::max(worst, ((t.upper[k] - hi).cwiseAbs().maxCoeff()) / hi.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-15);
  // Column order: the bound pattern's, feature-major: lo_u1_q1, lo_u1_q2, ..., lo_v4_q6, hi_u1_q1, ...
  const auto& c = ie::bounds_file_columns();
  ASSERT_EQ(c.size(), 97u);
  EXPECT_EQ(c[1], "lo_u1_q1");
  EXPECT_EQ(c[2], "lo_u1_q2");
  EXPECT_EQ(c[7], "lo_v1_q1");
  EXPECT_EQ(c[48], "lo_v4_q6");
  EXPECT_EQ(c[49], "hi_u1_q1");
}

// A probe's file (version 2): the bounds and the estimate between them.
std::string good_bounds_with_estimate() {
  static const std::string t = [] {
    ie::JacobianBoundsTable table;
    const auto& d = world().demonstration();
    for (std::size_t k = 0; k < d.samples(); ++k) {
      table.lower.push_back(d.jacobian_min(k));
      table.upper.push_back(d.jacobian_max(k));
      table.estimate.push_back(0.25 * d.jacobian_min(k) + 0.75 * d.jacobian_max(k));
    }
    return ie::bounds_file_text(table, geometry().sensor.pixel_pitch);
  }();
  return t;
}

TEST(BoundsFile, VersionTwoCarriesTheEstimateAndReadsBackExactly) {
  const ie::JacobianBoundsTable t = ie::parse_bounds_file(good_bounds_with_estimate(), "p.csv", geometry());
  ASSERT_EQ(t.estimate.size(), 251u);
  const auto& d = world().demonstration();
  double worst = 0;
  for (std::size_t k = 0; k < t.estimate.size(); ++k) {
    const ilc::sim::ImageJacobian e = 0.25 * d.jacobian_min(k) + 0.75 * d.jacobian_max(k);
    worst = std::max(worst, (t.estimate[k] - e).cwiseAbs().maxCoeff() / e.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-15);
  const auto& c = ie::bounds_file_columns_with_estimate();
  ASSERT_EQ(c.size(), 145u);
  EXPECT_EQ(c[97], "est_u1_q1");
  EXPECT_EQ(c[144], "est_v4_q6");
  // Written again, the same text; version 1 has no estimate.
  EXPECT_EQ(ie::bounds_file_text(t, geometry().sensor.pixel_pitch), good_bounds_with_estimate());
  EXPECT_TRUE(ie::parse_bounds_file(good_bounds(), "b.csv", geometry()).estimate.empty());
}

TEST(BoundsFile, AnEstimateOutsideItsBoundsOrMalformedIsRefusedNamingTheColumn) {
  // est_u1_q1 is column 98: above its upper bound hi_u1_q1
  EXPECT_NE(bounds_error(with_cell(good_bounds_with_estimate(), 5, 98, "1e12"), 5, 98)
                .find("(est_u1_q1): the estimate lies outside its bounds lo_u1_q1 .. hi_u1_q1"),
            std::string::npos);
  EXPECT_NE(bounds_error(with_cell(good_bounds_with_estimate(), 5, 145, "nan"), 5, 145).find("not finite"),
            std::string::npos);
  auto l = lines_of(good_bounds_with_estimate());
  l[3] += ",1";
  EXPECT_NE(bounds_error(joined(l), 4, 146).find("146 cells, expected 145"), std::string::npos);
  // a version-2 header with a misspelt estimate column
  auto h = lines_of(good_bounds_with_estimate());
  h[0].replace(h[0].find("est_v4_q6"), 9, "est_v4_q7");
  EXPECT_NE(bounds_error(joined(h), 1, 145).find("(est_v4_q6)"), std::string::npos);
}

// The controllers start from the estimate of a version-2 file, not from the lower bound.
TEST(BoundsFile, TheTrainingDemonstrationStartsFromTheEstimate) {
  ie::ExperimentConfig cfg;
  cfg.bounds_table = std::make_shared<const ie::JacobianBoundsTable>(
      ie::parse_bounds_file(good_bounds_with_estimate(), "p.csv", geometry()));
  cfg.bounds_file = "p.csv";
  const ilc::sim::Demonstration d = ie::training_demonstration(cfg, world().demonstration());
  ASSERT_TRUE(d.has_jacobian_prior());
  EXPECT_EQ(d.jacobian_start(7), cfg.bounds_table->estimate[7]);
  EXPECT_NE(ie::training_inputs_text(cfg).find("with a measured Jacobian (the controllers start from it)"),
            std::string::npos);
  cfg.bounds_table = std::make_shared<const ie::JacobianBoundsTable>(ie::parse_bounds_file(good_bounds(), "b.csv", geometry()));
  const ilc::sim::Demonstration v1 = ie::training_demonstration(cfg, world().demonstration());
  EXPECT_FALSE(v1.has_jacobian_prior());
  EXPECT_EQ(v1.jacobian_start(7), v1.jacobian_min(7));
}

TEST(BoundsFile, EveryMalformedFileNamesLineAndColumn) {
  auto l = lines_of(good_bounds());
  // wrong header
  auto h = l;
  h[0].replace(h[0].find("hi_u1_q1"), 8, "hi_u1_q9");
  EXPECT_NE(bounds_error(joined(h), 1, 50).find("(hi_u1_q1)"), std::string::npos);
  // non-numeric, NaN, Inf
  EXPECT_NE(bounds_error(with_cell(good_bounds(), 4, 7, "x"), 4, 7).find("not a number"), std::string::npos);
  EXPECT_NE(bounds_error(with_cell(good_bounds(), 4, 7, "nan"), 4, 7).find("not finite"), std::string::npos);
  EXPECT_NE(bounds_error(with_cell(good_bounds(), 4, 97, "-inf"), 4, 97).find("(hi_v4_q6)"), std::string::npos);
  // lower above upper
  EXPECT_NE(bounds_error(with_cell(good_bounds(), 6, 2, "1e12"), 6, 50).find("below the lower bound lo_u1_q1"),
            std::string::npos);
  // k out of order
  EXPECT_NE(bounds_error(with_cell(good_bounds(), 6, 1, "7"), 6, 1).find("expected sample 4"), std::string::npos);
  // too few rows, extra / missing columns, empty
  const std::vector<std::string> few(l.begin(), l.begin() + 10);
  EXPECT_NE(bounds_error(joined(few), 10, 0).find("9 sample rows"), std::string::npos);
  auto extra = l;
  extra[3] += ",0";
  EXPECT_NE(bounds_error(joined(extra), 4, 98).find("98 cells, expected 97"), std::string::npos);
  auto missing = l;
  missing[3] = missing[3].substr(0, missing[3].rfind(','));
  EXPECT_NE(bounds_error(joined(missing), 4, 96).find("96 cells"), std::string::npos);
  EXPECT_NE(bounds_error("", 0, 0).find("empty file"), std::string::npos);
  std::string nul = good_bounds();
  nul[nul.find('\n') + 1] = '\0';  // line 2, column 1
  EXPECT_NE(bounds_error(nul, 2, 1).find("NUL"), std::string::npos);
}

// The settings read and check the files when they are set: a bad file stops
// the configuration (before anything runs) with the key, the file, line and column.
TEST_F(TeachFiles, SettingsReadTheFilesAndRefuseBadOnes) {
  ie::ExperimentConfig cfg;
  const std::string bad = write("bad.csv", with_cell(good_demo(), 30, 4, "oops"));
  const std::string e = ie::apply_setting(cfg, "demo.features", bad);
  EXPECT_EQ(e.rfind("demo.features: " + bad + ":30:4 (u2_px): 'oops' is not a number", 0), 0u) << e;
  EXPECT_FALSE(cfg.recorded_demonstration);
  EXPECT_EQ(ie::apply_setting(cfg, "demo.features", dir_.string()).find("is a directory") != std::string::npos, true);
  EXPECT_NE(ie::apply_setting(cfg, "demo.features", std::string("a\0b", 3)).find("NUL"), std::string::npos);
  const std::string bad_bounds = write("bad_bounds.csv", with_cell(good_bounds(), 3, 60, "inf"));
  const std::string eb = ie::apply_setting(cfg, "bounds.file", bad_bounds);
  EXPECT_EQ(eb.rfind("bounds.file: " + bad_bounds + ":3:60 (hi_v1_q5)", 0), 0u) << eb;

  const std::string demo = write("demo.csv", good_demo());
  const std::string bounds = write("bounds.csv", good_bounds());
  EXPECT_EQ(ie::apply_setting(cfg, "demo.features", demo), "");
  EXPECT_EQ(ie::apply_setting(cfg, "bounds.file", bounds), "");
  ASSERT_TRUE(cfg.recorded_demonstration);
  ASSERT_TRUE(cfg.bounds_table);
  EXPECT_NE(ie::describe(cfg).find("demo.features = " + demo), std::string::npos);
  EXPECT_NE(ie::describe(cfg).find("bounds.file = " + bounds), std::string::npos);
  const std::string said = ie::training_inputs_text(cfg);
  EXPECT_NE(said.find("recorded demonstration " + demo), std::string::npos) << said;
  EXPECT_NE(said.find("bounds file " + bounds), std::string::npos) << said;
  EXPECT_NE(ie::training_inputs_text(ie::ExperimentConfig{}).find("the simulator's truth"), std::string::npos);
  const ilc::sim::Demonstration d = ie::training_demonstration(cfg, world().demonstration());
  EXPECT_TRUE(d.has_given_bounds());
  EXPECT_LE((d.x_d(100) - world().demonstration().x_d(100)).cwiseAbs().maxCoeff(), 1e-11);
  // Empty values return to the simulator's own.
  EXPECT_EQ(ie::apply_setting(cfg, "demo.features", ""), "");
  EXPECT_EQ(ie::apply_setting(cfg, "bounds.file", ""), "");
  EXPECT_FALSE(cfg.recorded_demonstration);
  EXPECT_FALSE(ie::training_demonstration(cfg, world().demonstration()).has_given_bounds());
}

TEST(TeachFiles_Help, BothKeysAreListed) {
  const std::string d = ie::describe(ie::ExperimentConfig{});
  EXPECT_NE(d.find("  demo.features = "), std::string::npos);
  EXPECT_NE(d.find("  bounds.file = "), std::string::npos);
  EXPECT_NE(std::string(ie::ExperimentOptions::help()).find("--demo FILE"), std::string::npos);
}

// The recorder writes only what reads back: a recording with a point off the
// sensor is refused before anything is written, and a failed write keeps the old file.
TEST_F(TeachFiles, RecordingsAreCheckedAndWrittenAtomically) {
  std::vector<ilc::sim::FeatureVector> x;
  for (std::size_t k = 0; k < 251; ++k) x.push_back(world().demonstration().x_d(k));
  const std::string path = (dir_ / "rec.csv").string();
  ie::write_demonstration_file(path, x, geometry().tau, geometry().sensor);
  EXPECT_EQ(ie::read_demonstration_file(path, geometry()).features.size(), 251u);
  const std::string before = [&] {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  x[17](4) = 4e-3;  // u3 at 720 px
  try {
    ie::write_demonstration_file(path, x, geometry().tau, geometry().sensor);
    ADD_FAILURE() << "an off-sensor recording was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":19:6 (u3_px): 720 px is off the sensor"), std::string::npos) << e.what();
  }
  std::ifstream in(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
  x[17](4) = world().demonstration().x_d(17)(4);
  EXPECT_THROW(ie::write_demonstration_file((dir_ / "no_such_dir" / "r.csv").string(), x, geometry().tau,
                                            geometry().sensor),
               ie::OutputError);
}
