// What the learned-state codec (learned_state_codec.hpp) reports. Decoding
// names the first thing that is wrong, in the order the decoder checks it:
// the encoding's framing (truncated, trailing bytes, magic, CRC), then the
// header fields that must match the receiving controller (version, scalar
// type, kernel, n, m, L, K, trajectory length, parameters, model), then the
// content (a value that is not finite, a weight outside the model's bounds, a
// training counter out of range). A status other than kOk leaves the
// destination unchanged, bit for bit.
#pragma once

#include <cstdint>

namespace ilc {

enum class LearnedStateStatus : std::uint8_t {
  kOk = 0,
  // framing: the bytes are not one whole, intact encoding
  kTruncated,        // fewer bytes than the header or than its total size says
  kTrailingBytes,    // more bytes than the header's total size says
  kBadMagic,         // not a learned-state encoding at all
  kCrcMismatch,      // the CRC-32 over everything does not match: corrupt
  // header fields: a whole, intact encoding of another controller's state
  kVersionMismatch,  // another format version
  kScalarMismatch,   // float in the file, double here (or the other way round)
  kKernelMismatch,   // another learning kernel (per-element kernel state count)
  kNMismatch,        // another n (features)
  kMMismatch,        // another m (joints)
  kLMismatch,        // another basis length L
  kKMismatch,        // another table size K
  kLengthMismatch,   // another trajectory length (samples)
  kParamsMismatch,   // other controller parameters (params_hash)
  kModelMismatch,    // another desired trajectory or other bounds (tables_hash)
  // content: intact and matching, but not a state the controller can be in
  kNonFiniteContent,    // a weight or kernel state is NaN or Inf
  kOutsideBounds,       // a weight lies outside the model's bounds of its row
  kOutOfRangeContent,   // segment end, trial count, next sample or a flag out of range
  // encoding / decoding preconditions
  kBufferTooSmall,   // encode: the caller's buffer is smaller than encoded_size()
  kNotIdle,          // in a trial: state is only saved and loaded between trials
  kNotBound,         // encode: the data is not bound to this model (another length)
};

// The header field a mismatch status names ("" for the other statuses).
constexpr const char* field_name(LearnedStateStatus s) noexcept {
  switch (s) {
    case LearnedStateStatus::kBadMagic: return "magic";
    case LearnedStateStatus::kVersionMismatch: return "version";
    case LearnedStateStatus::kScalarMismatch: return "scalar";
    case LearnedStateStatus::kKernelMismatch: return "kernel";
    case LearnedStateStatus::kNMismatch: return "n";
    case LearnedStateStatus::kMMismatch: return "m";
    case LearnedStateStatus::kLMismatch: return "L";
    case LearnedStateStatus::kKMismatch: return "K";
    case LearnedStateStatus::kLengthMismatch: return "length";
    case LearnedStateStatus::kParamsMismatch: return "params";
    case LearnedStateStatus::kModelMismatch: return "model";
    default: return "";
  }
}

// A short, stable, human-readable description (no I/O here: the caller prints it).
constexpr const char* to_string(LearnedStateStatus s) noexcept {
  switch (s) {
    case LearnedStateStatus::kOk: return "ok";
    case LearnedStateStatus::kTruncated: return "truncated";
    case LearnedStateStatus::kTrailingBytes: return "longer than its header says (trailing bytes)";
    case LearnedStateStatus::kBadMagic: return "not a learned-state file (magic)";
    case LearnedStateStatus::kCrcMismatch: return "corrupt (CRC-32 mismatch)";
    case LearnedStateStatus::kVersionMismatch: return "another format version";
    case LearnedStateStatus::kScalarMismatch: return "another scalar type (float/double)";
    case LearnedStateStatus::kKernelMismatch: return "another learning kernel";
    case LearnedStateStatus::kNMismatch: return "another n (features)";
    case LearnedStateStatus::kMMismatch: return "another m (joints)";
    case LearnedStateStatus::kLMismatch: return "another basis length L";
    case LearnedStateStatus::kKMismatch: return "another table size K";
    case LearnedStateStatus::kLengthMismatch: return "another trajectory length";
    case LearnedStateStatus::kParamsMismatch: return "other controller parameters";
    case LearnedStateStatus::kModelMismatch: return "another desired trajectory or other bounds";
    case LearnedStateStatus::kNonFiniteContent: return "a learned value is not finite";
    case LearnedStateStatus::kOutsideBounds: return "a learned weight is outside its bounds";
    case LearnedStateStatus::kOutOfRangeContent: return "a training counter is out of range";
    case LearnedStateStatus::kBufferTooSmall: return "buffer too small";
    case LearnedStateStatus::kNotIdle: return "not between trials";
    case LearnedStateStatus::kNotBound: return "the data is not bound to this model";
  }
  return "unknown";
}

}  // namespace ilc
