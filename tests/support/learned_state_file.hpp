// The learned state of an ILC-NN controller in a file, persisted the way the
// product does it: after every completed trial the state's bytes replace the
// file atomically (hal/storage/atomic_file_store.hpp: temporary file, fsync,
// rename, directory fsync).
//
// Until the learned-state codec (core) is in, the bytes are an interim
// format made of what the codec will carry and what identifies it, every
// field little-endian (core/byte_stream.hpp):
//   u32 magic "ILCT", u32 version 1, u32 trials learned, u64 state_hash(),
//   u64 table size n, then the K table rows in sample order (weights and
//   kernel state, each scalar as its IEEE-754 bits), and last the CRC-32
//   (core/crc32.hpp) of everything before it.
// learned_state_bytes() is the one function to replace by the codec's
// encoder; learned_state_intact() by its decoder's checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ilc/core/byte_stream.hpp"
#include "ilc/core/crc32.hpp"
#include "ilc/hal/storage/atomic_file_store.hpp"

namespace ilc::test {

inline constexpr std::uint32_t kLearnedStateMagic = 0x54434C49u;  // "ILCT" little-endian
inline constexpr std::uint32_t kLearnedStateVersion = 1;
inline constexpr std::size_t kLearnedStateHeader = 4 + 4 + 4 + 8 + 8;

template <typename Controller>
std::vector<unsigned char> learned_state_bytes(const Controller& c) {
  using Table = typename Controller::Table;
  using S = typename Controller::Scalar;
  const std::size_t n = Controller::table_bytes();
  std::vector<unsigned char> out(kLearnedStateHeader + n + 4);
  ByteWriter w(out.data(), out.size());
  w.u32(kLearnedStateMagic);
  w.u32(kLearnedStateVersion);
  w.u32(static_cast<std::uint32_t>(c.training().trials()));
  w.u64(c.state_hash());
  w.u64(n);
  for (int k = 0; k < Table::kRows; ++k) {
    const S* row = c.table().row(k);
    for (int i = 0; i < Table::kRowScalars; ++i) w.scalar<S>(row[i]);
  }
  w.u32(crc32(out.data(), w.size()));
  if (w.failed() || w.size() != out.size()) out.clear();  // cannot happen: sized above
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

// Magic, version, the size the header announces and the CRC-32 all agree.
inline bool learned_state_intact(const std::vector<unsigned char>& b) {
  if (b.size() < kLearnedStateHeader + 4) return false;
  ByteReader r(b.data(), b.size());
  const std::uint32_t magic = r.u32();
  const std::uint32_t version = r.u32();
  (void)r.u32();
  (void)r.u64();
  const std::uint64_t n = r.u64();
  if (r.failed() || magic != kLearnedStateMagic || version != kLearnedStateVersion) return false;
  if (n != b.size() - kLearnedStateHeader - 4) return false;
  ByteReader tail(b.data() + b.size() - 4, 4);
  return tail.u32() == crc32(b.data(), b.size() - 4);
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
