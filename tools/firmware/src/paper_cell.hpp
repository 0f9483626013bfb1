// The in-image cell of the Cortex-M7 image (firmware_m7_experiment.cpp), written so that the
// compiler can evaluate it: the model the image keeps in flash (paper_model.hpp) is the
// demonstration recorded by playing the teacher through this cell, computed at compile time.
//
// It is the direct plant and teacher the Cortex-M4 example used before it ran over the CANopen
// master (now sim::PolynomialServoPlant behind the in-image bus):
//   x(k+1) = x(k) + tau J(t_k) u(k),   J(t) = (1 + 0.08 t/s) J_a + t J_b,
// with J u summed as Eigen sums a fixed 8 x 6 matrix times a vector (pairwise halves over the
// six products: the coefficient-based product) and the teacher's velocities as polynomials in
// s = t / T. tests/firmware checks the M7 image's output against the same experiment on a
// model that the same builder made at run time (firmware_m7_matches_runtime_model): equal bits
// mean the compile-time model is the run-time one.
//
// Plain arrays only (Eigen's types are not usable in constant expressions); J is column-major
// like Eigen's: J(i, j) = J[j * 8 + i].
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace ilc::firmware::cell {

inline constexpr int kN = 8;         // 4 image points
inline constexpr int kM = 6;         // joints
inline constexpr float kTau = 0.02f;  // sample period, s

using Features = std::array<float, kN>;
using Joints = std::array<float, kM>;
using Jacobian = std::array<float, kN * kM>;

// |v| as std::fabs computes it (the sign bit cleared), usable at compile time.
constexpr float magnitude(float v) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(v) & 0x7FFFFFFFU); }

constexpr float at(const Jacobian& J, int i, int j) { return J[static_cast<std::size_t>(j * kN + i)]; }

constexpr Jacobian jacobian(int k) {
  const float t = static_cast<float>(k) * kTau;
  const float scale = 1.0f + 0.08f * t;
  Jacobian J{};
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kM; ++j) {
      const float pattern = static_cast<float>((3 * i + 5 * j + 2) % 7 - 3) / 3.0f;  // in [-1, 1]
      float a = 0.0f;
      if (i < kM) {
        a = (i == j ? 1.0f : 0.0f) + 0.15f * pattern;
      } else {
        a = 0.2f + 0.6f * pattern;
      }
      float b = 0.0f;
      if (i >= kM) b = 0.0005f * static_cast<float>((i + 2 * j) % 5 - 2);
      J[static_cast<std::size_t>(j * kN + i)] = scale * (0.01f * a) + t * b;
    }
  }
  return J;
}

constexpr Features advance(int k, const Features& x, const Joints& u) {
  const Jacobian J = jacobian(k);
  Features next{};
  for (int i = 0; i < kN; ++i) {
    float p[kM];
    for (int j = 0; j < kM; ++j) p[j] = at(J, i, j) * u[static_cast<std::size_t>(j)];
    const float dx = (p[0] + (p[1] + p[2])) + (p[3] + (p[4] + p[5]));  // pairwise halves of six
    next[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)] + kTau * dx;
  }
  return next;
}

// Image coordinates of 4 cube corners at the start: a 2 cm square around the optical axis.
constexpr Features start() { return {-0.010f, -0.010f, 0.010f, -0.010f, 0.010f, 0.010f, -0.010f, 0.010f}; }

// The teacher's joint velocities (a minimum-jerk displacement plus a zero-mean lateral term).
constexpr Joints teacher_velocity(int k, int samples) {
  constexpr float mean_speed[kM] = {0.20f, -0.15f, 0.10f, 0.25f, -0.10f, 0.05f};  // rad/s
  constexpr float lateral[kM] = {0.05f, 0.08f, -0.06f, 0.02f, 0.07f, -0.04f};     // rad/s
  const float s = static_cast<float>(k) / static_cast<float>(samples - 1);
  const float bell = 30.0f * s * s * (1.0f - s) * (1.0f - s);
  const float odd = 2.0f * bell * (1.0f - 2.0f * s);
  Joints u{};
  for (int j = 0; j < kM; ++j) u[static_cast<std::size_t>(j)] = mean_speed[j] * bell + lateral[j] * odd;
  return u;
}

}  // namespace ilc::firmware::cell
