// ilc-cycle-report: latency and jitter histograms from the timing CSVs of
// ilc-train --timing / ilc-sim --timing (every column named *_us), written as
// text, CSV and JSON. tools/hil-bench runs it over its measured variants.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilc/timing/json_text.hpp"
#include "ilc/experiment/command_line.hpp"
#include "ilc/loop/latency_histogram.hpp"

namespace {

// The loop's histogram (ilc/loop/latency_histogram.hpp): 1 us bins up to
// 100 ms, like the executor's and cyclictest's; the report's 1-2-5 buckets are
// sums of its bins.
using Histogram = ilc::loop::LatencyHistogram<100000>;
constexpr std::array<double, 16> kHistogramEdgesUs{1,    2,    5,     10,    20,    50,    100,   200,
                                                   500,  1000, 2000,  5000,  10000, 20000, 50000, 100000};

struct Distribution {
  std::size_t count = 0;
  double min = 0, p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  std::array<std::size_t, kHistogramEdgesUs.size() + 1> histogram{};  // [i]: < edge i (and >= edge i-1); last: above
};

Distribution distribution_of(const std::vector<double>& values_us, Histogram& h) {
  h.reset();
  for (double v : values_us) h.record(static_cast<ilc::loop::Nanos>(std::llround(v * 1000.0)));
  Distribution d;
  d.count = static_cast<std::size_t>(h.count());
  if (d.count == 0) return d;
  auto us = [](ilc::loop::Nanos ns) { return static_cast<double>(ns) * 1e-3; };
  d.min = us(h.min());
  d.max = us(h.max());
  d.mean = static_cast<double>(h.sum()) / static_cast<double>(h.count()) * 1e-3;
  // The histogram's percentiles are bin edges kept inside [min, max] (latency_histogram.hpp).
  d.p50 = us(h.percentile(50000));
  d.p90 = us(h.percentile(90000));
  d.p99 = us(h.percentile(99000));
  d.p999 = us(h.percentile(99900));
  std::size_t bucket = 0;
  d.histogram[0] += static_cast<std::size_t>(h.underflow());
  for (std::uint32_t b = 0; b < Histogram::kBins; ++b) {
    while (bucket < kHistogramEdgesUs.size() && static_cast<double>(b) >= kHistogramEdgesUs[bucket]) ++bucket;
    d.histogram[bucket] += static_cast<std::size_t>(h.bin(b));
  }
  d.histogram[kHistogramEdgesUs.size()] += static_cast<std::size_t>(h.overflow());
  return d;
}

std::string histogram_text(const Distribution& d, const std::string& indent) {
  std::string out;
  char b[96];
  for (std::size_t i = 0; i < d.histogram.size(); ++i) {
    if (d.histogram[i] == 0) continue;
    const double lo = i == 0 ? 0.0 : kHistogramEdgesUs[i - 1];
    if (i < kHistogramEdgesUs.size()) {
      std::snprintf(b, sizeof b, "%s%g-%g us: %zu\n", indent.c_str(), lo, kHistogramEdgesUs[i], d.histogram[i]);
    } else {
      std::snprintf(b, sizeof b, "%s>= %g us: %zu\n", indent.c_str(), lo, d.histogram[i]);
    }
    out += b;
  }
  return out;
}

struct Input {
  std::string label;
  std::string path;
  std::vector<std::string> metrics;  // column names in file order
  std::map<std::string, Distribution> stats;
};

void usage() {
  std::printf(
      "usage: ilc-cycle-report --out DIR [--title TEXT] [--note TEXT]... LABEL=FILE...\n"
      "Reads timing CSVs (ilc-train --timing, ilc-sim --timing, ilc-train --sim-timing) and writes\n"
      "DIR/latency.txt, DIR/latency.csv and DIR/latency.json: for every column named *_us, the count,\n"
      "min, p50, p90, p99, p99.9, max, mean (1 us resolution) and a 1-2-5 histogram in microseconds.\n");
}

constexpr ilc::experiment::Program kProgram{"ilc-cycle-report"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// Empty string or the reason.
std::string read_input(Input& in) {
  std::ifstream f(in.path);
  if (!f) return "cannot read " + in.path;
  std::string line;
  if (!std::getline(f, line)) return in.path + ": empty file";
  const std::vector<std::string> header = split(line);
  std::vector<int> columns;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h.size() > 3 && h.compare(h.size() - 3, 3, "_us") == 0) {
      columns.push_back(static_cast<int>(c));
      in.metrics.push_back(h);
    }
  }
  if (columns.empty()) return in.path + ": no *_us column in the header";
  std::vector<std::vector<double>> values(columns.size());
  for (std::size_t row = 2; std::getline(f, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      return in.path + ":" + std::to_string(row) + ": " + std::to_string(cells.size()) + " cells, header has " +
             std::to_string(header.size());
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::string& cell = cells[static_cast<std::size_t>(columns[k])];
      if (cell.empty()) continue;  // not applicable to this row
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (*end != '\0') return in.path + ":" + std::to_string(row) + ": not a number: '" + cell + "'";
      values[k].push_back(v);
    }
  }
  auto histogram = std::make_unique<Histogram>(ilc::loop::kNanosPerMicro);
  for (std::size_t k = 0; k < columns.size(); ++k) in.stats[in.metrics[k]] = distribution_of(values[k], *histogram);
  return "";
}

