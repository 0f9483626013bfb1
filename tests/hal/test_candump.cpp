// candump log writer and reader: exact can-utils text, round trips, malformed
// lines, and cross-checks against can-utils' own parsers where installed.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/deterministic_rng.hpp"

using namespace ilc::hal;

namespace {

const Nanos kStamp = Nanos(1436509052249713000);

std::string line_for(const CanFrame& f, Nanos t = kStamp, std::string_view iface = "vcan0") {
  std::array<char, kMaxCandumpLineLength> buf{};
  const std::size_t n = format_candump_line(buf, t, iface, f);
  return std::string(buf.data(), n);
}

template <std::size_t N>
CanFrame classic(std::uint32_t id, const std::array<std::uint8_t, N>& d, IdFormat fmt = IdFormat::Standard) {
  return CanFrame::classic(id, d, fmt).value();
}

// Random but seeded frames of every kind.
std::vector<CanFrame> random_frames(std::uint64_t seed, std::size_t count) {
  DeterministicRng rng(seed);
  std::vector<CanFrame> out;
  constexpr std::array<std::size_t, 16> fd_lengths{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::size_t i = 0; i < count; ++i) {
    std::array<std::uint8_t, 64> data{};
    for (auto& b : data) b = static_cast<std::uint8_t>(rng.next());
    const bool ext = rng.below(3) == 0;
    const std::uint32_t id = ext ? rng.below(kMaxExtendedId + 1) : rng.below(kMaxStandardId + 1);
    const IdFormat fmt = ext ? IdFormat::Extended : IdFormat::Standard;
    switch (rng.below(4)) {
      case 0: out.push_back(CanFrame::classic(id, std::span(data.data(), rng.below(9)), fmt).value()); break;
      case 1: out.push_back(CanFrame::remote(id, static_cast<std::uint8_t>(rng.below(9)), fmt).value()); break;
      case 2:
        out.push_back(CanFrame::fd(id, std::span(data.data(), fd_lengths[rng.below(16)]), fmt,
                                   FdFlags{rng.below(2) == 1, rng.below(2) == 1})
                          .value());
        break;
      default: out.push_back(CanFrame::error(rng.below(0x400), std::span(data.data(), 8)).value()); break;
    }
  }
  return out;
}

std::string temp_path(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/ilc_hal_" + std::to_string(::getpid()) + "_" + name;
}

std::string run(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  ::pclose(p);
  return out;
}

}  // namespace

