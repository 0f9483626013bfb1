// The output directory: one run at a time (the lock), and result files that are
// replaced only by a complete new set. Regressions of an outside run on a full
// file system: a run over an earlier result deleted the earlier complete
// errors_*.csv files, wrote truncated new ones and exited 0.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ilc/experiment/output_directory.hpp"

namespace fs = std::filesystem;
namespace ie = ilc::experiment;

namespace {

std::string fresh_dir(const std::string& name) {
  const std::string d = testing::TempDir() + "/output_directory_" + name;
  fs::remove_all(d);
  return d;
}

// Every regular, visible file of dir with its content.
std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    m[name] = s.str();
  }
  return m;
}

bool hidden_staging_left(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".staging-", 0) == 0) return true;
  return false;
}

bool is_errors_csv(const std::string& n) { return n.rfind("errors_", 0) == 0; }

// A write(2) that behaves like a disk with `room` bytes left: then ENOSPC.
ie::OutputDirectory::WriteFn disk_with_room(std::size_t room) {
  auto left = std::make_shared<std::size_t>(room);
  return [left](int fd, const void* data, std::size_t size) -> ssize_t {
    if (*left == 0) {
      errno = ENOSPC;
      return -1;
    }
    const std::size_t n = size < *left ? size : *left;
    const ssize_t w = ::write(fd, data, n);
    if (w > 0) *left -= static_cast<std::size_t>(w);
    return w;
  };
}

}  // namespace

TEST(OutputDirectory, ACompleteSetReplacesTheOldOneAndStaleFilesGo) {
  const std::string dir = fresh_dir("replace");
  {
    ie::OutputDirectory out(dir);
    out.add("trials.csv", "old trials\n");
    out.add("errors_ilc_1.csv", "old 1\n");
    out.add("errors_ilc_7.csv", "old 7\n");
    out.commit(is_errors_csv);
  }
  std::ofstream(dir + "/notes.txt") << "the user's own file\n";
  {
    ie::OutputDirectory out(dir);
    out.add("trials.csv", "new trials\n");
    out.add("errors_ilc_1.csv", "new 1\n");
    out.commit(is_errors_csv);
  }
  const auto m = contents(dir);
  EXPECT_EQ(m, (std::map<std::string, std::string>{
                   {"trials.csv", "new trials\n"}, {"errors_ilc_1.csv", "new 1\n"}, {"notes.txt", "the user's own file\n"}}));
  EXPECT_FALSE(hidden_staging_left(dir));
}

TEST(OutputDirectory, AFullDiskLeavesTheEarlierResultsIntact) {
  const std::string dir = fresh_dir("full_disk");
  const std::string big(20000, 'x');
  {
    ie::OutputDirectory out(dir);
    out.add("errors_ilc_1.csv", "complete 1\n" + big);
    out.add("errors_ilc_25.csv", "complete 25\n" + big);
    out.add("trials.csv", "complete trials\n");
    out.commit(is_errors_csv);
  }
  const auto before = contents(dir);
  for (std::size_t room : {std::size_t{0}, std::size_t{100}, std::size_t{25000}, std::size_t{40020}}) {
    ie::OutputDirectory out(dir, disk_with_room(room));
    out.add("errors_ilc_1.csv", "new 1\n" + big);
    out.add("errors_ilc_3.csv", "new 3\n" + big);
    out.add("trials.csv", "new trials\n");
    try {
      out.commit(is_errors_csv);
      FAIL() << "commit succeeded with " << room << " bytes of room";
    } catch (const ie::OutputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
      EXPECT_NE(what.find("keeps the files it had"), std::string::npos) << what;
    }
    EXPECT_EQ(contents(dir), before) << "room " << room;
    EXPECT_FALSE(hidden_staging_left(dir));
  }
}

TEST(OutputDirectory, ASecondRunOnTheSameDirectoryIsRefused) {
  const std::string dir = fresh_dir("lock");
  ie::OutputDirectory first(dir);
  try {
    ie::OutputDirectory second(dir);
    FAIL() << "two runs locked " << dir;
  } catch (const ie::OutputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("in use by another run"), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(::getpid())), std::string::npos) << what;
  }
  // ... also from another process
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ie::OutputDirectory other(dir);
      ::_exit(1);
    } catch (const ie::OutputError&) {
      ::_exit(0);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "another process got the lock";
}

TEST(OutputDirectory, TheLockIsReleasedWhenTheRunEnds) {
  const std::string dir = fresh_dir("release");
  { ie::OutputDirectory first(dir); }
  EXPECT_NO_THROW(ie::OutputDirectory second(dir));
}

TEST(OutputDirectory, StagingLeftByAKilledRunIsRemoved) {
  const std::string dir = fresh_dir("leftover");
  fs::create_directories(dir + "/.staging-dead01");
  std::ofstream(dir + "/.staging-dead01/trials.csv") << "half";
  ie::OutputDirectory out(dir);
  EXPECT_FALSE(hidden_staging_left(dir));
}

TEST(OutputDirectory, SingleFilesAreWrittenCompletelyOrNotAtAll) {
  const std::string dir = fresh_dir("single");
  fs::create_directories(dir);
  const std::string path = dir + "/timing.csv";
  ie::OutputDirectory::write_file_atomically(path, "old\n");
  EXPECT_THROW(ie::OutputDirectory::write_file_atomically(path, std::string(5000, 'y'), disk_with_room(1000)),
               ie::OutputError);
  EXPECT_EQ(contents(dir), (std::map<std::string, std::string>{{"timing.csv", "old\n"}}));
  // a device is written in place, never replaced by a file; /dev/full reports ENOSPC
  try {
    ie::OutputDirectory::write_file_atomically("/dev/full", "data\n");
    FAIL() << "/dev/full accepted the write";
  } catch (const ie::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(OutputDirectory, APathThatIsAFileIsAnError) {
  const std::string dir = fresh_dir("not_a_dir");
  std::ofstream(dir) << "a file";
  EXPECT_THROW(ie::OutputDirectory out(dir), ie::OutputError);
  fs::remove(dir);
}
