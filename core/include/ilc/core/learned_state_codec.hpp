// The persisted learned state of the ILC neural-network controller: an
// IlcData (ilc_data.hpp) written into, and read back from, a caller's buffer.
// No heap, no I/O, no exceptions; the bytes go through the endian-explicit
// streams of byte_stream.hpp, so a state written on one target reads back bit
// for bit on another. Where the bytes go (a file replaced atomically, an A/B
// flash slot) is hal/storage's business.
//
// What is stored is everything of the data that a later trial reads, taken
// between trials (the only time a state is saved or loaded):
//   - the table: K rows of weights and per-element kernel state, in sample order;
//   - the segmented-training bookkeeping: segment end, trial count, the last
//     trial's next sample (state_hash covers it) and trajectory-complete;
//   - per row: the trials it has learned in (the decreasing-gain schedule).
// Not stored, because end_trial() clears it and an idle data object's is
// always zero: u(k-1), e_delta(k-1), the sample history, the last learned
// row. So a decoded data object has the saved one's state_hash(), and
// training on from it is training on from the saved one, bit for bit.
//
// Format version 1, little-endian, no padding (docs/persistence.md):
//   offset  size  field
//        0     4  magic 0x53434C49 ("ILCS" in file order)
//        4     4  total size of the encoding in bytes, this CRC included
//        8     2  format version (1)
//       10     1  scalar size: 4 float, 8 double
//       11     1  kernel state per element (0 constant, 1 first-order kernel)
//       12     4  n (features)        16  4  m (joints)
//       20     4  L (basis length)    24  4  K (table rows)
//       28     4  trajectory length (samples)
//       32     8  parameters hash (IlcModel::params_hash)
//       40     8  model hash: desired trajectory and bounds (IlcModel::tables_hash)
//       48     4  segment end (int32)  52  4  trials (int32)
//       56     4  next sample (int32)  60  1  trajectory complete (0/1)
//       61     3  reserved, zero
//       64  K*R*s the rows, R = kWeights * (1 + kernel state) scalars of s bytes each
//        .   K*2  per row: trials learned in (uint16)
//    end-4     4  CRC-32 (crc32.hpp) of every byte before it
// encoded_size() gives the total at compile time, for sizing buffers.
//
// Decoding checks, in this order, and names the first failure
// (learned_state_status.hpp): the length against the header's total size
// (truncated / trailing bytes), the magic, the CRC, then each header field
// against the receiving model (version, scalar, kernel, n, m, L, K, length,
// params, model), then the content (finite values, weights inside the
// model's bounds, counters in range). Framing and CRC come before the fields
// so that a damaged file is reported as damaged, not as another
// configuration; a CRC-32 detects every single-bit error and every burst of
// up to 32 bits. Only then is anything written: a validation pass over the
// whole buffer, then a commit pass (no second copy of the megabyte-sized
// table anywhere), so a rejected load leaves the data bit for bit unchanged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "ilc/core/byte_stream.hpp"
#include "ilc/core/crc32.hpp"
#include "ilc/core/finite.hpp"
#include "ilc/core/ilc_data.hpp"
#include "ilc/core/learned_state_status.hpp"

namespace ilc {

template <typename Model>
struct LearnedStateCodec {
  using S = typename Model::Scalar;
  using Data = IlcData<Model>;
  using Table = typename Data::Table;
  using Training = typename Data::Training;
  static constexpr int kN = Model::kN;
  static constexpr int kM = Model::kM;
  static constexpr int kL = Model::kL;
  static constexpr int kK = Model::kK;
  static constexpr int kWeights = Table::kWeights;
  static constexpr int kKernelState = Table::kKernelState;
  static constexpr int kRowScalars = Table::kRowScalars;

  static constexpr std::uint32_t kMagic = 0x53434C49u;  // bytes 'I' 'L' 'C' 'S'
  static constexpr std::uint16_t kVersion = 1;
  static constexpr std::size_t kHeaderBytes = 48;
  static constexpr std::size_t kTrainingBytes = 16;
  static constexpr std::size_t kRowsBytes = static_cast<std::size_t>(kK) * kRowScalars * sizeof(S);
  static constexpr std::size_t kRowCountBytes = static_cast<std::size_t>(kK) * sizeof(std::uint16_t);
  static constexpr std::size_t kCrcBytes = 4;
  static constexpr std::size_t kEncodedSize = kHeaderBytes + kTrainingBytes + kRowsBytes + kRowCountBytes + kCrcBytes;
  static_assert(kEncodedSize <= 0xFFFFFFFFu, "the total size is a 32-bit field");