TEST(CandumpFormat, ExactCanUtilsText) {
  EXPECT_EQ(line_for(classic<4>(0x123, {0xDE, 0xAD, 0xBE, 0xEF})), "(1436509052.249713) vcan0 123#DEADBEEF\n");
  EXPECT_EQ(line_for(classic<1>(0x1234ABCD, {0x11}, IdFormat::Extended)), "(1436509052.249713) vcan0 1234ABCD#11\n");
  EXPECT_EQ(line_for(classic<1>(0xAB, {0x11}, IdFormat::Extended)), "(1436509052.249713) vcan0 000000AB#11\n");
  EXPECT_EQ(line_for(CanFrame::classic(0x1, {}).value()), "(1436509052.249713) vcan0 001#\n");
  EXPECT_EQ(line_for(CanFrame::remote(0x123, 0).value()), "(1436509052.249713) vcan0 123#R\n");
  EXPECT_EQ(line_for(CanFrame::remote(0x123, 4).value()), "(1436509052.249713) vcan0 123#R4\n");
  EXPECT_EQ(line_for(CanFrame::remote(0x12345, 8, IdFormat::Extended).value()),
            "(1436509052.249713) vcan0 00012345#R8\n");
  const std::array<std::uint8_t, 4> d{0xDE, 0xAD, 0xBE, 0xEF};
  EXPECT_EQ(line_for(CanFrame::fd(0x123, d, IdFormat::Standard, FdFlags{true, false}).value()),
            "(1436509052.249713) vcan0 123##1DEADBEEF\n");
  EXPECT_EQ(line_for(CanFrame::fd(0x123, d, IdFormat::Standard, FdFlags{true, true}).value()),
            "(1436509052.249713) vcan0 123##3DEADBEEF\n");
  EXPECT_EQ(line_for(CanFrame::fd(0x123, {}).value()), "(1436509052.249713) vcan0 123##0\n");
  const std::array<std::uint8_t, 8> e{0, 4, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(line_for(CanFrame::error(0x4, e).value()), "(1436509052.249713) vcan0 20000004#0004000000000000\n");
  // Seconds padded to 10 digits, microseconds truncated (candump prints tv_usec).
  EXPECT_EQ(line_for(CanFrame::classic(0x7FF, {}).value(), Nanos(1000002999), "can0"),
            "(0000000001.000002) can0 7FF#\n");
  std::array<char, kMaxCandumpLineLength> buf{};
  EXPECT_EQ(format_candump_frame(buf, classic<2>(0x80, {0x01, 0xFF})), 8U);
  EXPECT_STREQ(buf.data(), "080#01FF");
}

TEST(CandumpFormat, RefusesWhatCannotBeWritten) {
  const CanFrame f = CanFrame::classic(0x1, {}).value();
  std::array<char, 10> tiny{};
  EXPECT_EQ(format_candump_line(tiny, kStamp, "vcan0", f), 0U);
  std::array<char, kMaxCandumpLineLength> buf{};
  EXPECT_EQ(format_candump_line(buf, kStamp, "", f), 0U);
  EXPECT_EQ(format_candump_line(buf, kStamp, "a_very_long_ifname", f), 0U);
  EXPECT_EQ(format_candump_line(buf, kStamp, "vc an0", f), 0U);
  EXPECT_EQ(format_candump_line(buf, Nanos(-1), "vcan0", f), 0U);
  CandumpWriter bad_name(stdout, "a_very_long_ifname");
  EXPECT_FALSE(bad_name.write(kStamp, f));
  EXPECT_EQ(bad_name.lines_written(), 0U);
  // The longest possible line fits the advertised maximum.
  std::array<std::uint8_t, 64> big{};
  const CanFrame longest = CanFrame::fd(0x1FFFFFFF, big, IdFormat::Extended).value();
  EXPECT_GT(format_candump_line(buf, Nanos(INT64_MAX), "abcdefghijklmno", longest), 0U);
}

// The file only ever grows by whole records: a process killed at any moment
// (the --log of ilc-demo/ilc-train used to end mid-record on SIGTERM, stdio
// flushing its buffer wherever it filled) leaves a log the reader accepts.
TEST(CandumpLog, WriterHandsTheFileWholeRecordsOnly) {
  const std::string path = temp_path("whole_records.log");
  FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  CandumpWriter writer(out, "vcan0");
  const auto frames = random_frames(11, 5000);  // several buffers' worth
  std::size_t checks = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(writer.write(kStamp, frames[i]));
    if (i % 25 != 0) continue;
    // what a reader (or a kill -9) would find in the file right now
    std::ifstream now(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(now)), std::istreambuf_iterator<char>());
    if (!text.empty()) {
      ASSERT_EQ(text.back(), '\n') << "the file ends mid-record after " << text.size() << " bytes";
      ++checks;
    }
  }
  EXPECT_GT(checks, 0U);  // the buffer did go out while writing
  EXPECT_LT(writer.lines_written(), frames.size());  // ... and still holds the latest lines
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(writer.lines_written(), frames.size());
  EXPECT_EQ(writer.lines_lost(), 0U);
  std::fclose(out);
  std::ifstream in(path);
  CandumpReader reader(in);
  CandumpRecord rec;
  std::size_t n = 0;
  for (auto step = reader.next(rec); step.outcome != CandumpReader::Outcome::EndOfInput; step = reader.next(rec)) {
    ASSERT_EQ(step.outcome, CandumpReader::Outcome::Record) << step.describe();
    ++n;
  }
  EXPECT_EQ(n, frames.size());
  std::remove(path.c_str());
}

