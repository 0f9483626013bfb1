// A single-producer / single-consumer lock-free ring buffer of fixed capacity
// with the OVERWRITE-OLDEST policy: push() always succeeds; when the consumer
// has fallen behind by more than Capacity records, the oldest unread ones are
// overwritten and the consumer counts them as lost. Use it when the latest
// records matter more than the oldest (a live monitor); spsc_ring.hpp keeps
// the oldest instead.
//
// Why a per-slot sequence stamp (a seqlock per slot): with overwriting, the
// producer may rewrite the very slot the consumer is copying. With a plain T
// payload that would be a data race (undefined behaviour, and a torn record).
// Here every slot holds its payload as 32-bit atomic words plus a stamp:
//   producer:  stamp = 2s+1 (odd: being written); release fence;
//              words (relaxed); stamp = 2s+2 (release)      for record s
//   consumer:  s1 = stamp (acquire); words (relaxed); acquire fence;
//              s2 = stamp; the copy is record r iff s1 == s2 == 2r+2
// (the fence pairing is the standard seqlock argument: if the consumer read
// any word of a later write, it must also see that write's odd stamp).
// Nothing is ever locked and nobody waits: a consumer that loses a race skips
// the record and counts it. Relaxed 32-bit atomic stores are plain stores on
// Cortex-M, x86-64 and aarch64, so the producer's cost is a copy.
//
// Stamps are 32-bit: a record and the one 2^31 pushes later share a stamp.
// The consumer would have to be preempted in the middle of one copy for 2^31
// pushes (24 days at 1 kHz) for that to matter.
//
// Contract: exactly one thread calls push(), exactly one calls pop().
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "ilc/loop/spsc_ring.hpp"

namespace ilc::loop {

template <typename T, std::uint32_t Capacity>
class OverwritingSpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two >= 2");
  static_assert(Capacity <= (1u << 30), "Capacity must leave the 32-bit stamp arithmetic unambiguous");
  static_assert(std::is_trivially_copyable_v<T>, "records are copied word by word");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the ring needs lock-free 32-bit atomics");

 public:
  using value_type = T;
  static constexpr std::uint32_t capacity() noexcept { return Capacity; }
  // A consumer that keeps losing races gives up after this many records per
  // pop() call (bounded work on the consumer side too).
  static constexpr int kMaxSkipsPerPop = 4;

  // Producer side: never fails, never waits.
  void push(const T& value) noexcept {
    std::uint32_t words[kWords] = {};
    std::memcpy(words, &value, sizeof(T));
    const std::uint32_t seq = head_.load(std::memory_order_relaxed);
    Slot& slot = slots_[seq & kMask];
    slot.stamp.store(2u * seq + 1u, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) slot.words[i].store(words[i], std::memory_order_relaxed);
    slot.stamp.store(2u * seq + 2u, std::memory_order_release);
    head_.store(seq + 1u, std::memory_order_release);
  }

  // Consumer side. Returns false when nothing (intact) is left to read.
  bool pop(T& out) noexcept {
    std::uint32_t next = read_.load(std::memory_order_relaxed);
    std::uint32_t lost = 0;
    bool got = false;
    for (int attempt = 0; attempt < kMaxSkipsPerPop && !got; ++attempt) {
      const std::uint32_t head = head_.load(std::memory_order_acquire);
      if (head == next) break;
      if (head - next > Capacity) {  // lapped: the oldest unread records are gone
        lost += head - next - Capacity;
        next = head - Capacity;
      }
      const Slot& slot = slots_[next & kMask];
      std::uint32_t words[kWords];
      const std::uint32_t s1 = slot.stamp.load(std::memory_order_acquire);
      for (std::size_t i = 0; i < kWords; ++i) words[i] = slot.words[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      const std::uint32_t s2 = slot.stamp.load(std::memory_order_relaxed);
      if (s1 == s2 && s1 == 2u * next + 2u) {
        std::memcpy(&out, words, sizeof(T));
        got = true;
      } else {
        ++lost;  // overwritten while we copied it
      }
      ++next;
    }
    read_.store(next, std::memory_order_release);
    if (lost != 0) overwritten_.store(overwritten_.load(std::memory_order_relaxed) + lost, std::memory_order_relaxed);
    return got;
  }

  // Records lost to overwriting, as counted by the consumer so far (wraps).
  std::uint32_t dropped() const noexcept { return overwritten_.load(std::memory_order_relaxed); }
  std::uint32_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }
  // Unread records (at most Capacity of them can still be read).
  std::uint32_t size() const noexcept {
    const std::uint32_t n = head_.load(std::memory_order_acquire) - read_.load(std::memory_order_acquire);
    return n > Capacity ? Capacity : n;
  }
  bool empty() const noexcept { return size() == 0; }

 private:
  static constexpr std::uint32_t kMask = Capacity - 1;
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint32_t) - 1) / sizeof(std::uint32_t);
  struct Slot {
    std::atomic<std::uint32_t> stamp{0};  // 0: never written (no record has stamp 0)
    std::array<std::atomic<std::uint32_t>, kWords> words{};
  };
  alignas(kRingIndexAlignment) std::atomic<std::uint32_t> head_{0};
  alignas(kRingIndexAlignment) std::atomic<std::uint32_t> read_{0};
  std::atomic<std::uint32_t> overwritten_{0};
  alignas(kRingIndexAlignment) std::array<Slot, Capacity> slots_{};
};

}  // namespace ilc::loop
