// What the controller remembers of the last few samples of the current trial:
// for each sample j, the command u(j), the basis vector phi(j) and the
// nominal image velocity w(j) = G_hat(j) u_c(j) of the command's correction
// part (the K e and one-step-ahead terms, see ilc_controller.hpp).
//
// Why: with a loop delay of d samples (camera latency, the CANopen cycle) the
// error measured at sample k is the first one that shows the command of
// sample k-1-d. Delay-aware learning updates row k-d at sample k and needs
// phi(k-d) and u(k-d-1); the in-flight predictor needs w(k-1) .. w(k-d); the
// closed-loop learning signal needs w(k-1-d). All are at most kCapacity - 1
// samples old, so a fixed ring indexed by the sample number suffices.
//
// Fixed capacity, no heap. Entries older than the trial's first sample read
// as zero (nothing was commanded before the trial started).
#pragma once

#include <array>
#include <cstddef>

#include "ilc/core/types.hpp"

namespace ilc {

template <typename S, int N, int M, int L, int Capacity>
class SampleHistory {
 public:
  static_assert(Capacity >= 2, "the history must hold at least two samples");
  static constexpr int kCapacity = Capacity;

  SampleHistory() noexcept { clear(); }

  // Forget everything (start of a trial); every entry reads as zero.
  void clear() noexcept {
    for (Entry& e : ring_) {
      e.command.setZero();
      e.phi.setZero();
      e.correction_velocity.setZero();
    }
    newest_ = -1;
  }

  // Record sample j. Samples are pushed in order 0, 1, 2, ... within a trial.
  void push(int j, const Vec<S, M>& command, const Vec<S, L>& phi, const Vec<S, N>& correction_velocity) noexcept {
    Entry& e = ring_[slot(j)];
    e.command = command;
    e.phi = phi;
    e.correction_velocity = correction_velocity;
    newest_ = j;
  }

  // Sample j's records; zero for j < 0 (before the trial). The caller keeps j
  // within the last kCapacity pushed samples.
  Vec<S, M> command(int j) const noexcept { return j < 0 ? Vec<S, M>::Zero() : Vec<S, M>(ring_[slot(j)].command); }
  Vec<S, L> phi(int j) const noexcept { return j < 0 ? Vec<S, L>::Zero() : Vec<S, L>(ring_[slot(j)].phi); }
  Vec<S, N> correction_velocity(int j) const noexcept {
    return j < 0 ? Vec<S, N>::Zero() : Vec<S, N>(ring_[slot(j)].correction_velocity);
  }

  int newest() const noexcept { return newest_; }

  // The bytes of the ring (for state hashes).
  const void* bytes() const noexcept { return ring_.data(); }
  static constexpr std::size_t size_bytes() noexcept { return sizeof(Entry) * Capacity; }

 private:
  struct Entry {
    Vec<S, M> command;
    Vec<S, L> phi;
    Vec<S, N> correction_velocity;
  };
  static constexpr std::size_t slot(int j) noexcept { return static_cast<std::size_t>(j % Capacity); }

  std::array<Entry, Capacity> ring_{};
  int newest_ = -1;
};

}  // namespace ilc