// Two threads on one writer (ilc-train's control and heartbeat threads): every
// line whole, none lost, each thread's lines in its own order.
TEST(CandumpLog, WriterSharedByThreadsKeepsWholeLinesInOrder) {
  const std::string path = temp_path("threads.log");
  FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  constexpr int kPerThread = 4000;
  {
    CandumpWriter writer(out, "vcan0");
    auto produce = [&](std::uint32_t id) {
      for (int i = 0; i < kPerThread; ++i) {
        const std::uint8_t b[2] = {static_cast<std::uint8_t>(i >> 8), static_cast<std::uint8_t>(i)};
        EXPECT_TRUE(writer.write(kStamp, CanFrame::classic(id, b).value()));
      }
    };
    std::thread a(produce, 0x181), b(produce, 0x77F);
    a.join();
    b.join();
    ASSERT_TRUE(writer.flush());
    EXPECT_EQ(writer.lines_written(), 2U * kPerThread);
  }
  std::fclose(out);
  std::ifstream in(path);
  CandumpReader reader(in);
  CandumpRecord rec;
  int next[2] = {0, 0};
  for (auto step = reader.next(rec); step.outcome != CandumpReader::Outcome::EndOfInput; step = reader.next(rec)) {
    ASSERT_EQ(step.outcome, CandumpReader::Outcome::Record) << step.describe();
    const int t = rec.frame.id() == 0x181 ? 0 : 1;
    EXPECT_EQ(rec.frame.data()[0] << 8 | rec.frame.data()[1], next[t]++);
  }
  EXPECT_EQ(next[0], kPerThread);
  EXPECT_EQ(next[1], kPerThread);
  std::remove(path.c_str());
}

// A full device: the failure is reported (write/flush false, lines counted as
// lost), never silent.
TEST(CandumpLog, WriterReportsAFullDevice) {
  FILE* full = std::fopen("/dev/full", "w");
  ASSERT_NE(full, nullptr) << "/dev/full";
  {
    CandumpWriter writer(full, "vcan0");
    const auto frames = random_frames(3, 10);
    for (const CanFrame& f : frames) EXPECT_TRUE(writer.write(kStamp, f));  // buffered
    EXPECT_FALSE(writer.flush());
    EXPECT_EQ(writer.lines_written(), 0U);
    EXPECT_EQ(writer.lines_lost(), frames.size());
  }
  std::fclose(full);
}

TEST(CandumpLog, WriterReaderRoundTrip) {
  const auto frames = random_frames(2024, 3000);
  const std::string path = temp_path("roundtrip.log");
  FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  CandumpWriter writer(out, "vcan0");
  std::vector<Nanos> stamps;
  Nanos t = kStamp;
  for (const CanFrame& f : frames) {
    t += microseconds(137);
    stamps.push_back(t);
    ASSERT_TRUE(writer.write(t, f));
  }
  ASSERT_TRUE(writer.flush());
  std::fclose(out);
  EXPECT_EQ(writer.lines_written(), frames.size());

  std::ifstream in(path);
  CandumpReader reader(in);
  CandumpRecord rec;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto step = reader.next(rec);
    ASSERT_EQ(step.outcome, CandumpReader::Outcome::Record) << step.describe();
    EXPECT_EQ(step.line, i + 1);
    ASSERT_EQ(rec.frame, frames[i]) << i;
    EXPECT_EQ(rec.timestamp, stamps[i]);
    EXPECT_EQ(rec.interface_name(), "vcan0");
  }
  EXPECT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::EndOfInput);
  std::remove(path.c_str());
}

