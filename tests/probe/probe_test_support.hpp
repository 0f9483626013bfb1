// Shared set-up for the probe tests: seeded Gaussian noise (the same on
// every platform), and a small simulated servo cell for JacobianProbe: 8
// features, a smooth nonlinear map of 6 joints, one period of actuation
// delay, a first-order drive lag, joints reported exactly.
#pragma once

#include <cmath>
#include <cstdint>
#include <array>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "ilc/loop/servo_image.hpp"
#include "ilc/probe/jacobian_probe.hpp"

namespace probe_test {

constexpr int kN = 8;
constexpr int kM = 6;
using Vn = Eigen::Matrix<double, kN, 1>;
using Vm = Eigen::Matrix<double, kM, 1>;
using Jac = Eigen::Matrix<double, kN, kM>;
using Image = ilc::loop::ServoImage<kN, kM>;

// Standard normal numbers: Box-Muller on a 64-bit linear congruential
// sequence (std::normal_distribution is not the same on every library).
struct Gaussian {
  std::uint64_t s;
  bool have_spare = false;
  double spare = 0;
  explicit Gaussian(std::uint64_t seed) : s(seed * 2862933555777941757ull + 3037000493ull) {}
  double uniform() {  // (0, 1)
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(s >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  double next() {
    if (have_spare) {
      have_spare = false;
      return spare;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 6.283185307179586 * uniform();
    spare = r * std::sin(a);
    have_spare = true;
    return r * std::cos(a);
  }
};

// The camera's view of the arm: four points on a 6.4 x 4.8 mm sensor,
//   x(q) = x0 + A (q - q0) + 1/2 [(q - q0)^T H_i (q - q0)]_i,
// A about 1.5 mm/rad per element (a 0.03 rad offset moves a point by a few
// pixels of 10 um), H small enough that J turns by a few per cent over the
// teacher's path. J(q) = A + [(H_i (q - q0))^T]_i exactly.
struct CameraMap {
  Vn x0;
  Vm q0;
  Jac a;
  std::array<Eigen::Matrix<double, kM, kM>, kN> h{};

  CameraMap() {
    x0 << -1.0e-3, -0.8e-3, 1.0e-3, -0.8e-3, 1.0e-3, 0.8e-3, -1.0e-3, 0.8e-3;
    q0 << 0.1, -0.4, 0.8, 0.0, 0.5, -0.2;
    Gaussian g(99);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kM; ++j) a(i, j) = 1.5e-3 * (2.0 * g.uniform() - 1.0);
    for (int i = 0; i < kN; ++i) {
      Eigen::Matrix<double, kM, kM> m;
      for (int r = 0; r < kM; ++r)
        for (int c = 0; c < kM; ++c) m(r, c) = 2e-4 * (2.0 * g.uniform() - 1.0);
      h[static_cast<std::size_t>(i)] = 0.5 * (m + m.transpose());
    }
  }
  Vn features(const Vm& q) const {
    const Vm d = q - q0;
    Vn x = x0 + a * d;
    for (int i = 0; i < kN; ++i) x(i) += 0.5 * d.dot(h[static_cast<std::size_t>(i)] * d);
    return x;
  }
  Jac jacobian(const Vm& q) const {
    const Vm d = q - q0;
    Jac j = a;
    for (int i = 0; i < kN; ++i) j.row(i) += (h[static_cast<std::size_t>(i)] * d).transpose();
    return j;
  }
  // The teacher's joints at t in [0, 5] s: every joint moves by up to 0.24 rad.
  Vm teacher(double t) const {
    Vm q;
    for (int j = 0; j < kM; ++j) q(j) = q0(j) + 0.12 * (std::sin(0.4 * t * (1.0 + 0.15 * j) + 0.3 * j) - std::sin(0.3 * j));
    return q;
  }
};

// The cell: at every cycle the image gets the features of the current joints
// plus seeded Gaussian noise, and the joints exactly; the command written in
// cycle k reaches the drives for the period after the next (one period of
// transport), where a first-order lag (time constant `lag`) follows it;
// `halt` holds zero velocity.
struct ServoCell {
  CameraMap camera;
  double period = 0.02;
  double noise = 1e-6;  // [m], 0.1 px
  double lag = 0.03;    // [s]
  Gaussian gaussian{7};
  Vm q;
  Vm velocity = Vm::Zero();
  Vm in_transit = Vm::Zero();  // the set-point written last cycle
  Image image{};
  // Called before the probe reads the image of cycle `cycle` (fault injection).
  std::function<void(int cycle, ServoCell&)> disturb;

  explicit ServoCell(const Vm& start) : q(start) {}

  void read(int cycle) {
    const Vn x = camera.features(q);
    for (int i = 0; i < kN; ++i) image.features[static_cast<std::size_t>(i)] = x(i) + noise * gaussian.next();
    for (int j = 0; j < kM; ++j) image.joints[static_cast<std::size_t>(j)] = q(j);
    if (disturb) disturb(cycle, *this);
  }
  // One period: the drives follow the set-point that arrived, then the new
  // one is in transit.
  void advance() {
    const double alpha = 1.0 - std::exp(-period / lag);
    velocity += alpha * (in_transit - velocity);
    q += period * velocity;
    for (int j = 0; j < kM; ++j) in_transit(j) = image.halt ? 0.0 : image.command[static_cast<std::size_t>(j)];
  }
};

template <int MaxWaypoints>
using Probe = ilc::probe::JacobianProbe<double, kN, kM, MaxWaypoints, Image>;

// What the run visited, cycle by cycle (the true features, the joints).
struct RunRecord {
  ilc::loop::UpdateResult last = ilc::loop::UpdateResult::kContinue;
  int cycles = 0;
  std::vector<Vm> joints;
  std::vector<Vn> features;  // noise-free
  bool halted_at_end = false;
};

// begin_trial(), then update() every cycle until it stops or `max_cycles`.
template <typename P>
RunRecord run_probe(P& probe, ServoCell& cell, int max_cycles = 40000) {
  RunRecord r;
  EXPECT_TRUE(probe.begin_trial());
  for (int k = 0; k < max_cycles; ++k) {
    cell.read(k);
    r.joints.push_back(cell.q);
    r.features.push_back(cell.camera.features(cell.q));
    r.last = probe.update(static_cast<ilc::loop::Nanos>(k) * 20'000'000, 20'000'000);
    r.cycles = k + 1;
    if (r.last != ilc::loop::UpdateResult::kContinue) break;
    cell.advance();
  }
  r.halted_at_end = cell.image.halt;
  return r;
}

}  // namespace probe_test
