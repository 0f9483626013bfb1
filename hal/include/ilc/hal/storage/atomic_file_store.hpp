// Replaces a file atomically (POSIX): the new contents go to a temporary file
// beside it, which is written completely, fsync'ed and closed, then renamed
// over the old file; finally the directory is fsync'ed so the rename itself is
// durable. A crash or kill at any point leaves either the old file or the new
// one, never a mix or a truncated file (the rename is atomic on one file
// system). Every write, the fsyncs and the close are checked: a failure is an
// error, the old file is left as it was and the temporary file is removed.
// The temporary file is `<path>.tmp.<pid>`; a writer killed mid-save leaves
// its own behind, and the next save removes those of writers that no longer
// exist.
//
// Linux/POSIX only (hal's host side). Not for the cycle path: it does I/O.
#pragma once

#include <cstddef>
#include <string>

#include "ilc/hal/storage/store_status.hpp"

namespace ilc::hal::storage {

struct FileError {
  StoreStatus status = StoreStatus::kOk;
  int error_number = 0;  // errno of the failing call (0 if none)
  const char* step = "";  // which step failed: "open", "write", "fsync", "close", "rename", "fsync directory", "read"
};

// Write `size` bytes to `path` atomically.
FileError replace_file(const std::string& path, const void* data, std::size_t size);

// Read the whole file into buffer[0..capacity); `size` gets its length.
// kNotFound if there is no such file, kTooLarge if it does not fit.
FileError read_file(const std::string& path, unsigned char* buffer, std::size_t capacity, std::size_t& size);

// "step: strerror" for messages.
std::string describe(const FileError& e);

}  // namespace ilc::hal::storage