TEST(CandumpLog, ReaderAcceptsCanUtilsVariants) {
  std::istringstream in(
      "# a comment line, skipped like canplayer does\n"
      "\n"
      "(1436509052.249713123) can1 123#deadbeef\n"  // 9 decimals, lower case
      "(1436509052.249713) vcan0 123#DE.AD.BE.EF\n"  // separators
      "(1436509052.249713) vcan0 123##5DEADBEEF\n"   // FDF flag set by newer kernels
      "(1436509052.249713) vcan0 123#r\n"
      "(1436509052.249713) vcan0 123#11 R\n"         // candump -x direction marker
      "(1436509052.249713) vcan0 20000040#0000000000000000 T\n");
  CandumpReader reader(in);
  CandumpRecord rec;
  auto step = reader.next(rec);
  ASSERT_EQ(step.outcome, CandumpReader::Outcome::Record) << step.describe();
  EXPECT_EQ(step.line, 3U);
  EXPECT_EQ(reader.lines_skipped(), 2U);
  EXPECT_EQ(rec.timestamp, 1436509052249713123);
  EXPECT_EQ(rec.interface_name(), "can1");
  EXPECT_EQ(rec.frame, classic<4>(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  ASSERT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
  EXPECT_EQ(rec.frame, classic<4>(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  ASSERT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
  EXPECT_TRUE(rec.frame.is_fd());
  EXPECT_TRUE(rec.frame.fd_flags().bit_rate_switch);
  EXPECT_FALSE(rec.frame.fd_flags().error_state_indicator);
  ASSERT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
  EXPECT_TRUE(rec.frame.is_remote());
  ASSERT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
  EXPECT_EQ(rec.frame, classic<1>(0x123, {0x11}));
  ASSERT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
  EXPECT_TRUE(rec.frame.is_error());
  EXPECT_EQ(rec.frame.id(), 0x40U);
  EXPECT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::EndOfInput);
}

// Seconds beyond what int64 nanoseconds hold used to overflow (UB) from 11
// digits on, and a release build returned a wrapped time.
TEST(CandumpLog, TimestampsBeyondTheInt64RangeAreRejected) {
  for (const char* line : {"(99999999999.000000) vcan0 123#00", "(9223372036.000000) vcan0 123#00",
                           "(999999999999.000000000) vcan0 123#00",
                           "(123456789012345678901234567890.000000) vcan0 123#00"}) {
    auto r = parse_candump_line(line);
    ASSERT_FALSE(r.ok()) << line;
    EXPECT_EQ(r.status(), CandumpError::kTimestampOutOfRange) << line;
  }
  EXPECT_NE(to_string(CandumpError::kTimestampOutOfRange).find("9223372035"), std::string_view::npos);
  // the latest representable second, and leading zeros, are fine
  auto last = parse_candump_line("(9223372035.999999999) vcan0 123#00");
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(last.value().timestamp, 9223372035999999999);
  auto padded = parse_candump_line("(0000000000001.500000) vcan0 123#00");
  ASSERT_TRUE(padded.ok());
  EXPECT_EQ(padded.value().timestamp, 1500000000);
  std::istringstream in("(99999999999.000000) vcan0 123#00\n(1.000000) vcan0 123#00\n");
  CandumpReader reader(in);
  CandumpRecord rec;
  const auto step = reader.next(rec);
  EXPECT_EQ(step.outcome, CandumpReader::Outcome::Malformed);
  EXPECT_NE(step.describe().find("line 1: timestamp out of range"), std::string::npos) << step.describe();
  EXPECT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::Record);
}

// A NUL in the interface name used to be accepted, and interface_name() then
// returned only the part before it.
TEST(CandumpLog, InterfaceNamesWithNulOrControlCharactersAreRejected) {
  for (const std::string& line : {std::string("(1.000000) vc\0an0 123#00", 24), std::string("(1.000000) vc\tan0 123#00"),
                                 std::string("(1.000000) vcan0\x7f 123#00")}) {
    auto r = parse_candump_line(line);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status(), CandumpError::kBadInterface);
  }
}

TEST(CandumpLog, MalformedLinesReportLineAndReason) {
  struct Case {
    const char* line;
    CandumpError error;
  };
  const std::array<Case, 22> cases{{
      {"(1436509052.2497) vcan0 123#11", CandumpError::kBadTimestamp},      // 4 decimals
      {"(1436509052.2497131) vcan0 123#11", CandumpError::kBadTimestamp},   // 7 decimals
      {"(1436509052) vcan0 123#11", CandumpError::kBadTimestamp},
      {"(14365x9052.249713) vcan0 123#11", CandumpError::kBadTimestamp},
      {"(1436509052.249713 vcan0 123#11", CandumpError::kBadTimestamp},
      {"(1436509052.249713)vcan0 123#11", CandumpError::kBadSeparator},
      {"(1436509052.249713)  vcan0 123#11", CandumpError::kBadSeparator},
      {"(1436509052.249713) vcan0", CandumpError::kBadSeparator},
      {"(1436509052.249713) abcdefghijklmnop 123#11", CandumpError::kBadInterface},
      {"(1436509052.249713) vcan0 12#11", CandumpError::kBadId},
      {"(1436509052.249713) vcan0 800#11", CandumpError::kBadId},
      {"(1436509052.249713) vcan0 12G#11", CandumpError::kBadId},
      {"(1436509052.249713) vcan0 A0000000#11", CandumpError::kBadId},
      {"(1436509052.249713) vcan0 123-11", CandumpError::kBadSeparator},
      {"(1436509052.249713) vcan0 123#1", CandumpError::kBadData},
      {"(1436509052.249713) vcan0 123#1G", CandumpError::kBadData},
      {"(1436509052.249713) vcan0 123#112233445566778899", CandumpError::kTooLong},
      {"(1436509052.249713) vcan0 123##10011223344556677889900", CandumpError::kBadFdLength},  // 11 bytes
      {"(1436509052.249713) vcan0 123##X00", CandumpError::kBadData},
      {"(1436509052.249713) vcan0 123#R9", CandumpError::kBadRemote},
      {"(1436509052.249713) vcan0 20000004#000400000000000000", CandumpError::kBadErrorFrame},
      {"(1436509052.249713) vcan0 123#11 extra", CandumpError::kTrailingGarbage},
  }};
  std::string text = "; header\n";
  for (const Case& c : cases) text += std::string(c.line) + "\n(1436509052.249713) vcan0 7FF#AA\n";
  std::istringstream in(text);
  CandumpReader reader(in);
  CandumpRecord rec;
  std::size_t expected_line = 2;
  for (const Case& c : cases) {
    const auto bad = reader.next(rec);
    ASSERT_EQ(bad.outcome, CandumpReader::Outcome::Malformed) << c.line;
    EXPECT_EQ(bad.error, c.error) << c.line << " -> " << to_string(bad.error);
    EXPECT_EQ(bad.line, expected_line);
    EXPECT_NE(bad.describe().find("line " + std::to_string(expected_line) + ": "), std::string::npos);
    // Reading continues after a malformed line.
    const auto good = reader.next(rec);
    ASSERT_EQ(good.outcome, CandumpReader::Outcome::Record) << good.describe();
    EXPECT_EQ(good.line, expected_line + 1);
    EXPECT_EQ(rec.frame.id(), 0x7FFU);
    expected_line += 2;
  }
  EXPECT_EQ(parse_candump_line("not a record").status(), CandumpError::kNotARecord);
  EXPECT_EQ(parse_candump_line(std::string(5000, '(')).status(), CandumpError::kLineTooLong);
}

#ifdef ILC_LOG2LONG
// can-utils' log2long runs the reference parser (lib.c parse_canframe) over our
// output; its long format must show the same ids, lengths and bytes.
TEST(CandumpCanUtils, Log2longParsesWriterOutput) {
  const auto frames = random_frames(77, 400);
  const std::string path = temp_path("log2long.log");
  FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  CandumpWriter writer(out, "vcan0");
  for (const CanFrame& f : frames) ASSERT_TRUE(writer.write(kStamp, f));
  ASSERT_TRUE(writer.flush());
  std::fclose(out);
  std::istringstream lines(run(std::string(ILC_LOG2LONG) + " < " + path));
  std::remove(path.c_str());
  std::string line;
  std::size_t i = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, frames.size());
    const CanFrame& f = frames[i++];
    std::istringstream tok(line);
    std::string stamp, iface, id, len;
    tok >> stamp >> iface >> id >> len;
    EXPECT_EQ(stamp, "(1436509052.249713)");
    EXPECT_EQ(iface, "vcan0");
    std::array<char, 16> expect_id{};
    if (f.is_error()) {
      std::snprintf(expect_id.data(), expect_id.size(), "%08X", 0x20000000U | f.id());
    } else {
      std::snprintf(expect_id.data(), expect_id.size(), f.is_extended() ? "%08X" : "%03X", f.id());
    }
    EXPECT_EQ(id, expect_id.data()) << line;
    if (f.is_remote()) {
      EXPECT_NE(line.find("remote request"), std::string::npos) << line;
      continue;
    }
    const std::size_t n = f.size();
    // log2long prints classic lengths as "[4]" and FD lengths as "[04]".
    std::array<char, 8> plain{};
    std::array<char, 8> padded{};
    std::snprintf(plain.data(), plain.size(), "[%zu]", n);
    std::snprintf(padded.data(), padded.size(), "[%02zu]", n);
    EXPECT_TRUE(len == plain.data() || len == padded.data()) << line;
    for (std::size_t k = 0; k < n; ++k) {
      std::string byte;
      tok >> byte;
      EXPECT_EQ(std::strtoul(byte.c_str(), nullptr, 16), f[k]) << line;
    }
  }
  EXPECT_EQ(i, frames.size());
}
#endif

