#include "ilc/hal/storage/atomic_file_store.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ilc::hal::storage {

namespace {

FileError fail(const char* step, int err) {
  FileError e;
  e.status = (err == ENOSPC || err == EDQUOT) ? StoreStatus::kNoSpace : StoreStatus::kIoError;
  e.error_number = err;
  e.step = step;
  return e;
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A writer killed between creating its temporary file and the rename leaves
// `<name>.tmp.<pid>` behind (a SIGKILL cannot be cleaned up after). Before a
// save, remove those of writers that no longer exist (kill(pid, 0) says
// ESRCH), so repeated crashes do not pile up copies of the state. A live
// writer's file (another process saving the same path) is never touched.
void remove_dead_writers_temporaries(const std::string& path) {
  const std::string prefix = base_of(path) + ".tmp.";
  DIR* dir = ::opendir(directory_of(path).c_str());
  if (dir == nullptr) return;  // the save itself reports a directory it cannot use
  std::vector<std::string> dead;
  while (const dirent* e = ::readdir(dir)) {
    const std::string name = e->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(digits.c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;  // our own is truncated and reused
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) dead.push_back(name);
  }
  ::closedir(dir);
  const std::string d = directory_of(path);
  for (const std::string& name : dead) (void)::unlink((d + "/" + name).c_str());
}

}  // namespace

FileError replace_file(const std::string& path, const void* data, std::size_t size) {
  remove_dead_writers_temporaries(path);
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail("open", errno);
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, p + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return fail("write", err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return fail("fsync", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail("close", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail("rename", err);
  }
  const int dfd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return fail("fsync directory", errno);
  const int rc = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (rc != 0) return fail("fsync directory", err);
  return {};
}

FileError read_file(const std::string& path, unsigned char* buffer, std::size_t capacity, std::size_t& size) {
  size = 0;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    FileError e = fail("open", errno);
    if (e.error_number == ENOENT) e.status = StoreStatus::kNotFound;
    return e;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return fail("read", err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail("read", EISDIR);
  }
  for (;;) {
    if (size == capacity) {  // is there more?
      unsigned char extra;
      const ssize_t n = ::read(fd, &extra, 1);
      ::close(fd);
      if (n > 0) {
        FileError e;
        e.status = StoreStatus::kTooLarge;
        e.step = "read";
        return e;
      }
      return {};
    }
    const ssize_t n = ::read(fd, buffer + size, capacity - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return fail("read", err);
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return {};
}

std::string describe(const FileError& e) {
  if (e.status == StoreStatus::kOk) return "ok";
  std::string s = e.step;
  s += ": ";
  s += e.error_number != 0 ? std::strerror(e.error_number) : to_string(e.status);
  return s;
}

}  // namespace ilc::hal::storage
