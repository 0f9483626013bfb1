#include "ilc/canopen/log_check.hpp"

#include <cstdio>

#include "ilc/hal/camera_codec.hpp"
#include "ilc/hal/candump_reader.hpp"
#include "ilc/hal/cia402_pdo_codec.hpp"
#include "ilc/hal/drive_feedback_codec.hpp"
#include "ilc/hal/drive_setpoint_codec.hpp"
#include "ilc/hal/emcy_codec.hpp"
#include "ilc/hal/heartbeat_codec.hpp"
#include "ilc/hal/message_id.hpp"
#include "ilc/hal/nmt_codec.hpp"
#include "ilc/hal/sync_codec.hpp"
#include "ilc/hal/trial_codec.hpp"

namespace ilc::canopen {

namespace dict = hal::dict;

namespace {

// decode_pdo's counter byte for a layout without one.
constexpr std::size_t kNoCounter = 64;


// The nodes whose heartbeat must appear.
constexpr std::array<std::uint8_t, 9> kHeartbeatNodes{1, 2, 3, 4, 5, 6, dict::kCameraNode, dict::kWorldNode,
                                                      dict::kMasterNode};

std::string hex2(std::uint32_t node) {
  char b[8];
  std::snprintf(b, sizeof b, "%02X", static_cast<unsigned>(node));
  return b;
}

std::string hex3(std::uint32_t id) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%03X", static_cast<unsigned>(id));
  return b;
}

class Checker {
 public:
  Checker(const LogCheckOptions& o, LogCheckReport& r) : o_(o), r_(r) {}

  void problem(std::size_t line, const std::string& what) {
    ++r_.problem_count;
    if (r_.problems.size() < o_.max_problems) r_.problems.push_back("line " + std::to_string(line) + ": " + what);
  }

  void record(const hal::CandumpRecord& rec, std::size_t line) {
    ++r_.records;
    if (have_time_ && rec.timestamp < last_time_) ++r_.timestamps_backwards;
    last_time_ = rec.timestamp;
    have_time_ = true;
    const hal::CanFrame& f = rec.frame;
    if (f.is_error()) {
      ++r_.error_frames;
      problem(line, "error frame (class 0x" + [&] {
        char b[16];
        std::snprintf(b, sizeof b, "%X", static_cast<unsigned>(f.id()));
        return std::string(b);
      }() + ")");
      return;
    }
    const hal::MessageId id = hal::identify(f);
    switch (id.kind) {
      case hal::MessageKind::Sync: on_sync(f, line); break;
      case hal::MessageKind::DriveFeedback: on_feedback(f, id.node, line); break;
      case hal::MessageKind::CameraPoint:
      case hal::MessageKind::CameraFeaturesFd:
        // The second camera's COB-IDs are the dictionary's only in a two-camera cell.
        if (static_cast<std::size_t>(dict::camera_of(id.node)) >= o_.cameras) {
          ++r_.unknown_frames;
          problem(line, "frame " + hex3(f.id()) + " is not in the dictionary");
        } else if (id.kind == hal::MessageKind::CameraPoint) {
          on_camera_point(f, id.index, static_cast<std::size_t>(dict::camera_of(id.node)), line);
        } else {
          on_camera_fd(f, static_cast<std::size_t>(dict::camera_of(id.node)), line);
        }
        break;
      case hal::MessageKind::DriveSetpoint: on_setpoint(f, id.node, line); break;
      case hal::MessageKind::Heartbeat: on_heartbeat(rec, line); break;
      case hal::MessageKind::Emcy: on_emcy(f, line); break;
      case hal::MessageKind::Nmt:
        ++r_.nmt;
        if (!hal::decode_nmt(f)) undecodable(f, line, "NMT");
        break;
      case hal::MessageKind::TrialControl:
        ++r_.trial_control;
        if (!hal::decode_trial_control(f)) undecodable(f, line, "trial control");
        break;
      case hal::MessageKind::TrialStatus:
        ++r_.trial_status;
        if (!hal::decode_trial_status(f)) undecodable(f, line, "trial status");
        break;
      case hal::MessageKind::SdoRequest:
      case hal::MessageKind::SdoResponse:
        // Configuration at bring-up (docs/can.md, "Boot-up"): always 8 bytes.
        ++r_.sdo;
        if (f.size() != 8 || f.is_remote() || f.is_fd()) undecodable(f, line, "SDO");
        break;
      case hal::MessageKind::Unknown:
        ++r_.unknown_frames;
        problem(line, "frame " + hex3(f.id()) + " is not in the dictionary");
        break;
    }
  }

