// Status codes returned by every fallible operation of core/.
//
// core/ never throws. Every function that can reject its input returns a
// Status; when it is not Status::kOk the object it was called on is left
// bit-for-bit unchanged (the tests hash the state bytes to prove it).
#pragma once

#include <cstdint>

namespace ilc {

enum class Status : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,        // a measurement contained NaN or Inf
  kSampleOutOfRange,      // sample index < 0 or >= the trajectory length
  kSampleOutsideSegment,  // sample index beyond the segment being trained
  kOutOfOrder,            // call sequence broken: step without begin_trial, skipped sample, ...
  kInvalidParameter,      // a parameter is NaN/Inf or outside its documented range
  kBoundsInverted,        // a bound with min > max, a NaN bound, min = +Inf or max = -Inf (parameter_bounds.hpp)
  kOutsideBounds,         // a value given for a bounded parameter lies outside its bounds
  kRankDeficient,         // the estimated input matrix has no usable inverse (see least_norm_solver.hpp)
  kNotReady,              // the model is incomplete (e.g. desired trajectory not fully set)
  kOutOfRange,            // a finite value beyond the documented magnitude limit (magnitude_limit.hpp)
  kOverflow,              // the step's arithmetic overflowed (a learned row or estimate would not be finite)
  kUnboundedElement,      // a bound on a row element the bound pattern leaves unbounded (bound_pattern.hpp)
};

// A short, stable, human-readable name (no I/O here: the caller prints it).
constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNonFiniteInput: return "non-finite input";
    case Status::kSampleOutOfRange: return "sample index out of range";
    case Status::kSampleOutsideSegment: return "sample index outside the trained segment";
    case Status::kOutOfOrder: return "call out of order";
    case Status::kInvalidParameter: return "invalid parameter";
    case Status::kBoundsInverted: return "bounds inverted (min > max), NaN, or infinite on the wrong side";
    case Status::kOutsideBounds: return "value outside its bounds";
    case Status::kRankDeficient: return "input-matrix estimate is rank deficient";
    case Status::kNotReady: return "model not ready";
    case Status::kOutOfRange: return "value beyond the magnitude limit";
    case Status::kOverflow: return "arithmetic overflow (the learned values would not be finite)";
    case Status::kUnboundedElement: return "bound on an element the bound pattern does not store";
  }
  return "unknown status";
}

constexpr bool ok(Status s) noexcept { return s == Status::kOk; }

}  // namespace ilc
