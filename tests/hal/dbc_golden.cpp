// Golden-frame tool for the C++ codec <-> DBC agreement test (dbc_check.py).
//   hal_dbc_golden encode <seed> <rounds> <out.log> <out.values>
//       encodes seeded random values of every dictionary message with the C++
//       codecs; writes the frames as a candump log and the intended physical
//       values as "<frame> <message> <signal> <value>" lines.
//   hal_dbc_golden decode <in.log> <in.values>
//       decodes every frame of the log with the C++ codecs and compares with the
//       values (written by dbc_check.py from the DBC); exit 1 on any mismatch.
// Message and signal names are the DBC's (hal/dbc/ilc_servo*.dbc).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/candump_format.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/deterministic_rng.hpp"
#include "ilc/hal/dictionary.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/hal/trial_codec.hpp"

using namespace ilc::hal;
namespace d = ilc::hal::dict;

namespace {

using Signals = std::vector<std::pair<std::string, double>>;

std::string node_name(std::uint8_t n) {
  if (d::is_drive_node(n)) return "Drive" + std::to_string(n);
  if (n == d::kCameraNode) return "Camera";
  if (n == d::kCamera2Node) return "Camera2";
  if (n == d::kWorldNode) return "World";
  if (n == d::kMasterNode) return "Master";
  return "Node" + std::to_string(n);
}

// One resolution step of each scaled signal (exact signals: 0).
double resolution(const std::string& signal) {
  if (signal == "TargetVelocity") return d::kTargetVelocityResolution;
  if (signal == "PositionActual") return d::kPositionResolution;
  if (signal == "VelocityActual") return d::kVelocityActualResolution;
  if (signal.rfind("Valid", 0) == 0) return 0.0;
  if (signal[0] == 'U' || signal[0] == 'V') return d::kImageCoordinateResolution;  // U, V, U1..V4
  return 0.0;
}

double b(bool v) { return v ? 1.0 : 0.0; }

Signals setpoint_signals(const DriveSetpoint& s) {
  return {{"TargetVelocity", s.target_velocity}, {"SyncCounter", s.sync.value()}, {"Enable", b(s.control.enable)},
          {"Halt", b(s.control.halt)},           {"TrialReset", b(s.control.trial_reset)},
          {"FaultReset", b(s.control.fault_reset)}};
}
Signals feedback_signals(const DriveFeedback& f) {
  Signals s{{"PositionActual", f.position}, {"VelocityActual", f.velocity}};
  const char* bits[8] = {"ReadyToSwitchOn", "SwitchedOn", "OperationEnabled", "Fault",
                         "VoltageEnabled",  "QuickStop",  "SwitchOnDisabled", "Warning"};
  for (int i = 0; i < 8; ++i) s.emplace_back(bits[i], b((f.statusword >> i) & 1U));
  s.emplace_back("SyncCounter", f.sync.value());
  return s;
}
Signals point_signals(std::size_t p, const ImagePoint& pt, SyncCounter sync) {
  return {{"U", pt.u}, {"V", pt.v}, {"SyncCounter", sync.value()}, {"PointIndex", static_cast<double>(p)},
          {"Valid", b(pt.valid)}};
}
Signals features_signals(const CameraFeatures& f) {
  static const char* const u_names[4] = {"U1", "U2", "U3", "U4"};
  static const char* const v_names[4] = {"V1", "V2", "V3", "V4"};
  static const char* const valid_names[4] = {"Valid1", "Valid2", "Valid3", "Valid4"};
  Signals s;
  for (std::size_t p = 0; p < 4; ++p) {
    s.emplace_back(u_names[p], f.points[p].u);
    s.emplace_back(v_names[p], f.points[p].v);
  }
  s.emplace_back("SyncCounter", f.sync.value());
  for (std::size_t p = 0; p < 4; ++p) s.emplace_back(valid_names[p], b(f.points[p].valid));
  return s;
}
Signals emcy_signals(const Emcy& e) {
  std::uint64_t m = 0;
  for (std::size_t i = 0; i < e.manufacturer.size(); ++i) m |= static_cast<std::uint64_t>(e.manufacturer[i]) << (8 * i);
  return {{"ErrorCode", e.code}, {"ErrorRegister", e.error_register}, {"Manufacturer", static_cast<double>(m)}};
}

struct Encoded {
  std::string message;
  CanFrame frame;
  Signals signals;
};

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(rng_.next() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  // Mostly uniform in [-max, max], sometimes exactly a boundary or zero.
  double value(double max) {
    switch (rng_.below(16)) {
      case 0: return max;
      case 1: return -max;
      case 2: return 0.0;
      default: return uniform(-max, max);
    }
  }
  bool coin() { return rng_.below(2) == 1; }
  std::uint32_t below(std::uint32_t n) { return rng_.below(n); }
  SyncCounter sync() { return SyncCounter::from_raw(static_cast<std::uint8_t>(1 + rng_.below(240))).value(); }

 private:
  DeterministicRng rng_;
};

bool must(bool ok, const char* what) {
  if (!ok) std::fprintf(stderr, "hal_dbc_golden: encoding %s failed\n", what);
  return ok;
}

std::vector<Encoded> encode_round(Generator& g) {
  std::vector<Encoded> out;
  {
    constexpr d::NmtCommand cmds[] = {d::NmtCommand::Start, d::NmtCommand::Stop, d::NmtCommand::EnterPreOperational,
                                      d::NmtCommand::ResetNode, d::NmtCommand::ResetCommunication};
    const NmtMessage m{cmds[g.below(5)], static_cast<std::uint8_t>(g.below(128))};
    auto f = encode_nmt(m);
    if (must(f.ok(), "NMT")) {
      out.push_back({"NMT", f.value(), {{"Command", static_cast<double>(m.command)}, {"NodeId", m.node}}});
    }
  }
  {
    const SyncCounter s = g.sync();
    out.push_back({"SYNC", encode_sync(s), {{"SyncCounter", s.value()}}});
  }
  for (std::uint8_t n = d::kFirstDriveNode; n <= d::kLastDriveNode; ++n) {
    const DriveSetpoint sp{g.value(d::kTargetVelocityMax), g.sync(), {g.coin(), g.coin(), g.coin(), g.coin()}};
    auto f = encode_drive_setpoint(n, sp);
    if (must(f.ok(), "DriveSetpoint")) out.push_back({"DriveSetpoint" + std::to_string(n), f.value(), setpoint_signals(sp)});
  }
  for (std::uint8_t n = d::kFirstDriveNode; n <= d::kLastDriveNode; ++n) {
    const DriveFeedback fb{g.value(d::kPositionMax), g.value(d::kVelocityActualMax),
                           static_cast<std::uint8_t>(g.below(256)), g.sync()};
    auto f = encode_drive_feedback(n, fb);
    if (must(f.ok(), "DriveFeedback")) out.push_back({"DriveFeedback" + std::to_string(n), f.value(), feedback_signals(fb)});
  }
  for (std::size_t c = 0; c < d::kMaxCameras; ++c) {  // the camera (0x10) and the second camera (0x12)
    const std::string camera = c == 0 ? "Camera" : "Camera2";
    for (std::size_t p = 0; p < d::kCameraPointCount; ++p) {
      const ImagePoint pt{g.value(d::kImageCoordinateMax), g.value(d::kImageCoordinateMax), g.coin()};
      const SyncCounter s = g.sync();
      auto f = encode_camera_point(p, pt, s, c);
      if (must(f.ok(), "CameraPoint")) out.push_back({camera + "Point" + std::to_string(p + 1), f.value(), point_signals(p, pt, s)});
    }
    CameraFeatures cf;
    for (auto& pt : cf.points) pt = {g.value(d::kImageCoordinateMax), g.value(d::kImageCoordinateMax), g.coin()};
    cf.sync = g.sync();
    auto f = encode_camera_features_fd(c, cf, g.coin());
    if (must(f.ok(), "CameraFeaturesFd")) out.push_back({camera + "FeaturesFd", f.value(), features_signals(cf)});
  }
  {
    const TrialControl tc{static_cast<std::uint16_t>(g.below(65536)), static_cast<d::TrialCommand>(1 + g.below(4))};
    auto f = encode_trial_control(tc);
    if (must(f.ok(), "TrialControl")) {
      out.push_back({"TrialControl", f.value(), {{"TrialIndex", tc.trial_index}, {"Command", static_cast<double>(tc.command)}}});
    }
    const TrialStatus ts{static_cast<std::uint16_t>(g.below(65536)), static_cast<d::TrialState>(g.below(5))};
    auto s = encode_trial_status(ts);
    if (must(s.ok(), "TrialStatus")) {
      out.push_back({"TrialStatus", s.value(), {{"TrialIndex", ts.trial_index}, {"State", static_cast<double>(ts.state)}}});
    }
  }
  constexpr d::NmtState states[] = {d::NmtState::BootUp, d::NmtState::Stopped, d::NmtState::Operational,
                                    d::NmtState::PreOperational};
  constexpr std::array<std::uint8_t, d::kAllNodes.size() + 1> nodes{1, 2, 3, 4, 5, 6, d::kCameraNode, d::kWorldNode,
                                                                   d::kMasterNode, d::kCamera2Node};
  for (std::uint8_t n : nodes) {
    const Heartbeat hb{n, states[g.below(4)]};
    auto f = encode_heartbeat(hb);
    if (must(f.ok(), "Heartbeat")) {
      out.push_back({"Heartbeat_" + node_name(n), f.value(), {{"NmtState", static_cast<double>(hb.state)}}});
    }
  }
  for (std::uint8_t n : nodes) {
    Emcy e{n, static_cast<std::uint16_t>(g.below(65536)), static_cast<std::uint8_t>(g.below(256)), {}};
    for (auto& m : e.manufacturer) m = static_cast<std::uint8_t>(g.below(256));
    auto f = encode_emcy(e);
    if (must(f.ok(), "EMCY")) out.push_back({"EMCY_" + node_name(n), f.value(), emcy_signals(e)});
  }
  return out;
}

int encode(std::uint64_t seed, int rounds, const char* log_path, const char* values_path) {
  FILE* log = std::fopen(log_path, "w");
  FILE* values = std::fopen(values_path, "w");
  if (log == nullptr || values == nullptr) {
    std::fprintf(stderr, "hal_dbc_golden: cannot write %s / %s\n", log_path, values_path);
    return 2;
  }
  CandumpWriter writer(log, "vcan0");
  Generator g(seed);
  Nanos t = Nanos(1700000000000000000);
  std::size_t index = 0;
  std::size_t expected = 0;
  for (int r = 0; r < rounds; ++r) {
    for (const Encoded& e : encode_round(g)) {
      ++expected;
      t += microseconds(250);
      if (!writer.write(t, e.frame)) return 2;
      for (const auto& [name, value] : e.signals) {
        std::fprintf(values, "%zu %s %s %.17g\n", index, e.message.c_str(), name.c_str(), value);
      }
      ++index;
    }
  }
  if (!writer.flush()) {
    std::fprintf(stderr, "hal_dbc_golden: cannot write %s\n", log_path);
    return 2;
  }
  std::fclose(log);
  std::fclose(values);
  const std::size_t per_round = 46;  // messages per round, see encode_round()
  if (expected != per_round * static_cast<std::size_t>(rounds)) {
    std::fprintf(stderr, "hal_dbc_golden: an encoder refused a value in range\n");
    return 1;
  }
  std::printf("hal_dbc_golden: wrote %zu frames\n", index);
  return 0;
}

// Decodes one frame with the C++ codecs into DBC signal names.
bool decode_frame(const CanFrame& f, SyncCounter expected_sync, std::string& message, Signals& s, std::string& why) {
  const MessageId id = identify(f);
  auto fail = [&why](const char* what, CodecStatus st) {
    why = std::string(what) + ": " + std::string(to_string(st));
    return false;
  };
  switch (id.kind) {
    case MessageKind::Nmt: {
      auto r = decode_nmt(f);
      if (!r.ok()) return fail("NMT", r.status());
      message = "NMT";
      s = {{"Command", static_cast<double>(r.value().command)}, {"NodeId", r.value().node}};
      return true;
    }
    case MessageKind::Sync: {
      auto r = decode_sync(f);
      if (!r.ok()) return fail("SYNC", r.status());
      message = "SYNC";
      s = {{"SyncCounter", r.value().value()}};
      return true;
    }
    case MessageKind::DriveSetpoint: {
      auto r = decode_drive_setpoint(f, id.node, expected_sync);
      if (!r.ok()) return fail("DriveSetpoint", r.status());
      message = "DriveSetpoint" + std::to_string(id.node);
      s = setpoint_signals(r.value());
      return true;
    }
    case MessageKind::DriveFeedback: {
      auto r = decode_drive_feedback(f, id.node, expected_sync);
      if (!r.ok()) return fail("DriveFeedback", r.status());
      message = "DriveFeedback" + std::to_string(id.node);
      s = feedback_signals(r.value());
      return true;
    }
    case MessageKind::CameraPoint: {
      const auto c = static_cast<std::size_t>(d::camera_of(id.node));
      auto r = decode_camera_point(f, id.index, expected_sync, c);
      if (!r.ok()) return fail("CameraPoint", r.status());
      message = (c == 0 ? "CameraPoint" : "Camera2Point") + std::to_string(id.index + 1);
      s = point_signals(id.index, r.value(), expected_sync);
      return true;
    }
    case MessageKind::CameraFeaturesFd: {
      const auto c = static_cast<std::size_t>(d::camera_of(id.node));
      auto r = decode_camera_features_fd(f, expected_sync, c);
      if (!r.ok()) return fail("CameraFeaturesFd", r.status());
      message = c == 0 ? "CameraFeaturesFd" : "Camera2FeaturesFd";
      s = features_signals(r.value());
      return true;
    }
    case MessageKind::TrialControl: {
      auto r = decode_trial_control(f);
      if (!r.ok()) return fail("TrialControl", r.status());
      message = "TrialControl";
      s = {{"TrialIndex", r.value().trial_index}, {"Command", static_cast<double>(r.value().command)}};
      return true;
    }
    case MessageKind::TrialStatus: {
      auto r = decode_trial_status(f);
      if (!r.ok()) return fail("TrialStatus", r.status());
      message = "TrialStatus";
      s = {{"TrialIndex", r.value().trial_index}, {"State", static_cast<double>(r.value().state)}};
      return true;
    }
    case MessageKind::Heartbeat: {
      auto r = decode_heartbeat(f);
      if (!r.ok()) return fail("Heartbeat", r.status());
      message = "Heartbeat_" + node_name(r.value().node);
      s = {{"NmtState", static_cast<double>(r.value().state)}};
      return true;
    }
    case MessageKind::Emcy: {
      auto r = decode_emcy(f);
      if (!r.ok()) return fail("EMCY", r.status());
      message = "EMCY_" + node_name(r.value().node);
      s = emcy_signals(r.value());
      return true;
    }
    case MessageKind::SdoRequest:
    case MessageKind::SdoResponse: why = "an SDO frame (configuration, not in the DBC)"; return false;
    case MessageKind::Unknown: break;
  }
  why = "not a dictionary message";
  return false;
}

int decode(const char* log_path, const char* values_path) {
  std::map<std::size_t, std::pair<std::string, std::map<std::string, double>>> expected;
  {
    std::ifstream in(values_path);
    if (!in) {
      std::fprintf(stderr, "hal_dbc_golden: cannot read %s\n", values_path);
      return 2;
    }
    std::size_t index = 0;
    std::string message, signal;
    double value = 0;
    while (in >> index >> message >> signal >> value) {
      expected[index].first = message;
      expected[index].second[signal] = value;
    }
  }
  std::ifstream log(log_path);
  CandumpReader reader(log);
  CandumpRecord rec;
  std::size_t index = 0;
  std::size_t errors = 0;
  std::size_t compared = 0;
  for (;;) {
    const auto step = reader.next(rec);
    if (step.outcome == CandumpReader::Outcome::EndOfInput) break;
    if (step.outcome == CandumpReader::Outcome::Malformed) {
      std::fprintf(stderr, "%s: %s\n", log_path, step.describe().c_str());
      return 1;
    }
    const auto it = expected.find(index);
    if (it == expected.end()) {
      std::fprintf(stderr, "frame %zu: no expected values\n", index);
      return 1;
    }
    const auto& [want_message, want] = it->second;
    SyncCounter sync;
    if (const auto s = want.find("SyncCounter"); s != want.end()) {
      sync = SyncCounter::from_raw(static_cast<std::uint8_t>(s->second)).value_or(SyncCounter());
    }
    std::string message, why;
    Signals got;
    if (!decode_frame(rec.frame, sync, message, got, why)) {
      std::fprintf(stderr, "frame %zu (%s): C++ decoder rejected it: %s\n", index, want_message.c_str(), why.c_str());
      ++errors;
    } else if (message != want_message) {
      std::fprintf(stderr, "frame %zu: C++ says %s, DBC says %s\n", index, message.c_str(), want_message.c_str());
      ++errors;
    } else {
      if (got.size() != want.size()) {
        std::fprintf(stderr, "frame %zu (%s): C++ has %zu signals, DBC %zu\n", index, message.c_str(), got.size(),
                     want.size());
        ++errors;
      }
      for (const auto& [name, value] : got) {
        const auto w = want.find(name);
        if (w == want.end()) {
          std::fprintf(stderr, "frame %zu (%s): signal %s missing in the DBC values\n", index, message.c_str(), name.c_str());
          ++errors;
          continue;
        }
        // Half a step: both sides compute raw * resolution; integer signals must match exactly.
        const double tol = 0.5 * resolution(name) * (1 + 1e-9) + 1e-12 * std::fabs(w->second);
        if (!(std::fabs(value - w->second) <= tol)) {
          std::fprintf(stderr, "frame %zu (%s): %s C++ %.17g vs DBC %.17g\n", index, message.c_str(), name.c_str(), value,
                       w->second);
          ++errors;
        }
        ++compared;
      }
    }
    ++index;
  }
  if (index != expected.size()) {
    std::fprintf(stderr, "log has %zu frames, values describe %zu\n", index, expected.size());
    ++errors;
  }
  std::printf("hal_dbc_golden: %zu frames, %zu signals compared, %zu mismatches\n", index, compared, errors);
  return errors == 0 && index > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "encode" && argc == 6) {
    return encode(std::strtoull(argv[2], nullptr, 10), std::atoi(argv[3]), argv[4], argv[5]);
  }
  if (mode == "decode" && argc == 4) return decode(argv[2], argv[3]);
  std::fprintf(stderr,
               "usage: hal_dbc_golden encode <seed> <rounds> <out.log> <out.values>\n"
               "       hal_dbc_golden decode <in.log> <in.values>\n");
  return 2;
}
