#include "cycle_timing.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ilc::train {
namespace {

double us(hal::Duration d) { return static_cast<double>(d.count_ns()) * 1e-3; }

}  // namespace

void write_cycle_timing_csv(const std::string& path, const std::vector<CycleTiming>& cycles, hal::Duration period) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fputs(
      "trial,sample,counter,complete,sync_to_replies_us,sync_to_replies_user_us,compute_us,rpdo_send_us,"
      "sync_to_setpoints_us,sync_lateness_us,sync_period_jitter_us\n",
      f);
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const CycleTiming& c = cycles[i];
    std::fprintf(f, "%d,%d,%u,%d,", c.trial, c.sample, static_cast<unsigned>(c.counter), c.complete ? 1 : 0);
    if (c.complete) {
      std::fprintf(f, "%.3f,%.3f,", us(c.last_reply_rx - c.sync_sent), us(c.replies_done - c.sync_sent));
    } else {
      std::fputs(",,", f);
    }
    if (c.complete && c.applied) {
      std::fprintf(f, "%.3f,%.3f,%.3f,", us(c.apply_start - c.replies_done), us(c.apply_end - c.apply_start),
                   us(c.apply_end - c.sync_sent));
    } else {
      std::fputs(",,,", f);
    }
    if (period > hal::Duration::zero()) {
      std::fprintf(f, "%.3f,", us(c.sync_sent - c.deadline));
      const bool has_previous = i > 0 && cycles[i - 1].trial == c.trial && cycles[i - 1].sample + 1 == c.sample;
      if (has_previous) {
        std::fprintf(f, "%.3f\n", std::abs(us(c.sync_sent - cycles[i - 1].sync_sent) - us(period)));
      } else {
        std::fputs("\n", f);
      }
    } else {
      std::fputs(",\n", f);
    }
  }
  const bool ok = std::fflush(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
}

}  // namespace ilc::train
