// LoggingBus: the log is written by a drain thread of the bus, off the
// caller's thread; a writer that falls behind makes the ring drop frames, and
// the caller never waits for it (hal/include/ilc/hal/logging_bus.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/clock.hpp"
#include "ilc/hal/logging_bus.hpp"
#include "ilc/hal/loopback_bus.hpp"

namespace {

using namespace ilc::hal;

CanFrame frame(std::uint32_t id, std::uint8_t tag) {
  const std::array<std::uint8_t, 3> data{tag, static_cast<std::uint8_t>(id), 0x5A};
  return CanFrame::classic(id, data).value();
}

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string text;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) text.append(buf.data(), n);
  return text;
}

std::vector<CandumpRecord> parse(const std::string& text) {
  std::istringstream in(text);
  CandumpReader reader(in);
  std::vector<CandumpRecord> out;
  CandumpRecord r;
  for (;;) {
    const CandumpReader::Step s = reader.next(r);
    if (s.outcome == CandumpReader::Outcome::EndOfInput) break;
    EXPECT_EQ(s.outcome, CandumpReader::Outcome::Record) << s.describe();
    out.push_back(r);
  }
  return out;
}

TEST(LoggingBus, LogsEverySentAndReceivedFrameInTheOrderTheBusSawThem) {
  auto medium = LoopbackMedium::create();
  LoopbackBus raw(medium, "master");
  LoopbackBus other(medium, "drive");
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  CandumpWriter writer(file, "vcan0");
  LoggingBus bus(raw, &writer, wall_clock_offset());

  // 300 rounds: the master sends a frame, the drive answers, the master receives it.
  for (int i = 0; i < 300; ++i) {
    ASSERT_EQ(bus.send(frame(0x100 + static_cast<std::uint32_t>(i % 16), static_cast<std::uint8_t>(i))), Status::kOk);
    ASSERT_EQ(other.send(frame(0x200, static_cast<std::uint8_t>(i))), Status::kOk);
    ReceivedFrame rx;
    ASSERT_EQ(bus.receive(rx, ilc::loop::milliseconds(100)), Status::kOk);
  }
  bus.finish_log();
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(bus.frames_logged(), 600u);
  EXPECT_EQ(bus.frames_dropped(), 0u);
  EXPECT_EQ(writer.lines_lost(), 0u);

  const std::vector<CandumpRecord> lines = parse(read_all(file));
  ASSERT_EQ(lines.size(), 600u);
  for (int i = 0; i < 300; ++i) {
    const CandumpRecord& sent = lines[static_cast<std::size_t>(2 * i)];
    const CandumpRecord& got = lines[static_cast<std::size_t>(2 * i + 1)];
    EXPECT_EQ(sent.frame.id(), 0x100u + static_cast<std::uint32_t>(i % 16)) << i;
    EXPECT_EQ(sent.frame.data()[0], static_cast<std::uint8_t>(i)) << i;
    EXPECT_EQ(got.frame.id(), 0x200u) << i;
    EXPECT_EQ(got.frame.data()[0], static_cast<std::uint8_t>(i)) << i;
    EXPECT_EQ(sent.interface_name(), "vcan0");
    EXPECT_LE(sent.timestamp, got.timestamp) << i;  // the send precedes the reply's reception
  }

  // After finish_log() nothing more is logged, and the bus still works.
  EXPECT_EQ(bus.send(frame(0x300, 1)), Status::kOk);
  EXPECT_EQ(bus.frames_logged(), 600u);
  std::fclose(file);
}

TEST(LoggingBus, AWriterThatFallsBehindDropsFramesAndNeverBlocksTheSender) {
  // The log goes into a pipe nobody reads yet: the writer's write(2) blocks
  // once the pipe and its two buffers are full, so its drain thread stalls.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  // The smallest pipe the kernel gives (a page: 4 KiB, or 64 KiB with large
  // pages), so that what the writer can put into it stays far below the
  // frames sent, on every machine and page size.
  (void)::fcntl(fds[1], F_SETPIPE_SZ, 4096);
  std::FILE* out = ::fdopen(fds[1], "w");
  ASSERT_NE(out, nullptr);
  auto medium = LoopbackMedium::create();
  LoopbackBus raw(medium, "master");
  constexpr int kFrames = 20000;  // far more than the pipe (64 KiB), the writer's buffers and the ring hold
  std::string text;
  {
    CandumpWriter writer(out, "vcan0");
    LoggingBus bus(raw, &writer, wall_clock_offset());
    for (int i = 0; i < kFrames; ++i) {  // the caller: it would hang here if a send waited for the log
      const std::array<std::uint8_t, 2> index{static_cast<std::uint8_t>(i & 0xFF), static_cast<std::uint8_t>(i >> 8)};
      ASSERT_EQ(bus.send(CanFrame::classic(0x180, index).value()), Status::kOk);
    }
    EXPECT_GT(bus.frames_dropped(), 0u) << "the stalled writer should have filled the ring";
    EXPECT_LE(bus.frames_dropped(), static_cast<std::uint64_t>(kFrames) - LoggingBus::kLogRecords);

    // Now a reader empties the pipe; the drain catches up and finish_log() hands over the rest.
    std::thread reader([&] {
      std::array<char, 4096> buf{};
      ssize_t n = 0;
      while ((n = ::read(fds[0], buf.data(), buf.size())) > 0) text.append(buf.data(), static_cast<std::size_t>(n));
    });
    bus.finish_log();
    EXPECT_TRUE(writer.flush());
    EXPECT_EQ(bus.frames_logged() + bus.frames_dropped(), static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(writer.lines_lost(), 0u);
    EXPECT_EQ(writer.lines_written(), bus.frames_logged());
    const std::uint64_t logged = bus.frames_logged();
    std::fclose(out);  // the reader sees the end of the pipe
    reader.join();
    const std::vector<CandumpRecord> lines = parse(text);
    ASSERT_EQ(lines.size(), logged);
    // The frames logged are in the order they were sent, each once; the
    // ones the full ring refused are missing (a frame sent after the drain
    // made room again is logged after the gap).
    const auto index = [](const CandumpRecord& r) { return r.frame.data()[0] | (r.frame.data()[1] << 8); };
    EXPECT_EQ(index(lines.front()), 0);
    for (std::size_t i = 1; i < lines.size(); ++i) {
      ASSERT_LT(index(lines[i - 1]), index(lines[i])) << i;
      EXPECT_LE(lines[i - 1].timestamp, lines[i].timestamp) << i;
    }
  }
  ::close(fds[0]);
}

TEST(LoggingBus, WithoutAWriterNothingIsLoggedAndNoThreadRuns) {
  auto medium = LoopbackMedium::create();
  LoopbackBus raw(medium, "master");
  LoggingBus bus(raw, nullptr, wall_clock_offset());
  EXPECT_EQ(bus.send(frame(0x100, 0)), Status::kOk);
  bus.finish_log();
  EXPECT_EQ(bus.frames_logged(), 0u);
  EXPECT_EQ(bus.frames_dropped(), 0u);
  EXPECT_EQ(bus.name(), "master");
}

}  // namespace
