// The cell file: the shipped one for ilc-sim gives exactly the boot steps its
// comments state (checks first, then writes, drive 1..6 then the camera), and
// every kind of mistake is refused naming its line.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "ilc/canopen/cell_file.hpp"
#include "ilc/canopen/simulated_cell_boot.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"

namespace co = ilc::canopen;
using co::BootStep;
using co::BootStepKind;

namespace {

const std::string kMinimal =
    "[drive 1]\n[drive 2]\n[drive 3]\n[drive 4]\n[drive 5]\n[drive 6]\n[camera]\n";

std::string error_of(const std::string& text) { return co::parse_cell_file(text, false).error; }

}  // namespace

TEST(CellFile, TheSimulatedCellsFileGivesItsDocumentedSteps) {
  const co::CellFile f = co::load_cell_file(ILC_SOURCE_DIR "/hal/cells/ilc-sim.cell", true);
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.master.slave_count, 8) << "six drives, the camera and the world node asked for";
  EXPECT_EQ(f.master.heartbeat_period, ilc::hal::milliseconds(50));
  EXPECT_EQ(f.master.slave_heartbeat_timeout, ilc::hal::milliseconds(150));
  EXPECT_EQ(f.master.ack_timeout, ilc::hal::milliseconds(200));
  EXPECT_EQ(f.master.layout, co::PdoLayout::kStandard);
  EXPECT_EQ(f.master.sync_window, ilc::hal::milliseconds(10));
  for (const ilc::hal::Cia402Units& u : f.master.units) EXPECT_EQ(u, ilc::hal::Cia402Units{}) << "the project's units";
  ASSERT_EQ(f.master.boot.count, 6U * 25U + 4U);
  const BootStep drive1[] = {
      {BootStepKind::kExpect, 1, 0x1000, 0, 4, 0x00020192}, {BootStepKind::kExpect, 1, 0x1018, 1, 4, 0},
      {BootStepKind::kExpect, 1, 0x1018, 2, 4, 1},          {BootStepKind::kWrite, 1, 0x1017, 0, 2, 50},
      {BootStepKind::kWrite, 1, 0x1016, 1, 4, 0x007F0096},  {BootStepKind::kWrite, 1, 0x1400, 5, 2, 60},
      {BootStepKind::kWrite, 1, 0x6007, 0, 2, 1},           {BootStepKind::kWrite, 1, 0x6060, 0, 1, 9},
      {BootStepKind::kWrite, 1, 0x60C2, 1, 1, 20},          {BootStepKind::kWrite, 1, 0x60C2, 2, 1, 0xFD},
      {BootStepKind::kWrite, 1, 0x1019, 0, 1, 240},         {BootStepKind::kWrite, 1, 0x1006, 0, 4, 20000},
      {BootStepKind::kWrite, 1, 0x1007, 0, 4, 10000},
  };
  for (std::size_t i = 0; i < 13; ++i) EXPECT_EQ(f.master.boot.steps[i], drive1[i]) << "step " << i;
  // Then the CiA 301 remapping to the standard layout: not valid, count 0, entries, count, valid.
  const BootStep remap1[] = {
      {BootStepKind::kWrite, 1, 0x1400, 1, 4, 0x80000201}, {BootStepKind::kWrite, 1, 0x1600, 0, 1, 0},
      {BootStepKind::kWrite, 1, 0x1600, 1, 4, 0x60400010}, {BootStepKind::kWrite, 1, 0x1600, 2, 4, 0x60FF0020},
      {BootStepKind::kWrite, 1, 0x1600, 0, 1, 2},          {BootStepKind::kWrite, 1, 0x1400, 1, 4, 0x201},
      {BootStepKind::kWrite, 1, 0x1800, 1, 4, 0x80000181}, {BootStepKind::kWrite, 1, 0x1A00, 0, 1, 0},
      {BootStepKind::kWrite, 1, 0x1A00, 1, 4, 0x60410010}, {BootStepKind::kWrite, 1, 0x1A00, 2, 4, 0x60640020},
      {BootStepKind::kWrite, 1, 0x1A00, 0, 1, 2},          {BootStepKind::kWrite, 1, 0x1800, 1, 4, 0x181},
  };
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(f.master.boot.steps[13 + i], remap1[i]) << "remap step " << i;
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(f.master.boot.steps[25 * j].node, j + 1);
  const BootStep camera[] = {{BootStepKind::kExpect, 0x10, 0x1000, 0, 4, 0},
                             {BootStepKind::kExpect, 0x10, 0x1018, 1, 4, 0},
                             {BootStepKind::kExpect, 0x10, 0x1018, 2, 4, 2},
                             {BootStepKind::kWrite, 0x10, 0x1017, 0, 2, 50}};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(f.master.boot.steps[150 + i], camera[i]) << "camera step " << i;
}

