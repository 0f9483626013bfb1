// Atomic file replacement: the new file or the old, never a mix, also when
// the disk is full and when the writer is killed mid-save.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ilc/core/crc32.hpp"
#include "ilc/hal/storage/atomic_file_store.hpp"

namespace st = ilc::hal::storage;

namespace {

std::string temp_dir() {
  char tmpl[] = "/tmp/ilc-store-XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  EXPECT_NE(d, nullptr);
  return d ? d : "/tmp";
}

std::vector<unsigned char> read_all(const std::string& path, st::StoreStatus expect = st::StoreStatus::kOk) {
  std::vector<unsigned char> buf(1 << 20);
  std::size_t n = 0;
  const st::FileError e = st::read_file(path, buf.data(), buf.size(), n);
  EXPECT_EQ(e.status, expect) << st::describe(e);
  buf.resize(n);
  return buf;
}

// A self-checking blob: its first 4 bytes are the CRC-32 of the rest.
std::vector<unsigned char> signed_blob(unsigned char seed, std::size_t n) {
  std::vector<unsigned char> b(n);
  for (std::size_t i = 4; i < n; ++i) b[i] = static_cast<unsigned char>(seed * 7 + i * 13);
  const std::uint32_t c = ilc::crc32(b.data() + 4, n - 4);
  for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(i)] = static_cast<unsigned char>(c >> (8 * i));
  return b;
}
bool intact(const std::vector<unsigned char>& b) {
  if (b.size() < 4) return false;
  std::uint32_t c = 0;
  for (int i = 0; i < 4; ++i) c |= static_cast<std::uint32_t>(b[static_cast<std::size_t>(i)]) << (8 * i);
  return c == ilc::crc32(b.data() + 4, b.size() - 4);
}

}  // namespace

TEST(AtomicFile, ReplacesAndReadsBack) {
  const std::string dir = temp_dir(), path = dir + "/state.bin";
  read_all(path, st::StoreStatus::kNotFound);
  const auto a = signed_blob(1, 5000), b = signed_blob(2, 3000);
  ASSERT_EQ(st::replace_file(path, a.data(), a.size()).status, st::StoreStatus::kOk);
  EXPECT_EQ(read_all(path), a);
  ASSERT_EQ(st::replace_file(path, b.data(), b.size()).status, st::StoreStatus::kOk);
  EXPECT_EQ(read_all(path), b);
  std::vector<unsigned char> small(10);
  std::size_t n = 0;
  EXPECT_EQ(st::read_file(path, small.data(), small.size(), n).status, st::StoreStatus::kTooLarge);
  EXPECT_EQ(st::read_file(dir, small.data(), small.size(), n).status, st::StoreStatus::kIoError);  // a directory
  std::system(("rm -rf " + dir).c_str());
}

// The disk fills up mid-write (a file-size limit stands in for it): the
// error is reported, the old file is intact, no temporary file is left.
TEST(AtomicFile, AFullDiskIsAnErrorAndKeepsTheOldFile) {
  const std::string dir = temp_dir(), path = dir + "/state.bin";
  const auto a = signed_blob(1, 2000);
  ASSERT_EQ(st::replace_file(path, a.data(), a.size()).status, st::StoreStatus::kOk);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim {4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const auto big = signed_blob(2, 100000);
    const st::FileError e = st::replace_file(path, big.data(), big.size());
    ::_exit(e.status == st::StoreStatus::kOk ? 0 : (std::strcmp(e.step, "write") == 0 ? 3 : 4));
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "the write must fail, not the save succeed";
  EXPECT_EQ(read_all(path), a);
  std::string listing;
  FILE* p = ::popen(("ls -A " + dir).c_str(), "r");
  char line[256];
  while (p && std::fgets(line, sizeof line, p)) listing += line;
  if (p) ::pclose(p);
  EXPECT_EQ(listing, "state.bin\n") << "no temporary file may be left";
  std::system(("rm -rf " + dir).c_str());
}

// A writer killed mid-save leaves its temporary file; the next save removes
// those of writers that are gone, and nothing else.
TEST(AtomicFile, ASaveRemovesTheTemporaryFilesOfKilledWriters) {
  const std::string dir = temp_dir(), path = dir + "/state.bin";
  const pid_t gone = ::fork();
  ASSERT_GE(gone, 0);
  if (gone == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(gone, &status, 0), gone);  // reaped: the pid names no process now
  auto touch = [&](const std::string& name) {
    FILE* f = std::fopen((dir + "/" + name).c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("partial", f);
    std::fclose(f);
  };
  const std::string dead = "state.bin.tmp." + std::to_string(gone);
  touch(dead);
  touch("state.bin.tmp.1");                              // pid 1 exists: a live writer's, kept
  touch("other.bin.tmp." + std::to_string(gone));        // another file's, kept
  touch("state.bin.tmp." + std::to_string(gone) + "x");  // not a temporary of ours, kept
  const auto a = signed_blob(3, 1000);
  ASSERT_EQ(st::replace_file(path, a.data(), a.size()).status, st::StoreStatus::kOk);
  EXPECT_EQ(read_all(path), a);
  auto exists = [&](const std::string& name) { return ::access((dir + "/" + name).c_str(), F_OK) == 0; };
  const std::string g = std::to_string(gone);
  EXPECT_FALSE(exists(dead)) << "the killed writer's temporary file is left";
  EXPECT_TRUE(exists("state.bin.tmp.1"));
  EXPECT_TRUE(exists("other.bin.tmp." + g));
  EXPECT_TRUE(exists("state.bin.tmp." + g + "x"));
  std::system(("rm -rf " + dir).c_str());
}

// 50 saves killed with SIGKILL at random points: every time, what is on disk
// is a complete old or new state.
TEST(AtomicFile, SigkillDuringSavesNeverLeavesAnUnreadableState) {
  const std::string dir = temp_dir(), path = dir + "/state.bin";
  const auto first = signed_blob(0, 200000);
  ASSERT_EQ(st::replace_file(path, first.data(), first.size()).status, st::StoreStatus::kOk);
  std::uint64_t s = 12345;
  for (int i = 0; i < 50; ++i) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (unsigned char k = 1;; ++k) {
        const auto b = signed_blob(k, 100000 + 997 * k);
        (void)st::replace_file(path, b.data(), b.size());
      }
    }
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    ::usleep(static_cast<useconds_t>(200 + (s >> 33) % 20000));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const auto got = read_all(path);
    EXPECT_TRUE(intact(got)) << "kill " << i << ": " << got.size() << " bytes";
  }
  std::system(("rm -rf " + dir).c_str());
}