  static constexpr std::size_t encoded_size() noexcept { return kEncodedSize; }

  // Writes the data's learned state into buffer[0 .. encoded_size()); `size`
  // gets encoded_size(). Between trials only (kNotIdle), with the data bound
  // to `model` (kNotBound); kBufferTooSmall if capacity < encoded_size().
  // On a rejection nothing is written.
  static LearnedStateStatus encode(const Model& model, const Data& d, unsigned char* buffer, std::size_t capacity,
                                   std::size_t& size) noexcept {
    if (d.training_.phase() != Training::Phase::kIdle) return LearnedStateStatus::kNotIdle;
    if (d.training_.length() != model.length()) return LearnedStateStatus::kNotBound;
    if (capacity < kEncodedSize) return LearnedStateStatus::kBufferTooSmall;
    ByteWriter w(buffer, capacity);
    w.u32(kMagic);
    w.u32(static_cast<std::uint32_t>(kEncodedSize));
    w.u16(kVersion);
    w.u8(static_cast<std::uint8_t>(sizeof(S)));
    w.u8(static_cast<std::uint8_t>(kKernelState));
    w.u32(static_cast<std::uint32_t>(kN));
    w.u32(static_cast<std::uint32_t>(kM));
    w.u32(static_cast<std::uint32_t>(kL));
    w.u32(static_cast<std::uint32_t>(kK));
    w.u32(static_cast<std::uint32_t>(model.length()));
    w.u64(model.params_hash());
    w.u64(model.tables_hash());
    const Training& t = d.training_;
    w.i32(t.segment_end());
    w.i32(t.trials());
    w.i32(t.next_sample());
    w.u8(t.trajectory_complete() ? 1 : 0);
    w.u8(0);
    w.u8(0);
    w.u8(0);
    for (int k = 0; k < kK; ++k) {
      const S* row = d.table_.row(k);
      for (int i = 0; i < kRowScalars; ++i) w.scalar<S>(row[i]);
    }
    for (int k = 0; k < kK; ++k) w.u16(d.trials_learned_[static_cast<std::size_t>(k)]);
    w.u32(crc32(buffer, kEncodedSize - kCrcBytes));
    size = w.size();
    return w.failed() ? LearnedStateStatus::kBufferTooSmall : LearnedStateStatus::kOk;
  }