TEST(CellFile, ADrivesCountsPerRadGiveItsUnitsAndTheDefaultIsTheProjectsBitForBit) {
  const co::CellFile f = co::parse_cell_file(
      "[drive 1]\ncounts_per_rad = 1000000\n[drive 2]\ncounts_per_rad = 65189.86\n"
      "[drive 3]\ncounts_per_rad = 4096\nvelocity_counts_per_rad_s = 9.5492966\n[drive 4]\n"
      "velocity_counts_per_rad_s = 1e3\n[drive 5]\n[drive 6]\n[camera]\n",
      false);
  ASSERT_TRUE(f.ok()) << f.error;
  const auto& u = f.master.units;
  // 1e6 counts per rad are the project's 1e-6 rad exactly (the double, not nearly), so the
  // set-points and positions of such a drive are the project layout's to the bit.
  EXPECT_EQ(u[0], ilc::hal::Cia402Units{});
  EXPECT_EQ(u[0].position_resolution, ilc::hal::dict::kPositionResolution);
  EXPECT_EQ(u[0].velocity_max_raw, ilc::hal::dict::kTargetVelocityMaxRaw);
  EXPECT_EQ(u[1].position_resolution, 1.0 / 65189.86);
  EXPECT_EQ(u[1].velocity_resolution, 1.0 / 65189.86) << "velocity in the position's counts per second";
  EXPECT_EQ(u[1].velocity_max_raw, 2'086'076) << "32 rad/s";
  EXPECT_EQ(u[2].position_resolution, 1.0 / 4096);
  EXPECT_EQ(u[2].velocity_resolution, 1.0 / 9.5492966) << "rpm of the joint: 60 / (2 pi) per rad/s";
  EXPECT_EQ(u[2].velocity_max_raw, 306);
  EXPECT_EQ(u[3].position_resolution, ilc::hal::dict::kPositionResolution);
  EXPECT_EQ(u[3].velocity_resolution, 1e-3);
  EXPECT_EQ(u[4], ilc::hal::Cia402Units{});
  // A set-point in those units: 1 rad/s is 65190 counts/s of drive 2.
  const auto sp = ilc::hal::encode_cia402_setpoint(2, {0x000F, 1.0}, u[1]);
  ASSERT_TRUE(sp);
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger32, sp.value().data().subspan(2, 4)), 65190);
  EXPECT_EQ(ilc::hal::decode_cia402_feedback(ilc::hal::encode_cia402_feedback(2, {0x37, 0.5}, u[1]).value(), 2, u[1])
                .value()
                .position,
            32595 * (1.0 / 65189.86));
}

TEST(CellFile, TheFirmwaresConstantBootConfigurationIsTheSimulatedCellsFileInTheProjectLayout) {
  std::ifstream in(ILC_SOURCE_DIR "/hal/cells/ilc-sim.cell");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("layout = standard");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "layout = project");
  const co::CellFile f = co::parse_cell_file(text, false);
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.master.layout, co::PdoLayout::kProject);
  constexpr co::BootConfiguration kBoot = co::simulated_cell_boot();
  ASSERT_EQ(kBoot.count, f.master.boot.count);
  for (std::size_t i = 0; i < kBoot.count; ++i) EXPECT_EQ(kBoot.steps[i], f.master.boot.steps[i]) << "step " << i;
}

