#include "cycle_timing.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "output_directory.hpp"

namespace ilc::train {
namespace {

double us(hal::Nanos d) { return static_cast<double>(d) * 1e-3; }

template <typename... Args>
void append(std::string& out, const char* format, Args... args) {
  char b[128];
  const int n = std::snprintf(b, sizeof b, format, args...);
  if (n > 0) out.append(b, static_cast<std::size_t>(n) < sizeof b ? static_cast<std::size_t>(n) : sizeof b - 1);
}

}  // namespace

void write_cycle_timing_csv(const std::string& path, const std::vector<CycleTiming>& cycles, hal::Nanos period) {
  std::string f =
      "trial,sample,counter,complete,sync_to_replies_us,sync_to_replies_user_us,compute_us,rpdo_send_us,"
      "sync_to_setpoints_us,sync_lateness_us,sync_period_jitter_us\n";
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const CycleTiming& c = cycles[i];
    append(f, "%d,%d,%u,%d,", c.trial, c.sample, static_cast<unsigned>(c.counter), c.complete ? 1 : 0);
    if (c.complete) {
      append(f, "%.3f,%.3f,", us(c.last_reply_rx - c.sync_sent), us(c.replies_done - c.sync_sent));
    } else {
      f += ",,";
    }
    if (c.complete && c.applied) {
      append(f, "%.3f,%.3f,%.3f,", us(c.apply_start - c.replies_done), us(c.apply_end - c.apply_start),
             us(c.apply_end - c.sync_sent));
    } else {
      f += ",,,";
    }
    if (period > hal::Nanos{0}) {
      append(f, "%.3f,", us(c.sync_sent - c.deadline));
      const bool has_previous = i > 0 && cycles[i - 1].trial == c.trial && cycles[i - 1].sample + 1 == c.sample;
      if (has_previous) {
        append(f, "%.3f\n", std::abs(us(c.sync_sent - cycles[i - 1].sync_sent) - us(period)));
      } else {
        f += "\n";
      }
    } else {
      f += ",\n";
    }
  }
  experiment::OutputDirectory::write_file_atomically(path, f);  // checked; throws OutputError
}

}  // namespace ilc::train
