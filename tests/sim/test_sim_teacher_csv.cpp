// The teacher's motion as CSV (sim.demonstration = FILE): every malformed file
// is refused with the file, line and column named; what the writer writes
// reads back bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ilc/sim/teacher_csv.hpp"

using namespace ilc::sim;  // the simulator's own names, as its code uses them

namespace {

const std::string kHeader = kTeacherCsvHeader;

std::vector<Submovement> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_teacher_csv(in, "t.csv");
}

// Expects parsing `text` to fail with a message starting with `prefix` and containing `needle`.
void expect_error(const std::string& text, const std::string& prefix, const std::string& needle) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const TeacherCsvError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(prefix, 0), 0u) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
  }
}

TEST(TeacherCsv, ReadsRows) {
  const auto rows = parse(kHeader + "\n0,1.6,0.3,0.35,-0.2,0.3,-0.15,0.15\n 1 , 1.8,-0.65,-0.5,0.25,-0.8,0.2,-0.25\n\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].start, 0.0);
  EXPECT_EQ(rows[0].duration, 1.6);
  EXPECT_EQ(rows[0].displacement(1), 0.35);
  EXPECT_EQ(rows[1].start, 1.0);
  EXPECT_EQ(rows[1].displacement(5), -0.25);
  // Windows line ends, a byte-order mark and blank lines between rows are tolerated.
  const auto crlf = parse("\xEF\xBB\xBF" + kHeader + "\r\n0,1,0,0,0,0,0,0.1\r\n\r\n2,1,0,0,0,0,0,-0.1\r\n");
  ASSERT_EQ(crlf.size(), 2u);
  EXPECT_EQ(crlf[1].displacement(5), -0.1);
}

TEST(TeacherCsv, ErrorsNameTheLineAndTheColumn) {
  expect_error("", "t.csv:1: empty file", kHeader);
  expect_error("start_s,duration_s,d1,d2,d3,d4,d5\n0,1,0,0,0,0,0,0\n", "t.csv:1: the header must be exactly",
               "got 'start_s,duration_s,d1,d2,d3,d4,d5'");
  expect_error("Start_s,duration_s,d1,d2,d3,d4,d5,d6\n", "t.csv:1: the header", "got 'Start_s");
  expect_error(" " + kHeader + "\n", "t.csv:1: the header", "exactly");
  expect_error(kHeader + "\n", "t.csv: no sub-movement rows", "after the header");
  expect_error(kHeader + "\n\n  \n", "t.csv: no sub-movement rows", "after the header");
  expect_error(kHeader + "\n0,1,0,0,0,0,0,0\n0,1,0,abc,0,0,0,0\n", "t.csv:3: column 4 (d2): 'abc' is not a number", "");
  expect_error(kHeader + "\n0,1,0,0,0,0,0,0.1x\n", "t.csv:2: column 8 (d6): '0.1x' is not a number", "");
  expect_error(kHeader + "\n0,1,0,0,,0,0,0\n", "t.csv:2: column 5 (d3): empty cell", "");
  expect_error(kHeader + "\nnan,1,0,0,0,0,0,0\n", "t.csv:2: column 1 (start_s): 'nan' is not finite", "");
  expect_error(kHeader + "\n0,1,0,0,0,0,inf,0\n", "t.csv:2: column 7 (d5): 'inf' is not finite", "");
  expect_error(kHeader + "\n0,1,0,0,0,-INF,0,0\n", "t.csv:2: column 6 (d4): '-INF' is not finite", "");
  expect_error(kHeader + "\n0,1,1e999,0,0,0,0,0\n", "t.csv:2: column 3 (d1): '1e999' is not finite", "");
  expect_error(kHeader + "\n0,1,0,0,0,0,0\n", "t.csv:2: 7 cells, expected 8", kHeader);
  expect_error(kHeader + "\n0,1,0,0,0,0,0,0,0\n", "t.csv:2: 9 cells, expected 8", "");
  expect_error(kHeader + "\n0;1;0;0;0;0;0;0\n", "t.csv:2: 1 cells, expected 8", "");
  expect_error(kHeader + "\n0,0,0,0,0,0,0,0\n", "t.csv:2: column 2 (duration_s): the duration must be > 0", "got '0'");
  expect_error(kHeader + "\n0,1,0,0,0,0,0,0\n1,-0.5,0,0,0,0,0,0\n", "t.csv:3: column 2 (duration_s)", "got '-0.5'");
  std::string many = kHeader + "\n";
  for (std::size_t i = 0; i <= kMaxTeacherRows; ++i) many += "0,1,0,0,0,0,0,0\n";
  expect_error(many, "t.csv:" + std::to_string(kMaxTeacherRows + 2) + ": more than", "rows");
}

TEST(TeacherCsv, WrittenFilesReadBackBitForBit) {
  const DemonstrationSpec preset = demonstration_preset(DemonstrationPreset::kSweepAndLift);
  std::vector<Submovement> rows = preset.submovements;
  rows[2].displacement(3) = 0.1 + 0.2;  // a double with no short decimal form
  rows[1].start = 1.0 / 3.0;
  const std::string path = testing::TempDir() + "/teacher_roundtrip.csv";
  write_teacher_csv(path, rows);
  const std::vector<Submovement> back = read_teacher_csv(path);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].start, rows[i].start) << i;
    EXPECT_EQ(back[i].duration, rows[i].duration) << i;
    EXPECT_EQ(back[i].displacement, rows[i].displacement) << i;
  }
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, kHeader);
  EXPECT_EQ(format_teacher_csv(back), format_teacher_csv(rows));
  std::remove(path.c_str());
}

TEST(TeacherCsv, FileProblemsAreErrors) {
  try {
    read_teacher_csv(testing::TempDir() + "/no_such_teacher.csv");
    ADD_FAILURE() << "a missing file was read";
  } catch (const TeacherCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_teacher.csv: cannot open"), std::string::npos) << e.what();
  }
  // Writes that cannot complete are errors, and leave nothing behind.
  const std::string dir = testing::TempDir() + "/teacher_write_fails";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/occupied.csv");  // a directory where the file should go
  EXPECT_THROW(write_teacher_csv(dir + "/occupied.csv", {Submovement{}}), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/occupied.csv.tmp"));
  EXPECT_THROW(write_teacher_csv(dir + "/missing/teacher.csv", {Submovement{}}), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
