// Distribution of one timing figure: percentiles and a fixed log-spaced
// histogram (microseconds), for the latency report of tools/hil-bench.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace ilc::train {

// Bucket upper edges in microseconds (the last bucket is open): 1-2-5 steps.
inline constexpr std::array<double, 16> kHistogramEdgesUs{1,    2,    5,     10,    20,    50,     100,    200,
                                                         500,  1000, 2000,  5000,  10000, 20000,  50000,  100000};

struct Distribution {
  std::size_t count = 0;
  double min = 0, p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  std::array<std::size_t, kHistogramEdgesUs.size() + 1> histogram{};  // [i]: <= edge i (and > edge i-1); last: above
};

// Nearest-rank percentiles of the values (any order). Empty input: count 0.
Distribution distribution_of(std::vector<double> values);

// One "a-b: n" line per non-empty bucket, for the text report.
std::string histogram_text(const Distribution& d, const std::string& indent);

}  // namespace ilc::train
