// A minimal user of the installed library: one trial of the paper-sized
// controller on a trivial plant (x follows the command exactly).
#include <cstdio>
#include <memory>

#include <ilc/core/visual_servo.hpp>

int main() {
  using C = ilc::vs::IlcNn<float, 20>;
  auto c = std::make_unique<C>();
  C::Params p;
  if (c->configure(p) != ilc::Status::kOk) return 1;
  C::Row w;
  for (int l = 0; l < 6; ++l) w.W_l[l](0, l) = 1.0f;  // G_hat rows 0..5 = identity
  for (int k = 0; k < 20; ++k) {
    if (c->set_desired(k, Eigen::Matrix<float, 8, 1>::Zero()) != ilc::Status::kOk) return 2;
    if (c->set_row_weights(k, w) != ilc::Status::kOk) return 3;
  }
  if (c->begin_trial() != ilc::Status::kOk) return 4;
  C::StepOutput out;
  for (int k = 0; k < 20; ++k) {
    if (c->step(k, Eigen::Matrix<float, 8, 1>::Zero(), out) != ilc::Status::kOk) return 5;
  }
  C::Summary s;
  if (c->end_trial(s) != ilc::Status::kOk || s.samples_tracked != 20) return 6;
  std::printf("consumer ok: %d samples, table %zu bytes\n", s.samples_tracked, C::table_bytes());
  return 0;
}