  // Whether buffer[0 .. size) is a state `model`'s data can load (decode()'s
  // checks, nothing written).
  static LearnedStateStatus validate(const Model& model, const unsigned char* buffer, std::size_t size) noexcept {
    if (size < 8) return LearnedStateStatus::kTruncated;
    ByteReader r(buffer, size);
    if (r.u32() != kMagic) return LearnedStateStatus::kBadMagic;
    const std::uint32_t total = r.u32();
    if (size < total || total < kHeaderBytes + kCrcBytes) return LearnedStateStatus::kTruncated;
    if (size > total) return LearnedStateStatus::kTrailingBytes;
    ByteReader crc_field(buffer + total - kCrcBytes, kCrcBytes);
    if (crc_field.u32() != crc32(buffer, total - kCrcBytes)) return LearnedStateStatus::kCrcMismatch;

    if (r.u16() != kVersion) return LearnedStateStatus::kVersionMismatch;
    if (r.u8() != sizeof(S)) return LearnedStateStatus::kScalarMismatch;
    if (r.u8() != kKernelState) return LearnedStateStatus::kKernelMismatch;
    if (r.u32() != static_cast<std::uint32_t>(kN)) return LearnedStateStatus::kNMismatch;
    if (r.u32() != static_cast<std::uint32_t>(kM)) return LearnedStateStatus::kMMismatch;
    if (r.u32() != static_cast<std::uint32_t>(kL)) return LearnedStateStatus::kLMismatch;
    if (r.u32() != static_cast<std::uint32_t>(kK)) return LearnedStateStatus::kKMismatch;
    if (r.u32() != static_cast<std::uint32_t>(model.length())) return LearnedStateStatus::kLengthMismatch;
    if (r.u64() != model.params_hash()) return LearnedStateStatus::kParamsMismatch;
    if (r.u64() != model.tables_hash()) return LearnedStateStatus::kModelMismatch;
    // Every field matched, so the layout is this one; a total that disagrees
    // with it is a forged header (its CRC was made to match).
    if (total < kEncodedSize) return LearnedStateStatus::kTruncated;
    if (total > kEncodedSize) return LearnedStateStatus::kTrailingBytes;

    const int length = model.length();
    const std::int32_t end = r.i32();
    const std::int32_t trials = r.i32();
    const std::int32_t next = r.i32();
    const std::uint8_t complete = r.u8();
    const std::uint8_t reserved[3] = {r.u8(), r.u8(), r.u8()};
    if (end < 0 || end >= length || trials < 0 || next < 0 || next > length || complete > 1 ||
        (complete == 1 && end != length - 1) || reserved[0] != 0 || reserved[1] != 0 || reserved[2] != 0)
      return LearnedStateStatus::kOutOfRangeContent;
    const auto& bounds = model.bounds();
    for (int k = 0; k < kK; ++k) {
      for (int i = 0; i < kRowScalars; ++i) {
        const S v = r.scalar<S>();
        if (!is_finite(v)) return LearnedStateStatus::kNonFiniteContent;
        if (i < kWeights && !(v >= bounds.lower(k, i) && v <= bounds.upper(k, i)))
          return LearnedStateStatus::kOutsideBounds;
      }
    }
    // The per-row counts: every uint16 is a count the data can hold.
    return r.failed() ? LearnedStateStatus::kTruncated : LearnedStateStatus::kOk;
  }

  // Loads buffer[0 .. size) into d and binds d to `model`, after validate()
  // accepted it. Between trials only (kNotIdle). Any status other than kOk
  // leaves d bit for bit unchanged.
  static LearnedStateStatus decode(const Model& model, Data& d, const unsigned char* buffer, std::size_t size) noexcept {
    if (d.training_.phase() != Training::Phase::kIdle) return LearnedStateStatus::kNotIdle;
    const LearnedStateStatus s = validate(model, buffer, size);
    if (s != LearnedStateStatus::kOk) return s;
    // The commit pass: validate() has read every byte below, nothing can fail.
    ByteReader r(buffer + kHeaderBytes, size - kHeaderBytes);
    const int end = r.i32();
    const int trials = r.i32();
    const int next = r.i32();
    const bool complete = r.u8() == 1;
    (void)r.u8();
    (void)r.u8();
    (void)r.u8();
    for (int k = 0; k < kK; ++k) {
      S* row = d.table_.row(k);
      for (int i = 0; i < kRowScalars; ++i) row[i] = r.scalar<S>();
    }
    for (int k = 0; k < kK; ++k) d.trials_learned_[static_cast<std::size_t>(k)] = r.u16();
    d.training_.restore(model.length(), end, trials, complete, next);
    d.clear_trial();
    return LearnedStateStatus::kOk;
  }
};

// --- the free-function form ------------------------------------------------------

// The encoding's size in bytes, at compile time: learned_state_size<Model>().
template <typename Model>
constexpr std::size_t learned_state_size() noexcept {
  return LearnedStateCodec<Model>::encoded_size();
}
template <typename Model>
LearnedStateStatus encode_learned_state(const Model& model, const IlcData<Model>& data, unsigned char* buffer,
                                        std::size_t capacity, std::size_t& size) noexcept {
  return LearnedStateCodec<Model>::encode(model, data, buffer, capacity, size);
}
template <typename Model>
LearnedStateStatus validate_learned_state(const Model& model, const unsigned char* buffer, std::size_t size) noexcept {
  return LearnedStateCodec<Model>::validate(model, buffer, size);
}
template <typename Model>
LearnedStateStatus decode_learned_state(const Model& model, IlcData<Model>& data, const unsigned char* buffer,
                                        std::size_t size) noexcept {
  return LearnedStateCodec<Model>::decode(model, data, buffer, size);
}

}  // namespace ilc
