// The learned state of an ILC-NN controller in a file, persisted the way the
// product does it (app/src/learned_state_file.cpp): after every
// completed trial the controller's learned-state encoding (core's
// learned_state_codec.hpp: header with sizes and hashes, table, kernel and
// segment state, CRC-32) replaces the file atomically
// (hal/storage/atomic_file_store.hpp: temporary file, fsync, rename,
// directory fsync); intact means the codec's own checks accept it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ilc/core/learned_state_codec.hpp"
#include "ilc/core/learned_state_status.hpp"
#include "ilc/hal/storage/atomic_file_store.hpp"

namespace ilc::test {

template <typename Controller>
std::vector<unsigned char> learned_state_bytes(const Controller& c) {
  std::vector<unsigned char> out(Controller::learned_state_size());
  std::size_t size = 0;
  if (c.save_learned_state(out.data(), out.size(), size) != LearnedStateStatus::kOk) size = 0;
  out.resize(size);
  return out;
}

// Replaces `path` with `bytes` (atomically). The error of the failing step, if any.
inline hal::storage::FileError write_learned_state(const std::vector<unsigned char>& bytes, const std::string& path) {
  return hal::storage::replace_file(path, bytes.data(), bytes.size());
}

template <typename Controller>
hal::storage::FileError save_learned_state(const Controller& c, const std::string& path) {
  return write_learned_state(learned_state_bytes(c), path);
}

// The codec accepts `b` for `c`'s model: whole, CRC-32 intact, the same sizes,
// parameters and model, finite content inside the bounds.
template <typename Controller>
bool learned_state_intact(const Controller& c, const std::vector<unsigned char>& b) {
  return LearnedStateCodec<typename Controller::Model>::validate(c.model(), b.data(), b.size()) ==
         LearnedStateStatus::kOk;
}

// The whole file ({} with `error` set if it cannot be read).
inline std::vector<unsigned char> read_learned_state(const std::string& path, hal::storage::FileError& error,
                                                     std::size_t capacity = std::size_t{64} << 20) {
  std::vector<unsigned char> buf(capacity);
  std::size_t n = 0;
  error = hal::storage::read_file(path, buf.data(), buf.size(), n);
  buf.resize(error.status == hal::storage::StoreStatus::kOk ? n : 0);
  return buf;
}

}  // namespace ilc::test