TEST(CellFile, ChecksComeBeforeWritesAndGenericStepsKeepTheirOrder) {
  const co::CellFile f = co::parse_cell_file(
      "[cell]\nlayout = project\n[drive 1]\nwrite = 0x2000:1 i8 -3\nheartbeat_ms = 20\nexpect = 0x6502:0 u32 0x100\n"
      "[drive 2]\n[drive 3]\n[drive 4]\n[drive 5]\n[drive 6]\n[camera]\nwrite = 0x1017:0 u16 0x64  ; comment\n",
      false);
  ASSERT_TRUE(f.ok()) << f.error;
  ASSERT_EQ(f.master.boot.count, 4U);
  EXPECT_EQ(f.master.boot.steps[0], (BootStep{BootStepKind::kExpect, 1, 0x6502, 0, 4, 0x100}));
  EXPECT_EQ(f.master.boot.steps[1], (BootStep{BootStepKind::kWrite, 1, 0x2000, 1, 1, 0xFD}));
  EXPECT_EQ(f.master.boot.steps[2], (BootStep{BootStepKind::kWrite, 1, 0x1017, 0, 2, 20}));
  EXPECT_EQ(f.master.boot.steps[3], (BootStep{BootStepKind::kWrite, 0x10, 0x1017, 0, 2, 100}));
  EXPECT_EQ(f.master.slave_count, 7) << "no world node";
  // A file with nothing to do: the nodes only, no SDO at all in the project layout.
  const co::CellFile empty = co::parse_cell_file("[cell]\nlayout = project\n" + kMinimal, false);
  ASSERT_TRUE(empty.ok()) << empty.error;
  EXPECT_EQ(empty.master.boot.count, 0U);
  // The default layout is the standard one: the two remappings of every drive.
  const co::CellFile standard = co::parse_cell_file(kMinimal, false);
  ASSERT_TRUE(standard.ok()) << standard.error;
  EXPECT_EQ(standard.master.layout, co::PdoLayout::kStandard);
  EXPECT_EQ(standard.master.boot.count, 6U * 12U);
}

TEST(CellFile, MistakesAreRefusedWithTheirLine) {
  EXPECT_EQ(error_of("[drive 7]\n"), "line 1: unknown section [drive 7] (expected [cell], [drive 1] .. [drive 6], [camera], [camera2])");
  EXPECT_EQ(error_of("heartbeat_ms = 5\n"), "line 1: heartbeat_ms before any section");
  EXPECT_EQ(error_of("[drive 1]\nheartbeat_ms = 5\nheartbeat_ms = 6\n"), "line 3: heartbeat_ms is given twice in this section");
  EXPECT_EQ(error_of("[drive 1]\n[drive 1]\n"), "line 2: [drive 1] is given twice");
  EXPECT_EQ(error_of("[drive 1]\nheartbeat_ms = fast\n"), "line 2: heartbeat_ms: 'fast' is not a whole number");
  EXPECT_EQ(error_of("[drive 1]\nheartbeat_ms = 70000\n"), "line 2: heartbeat_ms: 70000 is outside 0..65535");
  EXPECT_EQ(error_of("[drive 1]\nspeed = 3\n").substr(0, 37), "line 2: unknown key 'speed' in a driv");
  EXPECT_EQ(error_of("[camera]\nrpdo_timeout_ms = 3\n").substr(0, 45), "line 2: unknown key 'rpdo_timeout_ms' in [cam");
  EXPECT_EQ(error_of("[drive 1]\nmode = 3\n"), "line 2: mode: only csv (9, cyclic synchronous velocity) is what the master drives");
  EXPECT_EQ(error_of("[drive 1]\nabort_connection = stop\n"),
            "line 2: abort_connection: 'stop' (none, fault, disable-voltage, quick-stop)");
  EXPECT_EQ(error_of("[drive 1]\nwrite = 0x6060 i8 9\n"),
            "line 2: write: '0x6060' is not INDEX:SUB (index 0x0001..0xFFFF, sub-index 0..255)");
  EXPECT_EQ(error_of("[drive 1]\nwrite = 0x6060:0 f32 9\n"), "line 2: write: unknown type 'f32' (u8 i8 u16 i16 u32 i32)");
  EXPECT_EQ(error_of("[drive 1]\nwrite = 0x6060:0 i8 200\n"), "line 2: write: 200 is outside -128..127");
  EXPECT_EQ(error_of("[drive 1]\nwrite = 0x6060:0 i8\n"), "line 2: write expects 'INDEX:SUB TYPE VALUE', e.g. 0x6060:0 i8 9");
  EXPECT_EQ(error_of("[cell]\nlayout = dcf\n"),
            "line 2: layout: 'dcf' (standard: CiA 402 PDOs mapped at boot; project: the counter layout)");
  EXPECT_EQ(error_of("[cell]\n[cell]\n"), "line 2: [cell] is given twice");
  EXPECT_EQ(error_of("[drive 1\n"), "line 1: a section header ends with ']'");
  EXPECT_EQ(error_of("[drive 1]\njust words\n"), "line 2: expected KEY = VALUE or [section]");
  EXPECT_EQ(error_of("[drive 1]\nheartbeat_ms =\n"), "line 2: heartbeat_ms has no value");
  EXPECT_EQ(error_of("[drive 1]\ncounts_per_rad = -5\n"), "line 2: counts_per_rad: '-5' is not a positive number");
  EXPECT_EQ(error_of("[drive 1]\ncounts_per_rad = 1e6x\n"), "line 2: counts_per_rad: '1e6x' is not a positive number");
  EXPECT_EQ(error_of("[drive 1]\nsync_counter_overflow = 241\n"), "line 2: sync_counter_overflow: 241 is outside 0..240");
  EXPECT_EQ(error_of("[cell]\nsync_window_us = 2000000\n"), "line 2: sync_window_us: 2000000 is outside 0..1000000");
  EXPECT_EQ(error_of("[cell]\nlayout = project\n[drive 1]\ncounts_per_rad = 4096\n[drive 2]\n[drive 3]\n[drive 4]\n"
                     "[drive 5]\n[drive 6]\n[camera]\n"),
            "[drive 1]: counts_per_rad needs layout = standard (the project layout's units are fixed)");
  EXPECT_EQ(error_of("[drive 1]\n"), "[drive 2] is missing (a cell has six drives)");
  EXPECT_EQ(error_of("[drive 1]\n[drive 2]\n[drive 3]\n[drive 4]\n[drive 5]\n[drive 6]\n"), "[camera] is missing");
  std::string many = kMinimal;
  for (int i = 0; i < 193; ++i) many += "write = 0x2000:1 u8 1\n";
  EXPECT_EQ(error_of(many), "more than 192 SDO steps in all");
  EXPECT_NE(co::load_cell_file("/nonexistent/x.cell", false).error.find("cannot read /nonexistent/x.cell"),
            std::string::npos);
}

