// A single-producer / single-consumer lock-free ring buffer of fixed capacity
// with the DROP-NEWEST policy: when the ring is full, push() refuses the new
// record and counts it. The real-time loop is the producer (it must never
// wait), a non-real-time thread drains it (the consumer).
//
// Why this shape (Lamport's queue with C++11 atomics):
// - two 32-bit indices that only grow (wrapping modulo 2^32); head_ is written
//   by the producer only, tail_ by the consumer only, so neither side ever
//   waits for the other and no read-modify-write instruction is needed
//   (Cortex-M0 has none; M3/M4 would need LDREX/STREX loops);
// - the payload is written before head_ is published with release semantics
//   and read after head_ is loaded with acquire semantics, so the consumer
//   never sees a half-written record; symmetrically for the slot reuse;
// - Capacity is a power of two so that "index mod Capacity" is a mask and the
//   wrap of the 32-bit counters is harmless (2^32 is a multiple of Capacity);
// - std::atomic<std::uint32_t> is lock-free on every target of the project
//   (checked below); 64-bit atomics are not on Cortex-M.
// Drop-newest keeps the oldest records, which is what a post-mortem wants
// (what led up to the problem). For "keep the latest", see
// overwriting_spsc_ring.hpp.
//
// Contract: exactly one thread calls push(), exactly one (other or same)
// thread calls pop(). size() and dropped() may be read from anywhere.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace ilc::loop {

// Producer and consumer indices live on separate cache lines on hosted
// targets (no false sharing between the two threads).
inline constexpr std::size_t kRingIndexAlignment = 64;

template <typename T, std::uint32_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two >= 2");
  static_assert(Capacity <= (1u << 31), "Capacity must leave the 32-bit index arithmetic unambiguous");
  static_assert(std::is_trivially_copyable_v<T>, "records are copied by value in the real-time path");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the ring needs lock-free 32-bit atomics");

 public:
  using value_type = T;
  static constexpr std::uint32_t capacity() noexcept { return Capacity; }

  // Producer side. Returns false (and counts a drop) when the ring is full.
  bool push(const T& value) noexcept {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail == Capacity) {
      // Only the producer writes dropped_: a load + store, not a locked RMW.
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & kMask] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Returns false when the ring is empty (out untouched).
  bool pop(T& out) noexcept {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    if (head == tail) return false;
    out = slots_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Records waiting (a snapshot; exact when called by producer or consumer
  // while the other side is idle).
  std::uint32_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  bool empty() const noexcept { return size() == 0; }

  // Records refused because the ring was full (wraps after 2^32).
  std::uint32_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // Records accepted so far (wraps after 2^32).
  std::uint32_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }

 private:
  static constexpr std::uint32_t kMask = Capacity - 1;
  alignas(kRingIndexAlignment) std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> dropped_{0};
  alignas(kRingIndexAlignment) std::atomic<std::uint32_t> tail_{0};
  alignas(kRingIndexAlignment) std::array<T, Capacity> slots_{};
};

}  // namespace ilc::loop
