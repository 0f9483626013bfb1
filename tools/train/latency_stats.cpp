#include "latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace ilc::train {

Distribution distribution_of(std::vector<double> values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  auto rank = [&](double p) {
    const auto r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::min(values.size() - 1, r == 0 ? 0 : r - 1)];
  };
  d.min = values.front();
  d.max = values.back();
  d.p50 = rank(0.50);
  d.p90 = rank(0.90);
  d.p99 = rank(0.99);
  d.p999 = rank(0.999);
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  for (double v : values) {
    std::size_t b = 0;
    while (b < kHistogramEdgesUs.size() && v > kHistogramEdgesUs[b]) ++b;
    ++d.histogram[b];
  }
  return d;
}

std::string histogram_text(const Distribution& d, const std::string& indent) {
  std::string s;
  std::size_t widest = 1;
  for (std::size_t n : d.histogram) widest = std::max(widest, n);
  for (std::size_t b = 0; b < d.histogram.size(); ++b) {
    if (d.histogram[b] == 0) continue;
    char label[48];
    if (b == 0) {
      std::snprintf(label, sizeof label, "<= %g us", kHistogramEdgesUs[0]);
    } else if (b == kHistogramEdgesUs.size()) {
      std::snprintf(label, sizeof label, "> %g us", kHistogramEdgesUs.back());
    } else {
      std::snprintf(label, sizeof label, "%g-%g us", kHistogramEdgesUs[b - 1], kHistogramEdgesUs[b]);
    }
    const auto bar = static_cast<int>(std::lround(40.0 * static_cast<double>(d.histogram[b]) / static_cast<double>(widest)));
    char line[160];
    std::snprintf(line, sizeof line, "%s%-18s %7zu %s\n", indent.c_str(), label, d.histogram[b],
                  std::string(static_cast<std::size_t>(std::max(bar, 1)), '#').c_str());
    s += line;
  }
  return s;
}

}  // namespace ilc::train
