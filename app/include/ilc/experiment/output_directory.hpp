// The output directory of one run: used by one run at a time, and its result
// files replaced only by a complete new set.
//
//   OutputDirectory out(cfg.out_dir);        // creates it, takes the lock (or throws)
//   out.add("trials.csv", text); ...          // the whole new set, in memory
//   out.commit(is_stale);                     // staged, checked, renamed into place
//
// Lock: flock(LOCK_EX | LOCK_NB) on DIR/.ilc-run.lock, held from construction
// to destruction. A second run on the same directory (another process, or
// another OutputDirectory in this one) is refused at once with a message
// naming the holder's pid, instead of both writing into it and mixing their
// files. The lock file stays (removing it would let a third run lock a new
// file while the second still holds the old one). On a file system that has
// no locks (flock fails with ENOLCK/EOPNOTSUPP, some network shares) the run
// goes on with a warning on stderr: nothing could keep a second run out there.
//
// Commit, in this order:
//   1. every file is written into a fresh staging directory inside DIR
//      (DIR/.staging-XXXXXX: the same file system, so rename(2) is atomic),
//      each write checked, then fsync and close checked;
//   2. only when all of them are complete, each is renamed over its old
//      counterpart (one atomic step per file), and DIR is fsynced;
//   3. only then are the earlier run's files that the new set does not
//      replace and `stale` selects removed (its other errors_*.csv, its plots).
// A failure in 1 (full disk, quota, I/O error) throws OutputError naming the
// file and the reason; DIR then holds exactly what it held before (the
// staging directory is removed). Staging directories that a killed run left
// behind are removed when the lock is taken (no other run can own them).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ilc::experiment {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputDirectory {
 public:
  // write(2)'s contract: bytes written, or -1 with errno set. The seam through
  // which the tests inject a full disk; the default is ::write.
  using WriteFn = std::function<ssize_t(int fd, const void* data, std::size_t size)>;

  // Creates `dir` (with its parents) if needed and takes its lock. Throws OutputError.
  explicit OutputDirectory(std::string dir, WriteFn write = {});
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  [[nodiscard]] const std::string& path() const { return dir_; }

  // Adds a file (a plain name, no '/') to the new set.
  void add(std::string name, std::string content);
  // Steps 1-3 above; `stale(name)` selects the earlier files (plain names in
  // DIR) to remove once the new set is in place. The set is cleared. Throws OutputError.
  void commit(const std::function<bool(const std::string&)>& stale = {});

  // Writes one file at `path` completely or throws OutputError (used by commit;
  // also for single files outside the directory, such as --timing CSVs, which
  // go to PATH.tmp-XXXXXX and are renamed over PATH when complete).
  static void write_file_atomically(const std::string& path, const std::string& content, const WriteFn& write = {});

 private:
  std::string dir_;
  WriteFn write_;
  int lock_fd_ = -1;
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace ilc::experiment