#if defined(ILC_LOG2ASC) && defined(ILC_ASC2LOG)
// Through can-utils and back: our log -> log2asc -> asc2log -> our reader. The
// second half is a log written by can-utils itself (with its " R" markers).
TEST(CandumpCanUtils, AscRoundTripThroughCanUtils) {
  std::vector<CanFrame> frames;
  for (const CanFrame& f : random_frames(5, 300)) {
    if (!f.is_error() && !f.is_fd()) frames.push_back(f);  // ASC keeps neither error details nor all FD flags
  }
  const std::string log = temp_path("asc_in.log");
  const std::string asc = temp_path("asc.asc");
  FILE* out = std::fopen(log.c_str(), "w");
  ASSERT_NE(out, nullptr);
  CandumpWriter writer(out, "vcan0");
  Nanos t = kStamp;
  for (const CanFrame& f : frames) {
    t += milliseconds(10);
    ASSERT_TRUE(writer.write(t, f));
  }
  ASSERT_TRUE(writer.flush());
  std::fclose(out);
  run(std::string(ILC_LOG2ASC) + " -I " + log + " -O " + asc + " vcan0 2>/dev/null");
  std::istringstream back(run(std::string(ILC_ASC2LOG) + " -I " + asc + " 2>/dev/null"));
  std::remove(log.c_str());
  std::remove(asc.c_str());
  CandumpReader reader(back);
  CandumpRecord rec;
  Nanos first{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto step = reader.next(rec);
    ASSERT_EQ(step.outcome, CandumpReader::Outcome::Record) << step.describe();
    EXPECT_EQ(rec.frame, frames[i]) << i;
    if (i == 0) first = rec.timestamp;
    EXPECT_EQ((rec.timestamp - first) / 1000, static_cast<std::int64_t>(i) * 10000);  // 10 ms steps kept
  }
  EXPECT_EQ(reader.next(rec).outcome, CandumpReader::Outcome::EndOfInput);
}
#endif
