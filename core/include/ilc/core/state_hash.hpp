// FNV-1a 64-bit hash of raw bytes: the determinism tests compare hashes of
// the tables' bytes (the tables have no padding, see local_network_table.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ilc {

constexpr std::uint64_t kFnv1a64Offset = 1469598103934665603ull;

inline std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = kFnv1a64Offset) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace ilc