  void finish(std::size_t line) {
    close_cycle(line);
    if (o_.cameras >= 2 && r_.heartbeats[dict::kCamera2Node].count == 0)
      problem(line, "no heartbeat from node " + hex2(dict::kCamera2Node) + " (" +
                        hex3(dict::heartbeat_cob(dict::kCamera2Node)) + ")");
    for (std::uint8_t n : kHeartbeatNodes) {
      if (n == dict::kWorldNode && !o_.world_node) {
        if (r_.heartbeats[n].count != 0) problem(line, "heartbeat from the world node 0x11 on a cell without one");
        continue;
      }
      if (r_.heartbeats[n].count == 0) problem(line, "no heartbeat from node " + hex2(n) + " (" +
                                                         hex3(dict::heartbeat_cob(n)) + ")");
    }
    if (!o_.world_node && r_.trial_control + r_.trial_status != 0)
      problem(line, "trial control traffic on a cell without a world node");
    if (r_.syncs == 0) problem(line, "no SYNC in the log");
  }

 private:
  void undecodable(const hal::CanFrame& f, std::size_t line, const char* what, hal::CodecStatus s = hal::CodecStatus::kOk) {
    ++r_.undecodable_frames;
    std::string m = std::string("malformed ") + what + " " + hex3(f.id());
    if (s != hal::CodecStatus::kOk) m += ": " + std::string(hal::to_string(s));
    problem(line, m);
  }

  void close_cycle(std::size_t line) {
    if (!in_cycle_) return;
    const unsigned all_points = (1U << (dict::kCameraPointCount * o_.cameras)) - 1U;
    const bool replies = drives_ == 0x3F && camera_ == all_points;
    if (replies) {
      ++r_.cycles_fully_answered;
    } else {
      ++r_.cycles_missing_replies;
      char b[128];
      std::snprintf(b, sizeof b, "SYNC %u (line %zu) not answered by every node (drives 0x%02X of 0x3F, camera 0x%X of 0x%X)",
                    static_cast<unsigned>(sync_.value()), sync_line_, static_cast<unsigned>(drives_),
                    static_cast<unsigned>(camera_), all_points);
      problem(line, b);
    }
    if (o_.require_setpoints && setpoints_ != 0x3F) {
      ++r_.cycles_missing_setpoints;
      char b[128];
      std::snprintf(b, sizeof b, "SYNC %u (line %zu) got set-points from the controller for drives 0x%02X of 0x3F",
                    static_cast<unsigned>(sync_.value()), sync_line_, static_cast<unsigned>(setpoints_));
      problem(line, b);
    }
  }

  void on_sync(const hal::CanFrame& f, std::size_t line) {
    const auto s = hal::decode_sync(f);
    if (!s) {
      undecodable(f, line, "SYNC", s.status());
      return;
    }
    close_cycle(line);
    ++r_.syncs;
    in_cycle_ = true;
    sync_ = s.value();
    sync_line_ = line;
    drives_ = camera_ = setpoints_ = 0;
  }

  // A PDO that must answer (or have been computed for) the current SYNC.
  // `counter_byte` is where the frame carries its SYNC counter.
  template <typename Decoded>
  bool decode_pdo(const Decoded& d, const hal::CanFrame& f, std::size_t counter_byte, std::size_t line,
                  const char* what, bool setpoint) {
    const bool wrong_sync = d.status() == hal::CodecStatus::kWrongSyncCounter || (!in_cycle_ && d.ok());
    if (d.ok() && in_cycle_) return true;
    if (!wrong_sync) {
      undecodable(f, line, what, d.status());
      return false;
    }
    (setpoint ? r_.setpoints_wrong_sync : r_.replies_wrong_sync)++;
    if (counter_byte >= f.size()) {  // the standard layout carries no counter
      problem(line, std::string(what) + " " + hex3(f.id()) + " before any SYNC");
      return false;
    }
    const unsigned carried = f[counter_byte];
    problem(line, std::string(what) + " " + hex3(f.id()) + " carries SYNC counter " + std::to_string(carried) +
                      (in_cycle_ ? ", the last SYNC was " + std::to_string(sync_.value()) : std::string(" before any SYNC")));
    return false;
  }

