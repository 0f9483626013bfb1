#include "sync_response_timing.hpp"

#include <cstdio>
#include <stdexcept>

namespace ilc::sim_node {

void write_sync_responses_csv(const std::string& path, const std::vector<SyncResponse>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fputs("counter,setpoints,sync_to_last_setpoint_us\n", f);
  for (const SyncResponse& r : rows) {
    if (r.setpoints > 0) {
      std::fprintf(f, "%u,%d,%.3f\n", static_cast<unsigned>(r.counter), r.setpoints,
                   static_cast<double>((r.last_setpoint_rx - r.sync_rx)) * 1e-3);
    } else {
      std::fprintf(f, "%u,0,\n", static_cast<unsigned>(r.counter));
    }
  }
  // ferror: a write that failed earlier (full disk) leaves nothing for fflush to report.
  const bool ok = std::fflush(f) == 0 && std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
}

}  // namespace ilc::sim_node
