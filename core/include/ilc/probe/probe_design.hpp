// The joint offsets a Jacobian probe visits around a pose: a two-level design
// in the M joints, each pose a vector of signs s_p (q = q_c + delta s_p).
//
//   kFractionalFactorial  2^(6-2) for six joints: joints 1-4 take all 16 sign
//                         combinations, joint 5 = 1 x 2 x 3 and joint 6 =
//                         2 x 3 x 4 (a resolution IV design: no main effect is
//                         aliased with a two-joint interaction, so the
//                         curvature of the image map does not bias the
//                         Jacobian to second order). Every pose moves all six
//                         joints, so each column is estimated from all 16
//                         poses: for the same frames it has 16 / 2 = 8 times
//                         the information of one joint at a time in each
//                         column. Visited in Gray order of joints 1-4 (one of
//                         them flips from pose to pose, with 5 and 6 as their
//                         products say), so every move is short.
//   kFractionalFactorial8 2^(6-3) for six joints: joints 1-3 take all 8 sign
//                         combinations, 4 = 1 x 2, 5 = 1 x 3, 6 = 2 x 3 (a
//                         resolution III design: a main effect is aliased with
//                         two-joint interactions, so curvature biases J at
//                         first order in delta). Half the poses, so half the
//                         moves for the same frames (twice as many per pose).
//   kOneAtATime           +delta, -delta for each joint in turn (2 M poses):
//                         the classic finite-difference probe, kept for
//                         comparison and as the first waypoint's small pilot.
//
// Both are balanced (every column sums to zero) and orthogonal (s_i . s_j = 0
// for i != j), so the least-squares fit (jacobian_regression.hpp) separates
// the joints exactly when the poses are reached as planned.
#pragma once

#include <array>
#include <cstdint>

namespace ilc::probe {

enum class DesignKind : std::uint8_t { kFractionalFactorial, kFractionalFactorial8, kOneAtATime };

constexpr const char* to_string(DesignKind d) noexcept {
  switch (d) {
    case DesignKind::kFractionalFactorial: return "fractional-factorial";
    case DesignKind::kFractionalFactorial8: return "fractional-factorial-8";
    case DesignKind::kOneAtATime: return "one-at-a-time";
  }
  return "unknown";
}

template <int M>
struct ProbeDesign {
  static constexpr int kMaxPoses = 2 * M > 16 ? 2 * M : 16;
  int poses = 0;
  std::array<std::array<std::int8_t, M>, kMaxPoses> signs{};

  static constexpr ProbeDesign make(DesignKind kind) noexcept {
    ProbeDesign d;
    if constexpr (M == 6) {
      if (kind == DesignKind::kFractionalFactorial) {  // 1-4 free, 5 = 1 x 2 x 3, 6 = 2 x 3 x 4
        d.poses = 16;
        for (int g = 0; g < 16; ++g) {
          std::int8_t s[6] = {};
          base_levels(g, 4, s);
          s[4] = static_cast<std::int8_t>(s[0] * s[1] * s[2]);
          s[5] = static_cast<std::int8_t>(s[1] * s[2] * s[3]);
          d.set_pose(g, s);
        }
        return d;
      }
      if (kind == DesignKind::kFractionalFactorial8) {  // 1-3 free, 4 = 1 x 2, 5 = 1 x 3, 6 = 2 x 3
        d.poses = 8;
        for (int g = 0; g < 8; ++g) {
          std::int8_t s[6] = {};
          base_levels(g, 3, s);
          s[3] = static_cast<std::int8_t>(s[0] * s[1]);
          s[4] = static_cast<std::int8_t>(s[0] * s[2]);
          s[5] = static_cast<std::int8_t>(s[1] * s[2]);
          d.set_pose(g, s);
        }
        return d;
      }
    }
    // One joint at a time (also the fallback for M != 6).
    d.poses = 2 * M;
    for (int j = 0; j < M; ++j) {
      d.signs[static_cast<std::size_t>(2 * j)][static_cast<std::size_t>(j)] = 1;
      d.signs[static_cast<std::size_t>(2 * j + 1)][static_cast<std::size_t>(j)] = -1;
    }
    return d;
  }

 private:
  // The levels of the design's `base` free joints at pose g: the reflected
  // Gray code of g, so that one of them flips from pose to pose.
  static constexpr void base_levels(int g, int base, std::int8_t* s) noexcept {
    const int b = g ^ (g >> 1);
    for (int j = 0; j < base; ++j) s[j] = ((b >> (base - 1 - j)) & 1) != 0 ? std::int8_t(1) : std::int8_t(-1);
  }
  constexpr void set_pose(int g, const std::int8_t* s) noexcept {
    for (int j = 0; j < M; ++j) signs[static_cast<std::size_t>(g)][static_cast<std::size_t>(j)] = s[j];
  }
};

}  // namespace ilc::probe