  void on_feedback(const hal::CanFrame& f, std::uint8_t node, std::size_t line) {
    ++r_.replies;
    if (!dict::is_drive_node(node)) {
      undecodable(f, line, "drive feedback", hal::CodecStatus::kInvalidNode);
      return;
    }
    const bool ok = o_.standard_layout
                        ? decode_pdo(hal::decode_cia402_feedback(f, node), f, kNoCounter, line, "drive feedback", false)
                        : decode_pdo(hal::decode_drive_feedback(f, node, sync_), f, 7, line, "drive feedback", false);
    if (!ok) return;
    const auto bit = static_cast<std::uint8_t>(1U << dict::joint_of(node));
    if (drives_ & bit) {
      ++r_.replies_duplicate;
      problem(line, "second feedback of drive " + std::to_string(node) + " for one SYNC");
    }
    drives_ |= bit;
  }

  // Camera c's points are bits 4c..4c+3 of camera_.
  void on_camera_point(const hal::CanFrame& f, std::size_t p, std::size_t c, std::size_t line) {
    ++r_.replies;
    if (!decode_pdo(hal::decode_camera_point(f, p, sync_, c), f, 6, line, "camera point", false)) return;
    const auto bit = static_cast<std::uint8_t>(1U << (dict::kCameraPointCount * c + p));
    if (camera_ & bit) {
      ++r_.replies_duplicate;
      problem(line, (c == 0 ? "camera point " : "camera 2 point ") + std::to_string(p + 1) + " twice for one SYNC");
    }
    camera_ |= bit;
  }

  void on_camera_fd(const hal::CanFrame& f, std::size_t c, std::size_t line) {
    ++r_.replies;
    if (!decode_pdo(hal::decode_camera_features_fd(f, sync_, c), f, 24, line, "camera FD frame", false)) return;
    const auto all = static_cast<std::uint8_t>(0x0FU << (dict::kCameraPointCount * c));
    if ((camera_ & all) != 0) {
      ++r_.replies_duplicate;
      problem(line, c == 0 ? "camera features twice for one SYNC" : "camera 2 features twice for one SYNC");
    }
    camera_ |= all;
  }

  void on_setpoint(const hal::CanFrame& f, std::uint8_t node, std::size_t line) {
    ++r_.setpoints;
    if (!dict::is_drive_node(node)) {
      undecodable(f, line, "set-point", hal::CodecStatus::kInvalidNode);
      return;
    }
    const bool ok = o_.standard_layout
                        ? decode_pdo(hal::decode_cia402_setpoint(f, node), f, kNoCounter, line, "set-point", true)
                        : decode_pdo(hal::decode_drive_setpoint(f, node, sync_), f, 4, line, "set-point", true);
    if (!ok) return;
    const auto bit = static_cast<std::uint8_t>(1U << dict::joint_of(node));
    if (setpoints_ & bit) {
      ++r_.setpoints_duplicate;
      problem(line, "second set-point for drive " + std::to_string(node) + " in one cycle");
    }
    setpoints_ |= bit;
  }

  void on_heartbeat(const hal::CandumpRecord& rec, std::size_t line) {
    const auto hb = hal::decode_heartbeat(rec.frame);
    if (!hb) {
      undecodable(rec.frame, line, "heartbeat", hb.status());
      return;
    }
    HeartbeatStats& h = r_.heartbeats[hb.value().node];
    if (h.count > 0) {
      const hal::Nanos gap = rec.timestamp - h.last;
      if (gap > h.max_gap) h.max_gap = gap;
      if (o_.max_heartbeat_gap > hal::Nanos{0} && gap > o_.max_heartbeat_gap) {
        ++r_.heartbeat_gaps_too_long;
        problem(line, "heartbeat of node " + hex2(hb.value().node) + " after " +
                          std::to_string(gap / 1'000'000) + " ms");
      }
    }
    ++h.count;
    h.last = rec.timestamp;
    if (hb.value().state == dict::NmtState::BootUp) h.boot_up = true;
  }