// RFC 4180: a field with a comma, quote or newline is quoted, quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

using ilc::timing::json_escape;

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir, title = "cycle timing";
  std::vector<std::string> notes;
  std::vector<Input> inputs;
  ilc::experiment::CommandLine cl;
  cl.option("--out", [&](const std::string& v) { out_dir = v; });
  cl.option("--title", [&](const std::string& v) { title = v; });
  cl.option("--note", [&](const std::string& v) { notes.push_back(v); });
  cl.positional([&](const std::string& a) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw std::invalid_argument("expected LABEL=FILE, got '" + a + "'");
    inputs.push_back({a.substr(0, eq), a.substr(eq + 1), {}, {}});
  });
  if (const int rc = cl.parse_for_main(argc, argv, nullptr, kProgram, usage); rc >= 0) return rc;
  if (out_dir.empty()) return kProgram.fail("--out DIR is required");
  if (inputs.empty()) return kProgram.fail("no LABEL=FILE input given");
  for (Input& in : inputs)
    if (std::string e = read_input(in); !e.empty()) return kProgram.fail(e);

  const std::string txt_path = out_dir + "/latency.txt", csv_path = out_dir + "/latency.csv",
                    json_path = out_dir + "/latency.json";
  std::ofstream txt(txt_path), csv(csv_path), json(json_path);
  if (!txt || !csv || !json) return kProgram.fail("cannot write to " + out_dir);
  char b[512];
  txt << title << "\n";
  for (const std::string& n : notes) txt << n << "\n";
  txt << "\n";
  csv << "variant,metric,count,min_us,p50_us,p90_us,p99_us,p999_us,max_us,mean_us\n";
  json << "{\n  \"title\": \"" << json_escape(title) << "\",\n  \"notes\": [";
  for (std::size_t i = 0; i < notes.size(); ++i) json << (i ? ", " : "") << "\"" << json_escape(notes[i]) << "\"";
  json << "],\n  \"histogram_upper_edges_us\": [";
  for (std::size_t i = 0; i < kHistogramEdgesUs.size(); ++i)
    json << (i ? ", " : "") << kHistogramEdgesUs[i];
  json << "],\n  \"variants\": [\n";
  for (std::size_t v = 0; v < inputs.size(); ++v) {
    const Input& in = inputs[v];
    txt << "== " << in.label << "  (" << in.path << ")\n";
    std::snprintf(b, sizeof b, "  %-26s %7s %10s %10s %10s %10s %10s\n", "metric [us]", "count", "p50", "p90", "p99",
                  "p99.9", "max");
    txt << b;
    json << "    {\"label\": \"" << json_escape(in.label) << "\", \"file\": \"" << json_escape(in.path)
         << "\", \"metrics\": {";
    for (std::size_t m = 0; m < in.metrics.size(); ++m) {
      const Distribution& d = in.stats.at(in.metrics[m]);
      std::snprintf(b, sizeof b, "  %-26s %7zu %10.1f %10.1f %10.1f %10.1f %10.1f\n", in.metrics[m].c_str(), d.count,
                    d.p50, d.p90, d.p99, d.p999, d.max);
      txt << b;
      std::snprintf(b, sizeof b, "%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f", d.count, d.min, d.p50, d.p90, d.p99, d.p999,
                    d.max, d.mean);
      csv << csv_field(in.label) << "," << in.metrics[m] << "," << b << "\n";
      std::snprintf(b, sizeof b,
                    "\"count\": %zu, \"min\": %.3f, \"p50\": %.3f, \"p90\": %.3f, \"p99\": %.3f, \"p999\": %.3f, "
                    "\"max\": %.3f, \"mean\": %.3f",
                    d.count, d.min, d.p50, d.p90, d.p99, d.p999, d.max, d.mean);
      json << (m ? ", " : "") << "\"" << json_escape(in.metrics[m]) << "\": {" << b << ", \"histogram\": [";
      for (std::size_t h = 0; h < d.histogram.size(); ++h) json << (h ? ", " : "") << d.histogram[h];
      json << "]}";
    }
    json << "}}" << (v + 1 < inputs.size() ? "," : "") << "\n";
    for (const std::string& m : in.metrics) {
      const Distribution& d = in.stats.at(m);
      if (d.count == 0) continue;
      txt << "  histogram " << m << ":\n" << histogram_text(d, "    ");
    }
    txt << "\n";
  }
  json << "  ]\n}\n";
  txt.close();
  csv.close();
  json.close();
  if (!txt || !csv || !json) return kProgram.fail("writing the report in " + out_dir + " failed");
  std::printf("%s, %s, %s\n", txt_path.c_str(), csv_path.c_str(), json_path.c_str());
  return 0;
}
