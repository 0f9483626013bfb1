#include "ilc/experiment/output_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

namespace ilc::experiment {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockName = ".ilc-run.lock";
constexpr const char* kStagingPrefix = ".staging-";

std::string reason(int err) { return std::strerror(err); }

ssize_t default_write(int fd, const void* data, std::size_t size) { return ::write(fd, data, size); }

// Writes all of content to fd, or throws naming `what`.
void write_all(int fd, const std::string& content, const OutputDirectory::WriteFn& write, const std::string& what) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) throw OutputError("cannot write " + what + ": " + reason(errno));
    if (w == 0) throw OutputError("cannot write " + what + ": no progress (device full?)");
    done += static_cast<std::size_t>(w);
  }
}

// Writes, fsyncs and closes a new file; throws naming it. `flags` adds to O_WRONLY | O_CLOEXEC.
void write_new_file(const std::string& path, int flags, const std::string& content, const OutputDirectory::WriteFn& write,
                    bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | flags, 0644);
  if (fd < 0) throw OutputError("cannot create " + path + ": " + reason(errno));
  try {
    write_all(fd, content, write, path);
    // fsync: a result is complete when it is on the disk, not when it is in the page cache.
    if (sync && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
      throw OutputError("cannot write " + path + ": fsync: " + reason(errno));
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError("cannot write " + path + ": close: " + reason(errno));
}

void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the renames are done; this only hastens them to the disk
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

OutputDirectory::OutputDirectory(std::string dir, WriteFn write) : dir_(std::move(dir)), write_(std::move(write)) {
  if (!write_) write_ = default_write;
  if (dir_.empty()) throw OutputError("empty output directory name");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError("cannot create the output directory " + dir_ + ": " + ec.message());
  if (!fs::is_directory(dir_, ec)) throw OutputError(dir_ + " is not a directory");
  const std::string lock_path = dir_ + "/" + kLockName;
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw OutputError("cannot create the lock file " + lock_path + ": " + reason(errno));
  bool locked = true;
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    locked = false;
    if (err == ENOLCK || err == EOPNOTSUPP || err == ENOSYS) {
      // A file system without locks (some network shares): no other run can be
      // kept out, so say so rather than refuse to run at all.
      std::fprintf(stderr, "warning: %s cannot be locked (%s): a second run on it would not be refused\n",
                   lock_path.c_str(), reason(err).c_str());
    } else {
      char pid[32] = {};
      const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (err == EWOULDBLOCK) {
        std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string("?");
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
        throw OutputError("the output directory " + dir_ + " is in use by another run (pid " + holder + " holds " +
                          lock_path + "); wait for it to finish or choose another output directory");
      }
      throw OutputError("cannot lock " + lock_path + ": " + reason(err));
    }
  }
  // The holder's pid, for the message above. Informational only: the flock is
  // the lock, so a failure to record the pid (full disk) changes nothing.
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) == 0) (void)!::pwrite(lock_fd_, me.data(), me.size(), 0);
  // Staging directories of an earlier run that died: with the lock held nobody
  // else can own them.
  if (!locked) return;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) == 0 && entry.is_directory(ec)) fs::remove_all(entry.path(), ec);
  }
}

OutputDirectory::~OutputDirectory() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

void OutputDirectory::add(std::string name, std::string content) {
  if (name.empty() || name.find('/') != std::string::npos || name[0] == '.')
    throw OutputError("bad result file name '" + name + "'");
  files_.emplace_back(std::move(name), std::move(content));
}

void OutputDirectory::commit(const std::function<bool(const std::string&)>& stale) {
  std::vector<std::pair<std::string, std::string>> files;
  files.swap(files_);
  if (files.empty()) return;
  std::string templ = dir_ + "/" + kStagingPrefix + "XXXXXX";
  if (::mkdtemp(templ.data()) == nullptr)
    throw OutputError("cannot create a staging directory in " + dir_ + ": " + reason(errno));
  const std::string stage = templ;
  try {
    for (const auto& [name, content] : files) write_new_file(stage + "/" + name, O_CREAT | O_EXCL, content, write_, true);
  } catch (const OutputError& e) {
    std::error_code ec;
    fs::remove_all(stage, ec);  // DIR itself is untouched
    throw OutputError(std::string(e.what()) + " (" + dir_ + " keeps the files it had)");
  }
  std::set<std::string> names;
  for (const auto& [name, content] : files) {
    names.insert(name);
    const std::string from = stage + "/" + name, to = dir_ + "/" + name;
    if (::rename(from.c_str(), to.c_str()) != 0)
      throw OutputError("cannot move " + from + " to " + to + ": " + reason(errno) + " (the staged files stay in " +
                        stage + ")");
  }
  ::rmdir(stage.c_str());
  sync_directory(dir_);
  if (!stale) return;
  std::error_code ec;
  std::vector<std::string> failed;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (names.count(name) != 0 || !entry.is_regular_file(ec) || !stale(name)) continue;
    if (!fs::remove(entry.path(), ec)) failed.push_back(name + " (" + ec.message() + ")");
  }
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
    throw OutputError("the new results are in " + dir_ + ", but files of an earlier run could not be removed: " + list);
  }
}

void OutputDirectory::write_file_atomically(const std::string& path, const std::string& content, const WriteFn& write) {
  const WriteFn& w = write ? write : WriteFn(default_write);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    // A device, FIFO or /dev/stdout: written in place (a rename would replace the node itself).
    write_new_file(path, O_TRUNC, content, w, false);
    return;
  }
  // A name of this process's own (O_EXCL: never someone else's file), created
  // with 0644 and the umask like any other output file.
  static unsigned serial = 0;
  const std::string templ = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++serial);
  try {
    write_new_file(templ, O_CREAT | O_EXCL, content, w, true);
    if (::rename(templ.c_str(), path.c_str()) != 0)
      throw OutputError("cannot move " + templ + " to " + path + ": " + reason(errno));
  } catch (...) {
    ::unlink(templ.c_str());
    throw;
  }
}

}  // namespace ilc::experiment
