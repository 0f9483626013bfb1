// Learning gains that decrease while a row repeats (noise-robust learning).
//
// With a constant gain, every trial learns that trial's measurement noise into
// the table and the error settles at a floor that grows with gain x noise. A
// gain that falls like 1/n over the n trials a row has learned in makes each
// row's estimate an average over its trials (a stochastic-approximation
// schedule, as in Saab's decreasing-gain ILC), so the noise it holds falls
// with the number of trials instead of staying at the constant-gain floor:
//
//   factor(n) = 1 / (1 + decay * n),   n = trials row k has learned in
//
// decay = 0 gives factor 1 (the paper's constant kernels). The count n is
// reset when the row is initialised anew (set_row_weights, or the
// generalisation of a segment extension), so new rows learn at full gain.
#pragma once

namespace ilc {

template <typename S>
constexpr S decreasing_gain_factor(S decay, int trials_learned) noexcept {
  if (!(decay > S(0))) return S(1);
  return S(1) / (S(1) + decay * S(trials_learned));
}

}  // namespace ilc