  void on_emcy(const hal::CanFrame& f, std::size_t line) {
    const auto e = hal::decode_emcy(f);
    if (!e) {
      undecodable(f, line, "EMCY", e.status());
      return;
    }
    ++r_.emcy;
    if (e.value().code == dict::emcy_code::kErrorReset) return;
    ++r_.emcy_errors;
    if (!o_.allow_emcy) {
      char b[64];
      std::snprintf(b, sizeof b, "EMCY 0x%04X from node %02X", static_cast<unsigned>(e.value().code),
                    static_cast<unsigned>(e.value().node));
      problem(line, b);
    }
  }

  const LogCheckOptions& o_;
  LogCheckReport& r_;
  bool in_cycle_ = false;
  hal::SyncCounter sync_;
  std::size_t sync_line_ = 0;
  std::uint8_t drives_ = 0, camera_ = 0, setpoints_ = 0;
  bool have_time_ = false;
  hal::Nanos last_time_{};
};

}  // namespace

LogCheckReport check_log(std::istream& in, const LogCheckOptions& options) {
  LogCheckReport r;
  Checker c(options, r);
  hal::CandumpReader reader(in);
  hal::CandumpRecord rec;
  for (;;) {
    const hal::CandumpReader::Step step = reader.next(rec);
    if (step.outcome == hal::CandumpReader::Outcome::EndOfInput) break;
    if (step.outcome == hal::CandumpReader::Outcome::Malformed) {
      ++r.malformed_lines;
      c.problem(step.line, "malformed log line (" + std::string(hal::to_string(step.error)) + ")");
      continue;
    }
    c.record(rec, step.line);
  }
  r.lines = reader.lines_read();
  c.finish(r.lines);
  return r;
}

std::string LogCheckReport::summary() const {
  std::string s;
  char b[256];
  std::snprintf(b, sizeof b,
                "%zu records (%zu lines, %zu malformed), %zu SYNCs: %zu fully answered, %zu missing replies, "
                "%zu missing set-points\n",
                records, lines, malformed_lines, syncs, cycles_fully_answered, cycles_missing_replies,
                cycles_missing_setpoints);
  s += b;
  std::snprintf(b, sizeof b,
                "replies %zu (%zu for another SYNC, %zu duplicate), set-points %zu (%zu for another SYNC, %zu "
                "duplicate)\n",
                replies, replies_wrong_sync, replies_duplicate, setpoints, setpoints_wrong_sync, setpoints_duplicate);
  s += b;
  std::snprintf(b, sizeof b,
                "NMT %zu, trial control %zu, trial status %zu, SDO %zu, EMCY %zu (%zu errors), undecodable %zu, "
                "unknown %zu, error frames %zu, timestamps backwards %zu\n",
                nmt, trial_control, trial_status, sdo, emcy, emcy_errors, undecodable_frames, unknown_frames,
                error_frames, timestamps_backwards);
  s += b;
  s += "heartbeats:";
  for (std::uint8_t n : kHeartbeatNodes) {
    std::snprintf(b, sizeof b, " %02X:%llu%s(max gap %.0f ms)", static_cast<unsigned>(n),
                  static_cast<unsigned long long>(heartbeats[n].count), heartbeats[n].boot_up ? "+boot " : " ",
                  static_cast<double>(heartbeats[n].max_gap) * 1e-6);
    s += b;
  }
  s += "\n";
  if (problem_count > 0) {
    std::snprintf(b, sizeof b, "%zu problem(s):\n", problem_count);
    s += b;
    for (const std::string& p : problems) s += "  " + p + "\n";
    if (problems.size() < problem_count) s += "  ...\n";
  }
  return s;
}

}  // namespace ilc::canopen