TEST(CellFile, ACamera2SectionMakesATwoCameraCellWithItsStepsAfterTheFirstCameras) {
  const co::CellFile f = co::load_cell_file(ILC_SOURCE_DIR "/hal/cells/ilc-sim-two-cameras.cell", true);
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.master.cameras, 2);
  ASSERT_EQ(f.master.slave_count, 9) << "six drives, both cameras and the world node";
  EXPECT_EQ(f.master.slaves[6], ilc::hal::dict::kCameraNode);
  EXPECT_EQ(f.master.slaves[7], ilc::hal::dict::kCamera2Node);
  EXPECT_EQ(f.master.slaves[8], ilc::hal::dict::kWorldNode);
  ASSERT_EQ(f.master.boot.count, 6U * 25U + 4U + 4U);
  const BootStep camera2[] = {{BootStepKind::kExpect, 0x12, 0x1000, 0, 4, 0},
                              {BootStepKind::kExpect, 0x12, 0x1018, 1, 4, 0},
                              {BootStepKind::kExpect, 0x12, 0x1018, 2, 4, 2},
                              {BootStepKind::kWrite, 0x12, 0x1017, 0, 2, 50}};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(f.master.boot.steps[154 + i], camera2[i]) << "camera 2 step " << i;
  // Without [camera2] the cell is the one-camera cell.
  const co::CellFile one = co::load_cell_file(ILC_SOURCE_DIR "/hal/cells/ilc-sim.cell", true);
  ASSERT_TRUE(one.ok()) << one.error;
  EXPECT_EQ(one.master.cameras, 1);
  ASSERT_EQ(one.master.slave_count, 8);
  EXPECT_EQ(one.master.slaves[7], ilc::hal::dict::kWorldNode) << "no 0x12";
}

TEST(CellFile, TheFirmwaresTwoCameraBootConfigurationIsTheTwoCameraFileInTheProjectLayout) {
  std::ifstream in(ILC_SOURCE_DIR "/hal/cells/ilc-sim-two-cameras.cell");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("layout = standard");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "layout = project");
  const co::CellFile f = co::parse_cell_file(text, false);
  ASSERT_TRUE(f.ok()) << f.error;
  constexpr co::BootConfiguration kBoot = co::simulated_cell_boot(2);
  ASSERT_EQ(kBoot.count, f.master.boot.count);
  for (std::size_t i = 0; i < kBoot.count; ++i) EXPECT_EQ(kBoot.steps[i], f.master.boot.steps[i]) << "step " << i;
  EXPECT_EQ(co::simulated_cell_boot(1).count, co::simulated_cell_boot().count);
}

TEST(CellFile, Camera2MistakesAreRefusedWithTheirLine) {
  EXPECT_EQ(error_of(kMinimal + "[camera2]\n[camera2]\n"), "line 9: [camera2] is given twice");
  EXPECT_EQ(error_of(kMinimal + "[camera2]\nmode = csv\n"),
            "line 9: unknown key 'mode' in [camera2] (device_type, vendor_id, product_code, revision, heartbeat_ms, "
            "write, expect)");
}
