#include "ilc/experiment/learned_state_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "ilc/core/learned_state_codec.hpp"
#include "ilc/experiment/experiment_runner.hpp"
#include "ilc/hal/storage/atomic_file_store.hpp"

namespace ilc::experiment {
namespace {

// A learned state of the experiment's sizes is 1-2 MB; a file far larger is
// not one (and is not read into memory).
constexpr std::size_t kMaxStateFileBytes = 64u << 20;

std::uint32_t le32(const std::vector<unsigned char>& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}

// "(the file has X, this run Y)" for the header fields that are numbers.
template <typename Controller>
std::string field_values(LearnedStateStatus s, const std::vector<unsigned char>& b, const Controller& c) {
  using Codec = LearnedStateCodec<typename Controller::Model>;
  auto both = [](unsigned long file, unsigned long here) {
    return " (the file has " + std::to_string(file) + ", this run " + std::to_string(here) + ")";
  };
  switch (s) {
    case LearnedStateStatus::kVersionMismatch: return both(b[8] | b[9] << 8, Codec::kVersion);
    case LearnedStateStatus::kScalarMismatch: return both(b[10], sizeof(typename Controller::Scalar));
    case LearnedStateStatus::kKernelMismatch: return both(b[11], Codec::kKernelState);
    case LearnedStateStatus::kNMismatch: return both(le32(b, 12), Controller::kN);
    case LearnedStateStatus::kMMismatch: return both(le32(b, 16), Controller::kM);
    case LearnedStateStatus::kLMismatch: return both(le32(b, 20), Controller::kL);
    case LearnedStateStatus::kKMismatch: return both(le32(b, 24), Controller::kK);
    case LearnedStateStatus::kLengthMismatch: return both(le32(b, 28), static_cast<unsigned long>(c.length()));
    default: return "";
  }
}

std::string refused(const std::string& path, const std::string& why) {
  return "--state " + path + ": refused, nothing was trained: " + why;
}

}  // namespace

std::string state_field_hint(const char* field) {
  const std::string f = field;
  if (f == "version") return "another format version";
  if (f == "scalar") return "a float controller's state, this one is double (or the other way round)";
  if (f == "kernel") return "another learning kernel";
  if (f == "n" || f == "m" || f == "L" || f == "K") return "a controller of other dimensions (another program build)";
  if (f == "length") return "a demonstration of another length in samples (the scenario, sim.*)";
  if (f == "params")
    return "other controller parameters (the ilc.* settings, or the demonstration's sample period)";
  if (f == "model")
    return "another desired trajectory or other bounds (the scenario sim.*, bounds.fraction)";
  return "";
}

void check_state_path(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) throw StateFileError("--state " + path + ": not a regular file");
    return;
  }
  if (errno != ENOENT) throw StateFileError("--state " + path + ": " + std::strerror(errno));
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw StateFileError("--state " + path + ": the file cannot be created in " + dir + ": " + std::strerror(errno));
}

template <typename Controller>
bool load_learned_state_file(const std::string& path, Controller& c) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return false;
    throw StateFileError("--state " + path + ": " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) throw StateFileError("--state " + path + ": not a regular file");
  const auto file_size = static_cast<std::size_t>(st.st_size);
  if (file_size > kMaxStateFileBytes)
    throw StateFileError(refused(path, std::to_string(file_size) + " bytes is not a learned state of this program"));
  std::vector<unsigned char> buf(file_size + 1);  // + 1: a file that grew meanwhile is seen as too large
  std::size_t size = 0;
  const hal::storage::FileError e = hal::storage::read_file(path, buf.data(), buf.size(), size);
  if (e.status != hal::storage::StoreStatus::kOk)
    throw StateFileError("--state " + path + ": cannot read it: " + hal::storage::describe(e));
  buf.resize(size);
  const LearnedStateStatus s = c.load_learned_state(buf.data(), buf.size());
  if (s == LearnedStateStatus::kOk) return true;
  const char* field = field_name(s);
  std::string why;
  if (s == LearnedStateStatus::kBadMagic) {
    why = "not a learned-state file (bad magic)";
  } else if (s == LearnedStateStatus::kTruncated || s == LearnedStateStatus::kTrailingBytes ||
             s == LearnedStateStatus::kCrcMismatch) {
    why = std::string("the file is damaged: ") + to_string(s) + " (" + std::to_string(size) + " bytes)";
  } else if (field[0] != '\0') {
    why = std::string("made with another configuration: field '") + field + "' differs" + field_values(s, buf, c) +
          ": " + state_field_hint(field);
  } else {
    why = std::string("the file's content is invalid: ") + to_string(s);
  }
  throw StateFileError(refused(path, why));
}

template <typename Controller>
void save_learned_state_file(const std::string& path, const Controller& c) {
  std::vector<unsigned char> buf(Controller::learned_state_size());
  std::size_t size = 0;
  const LearnedStateStatus s = c.save_learned_state(buf.data(), buf.size(), size);
  if (s != LearnedStateStatus::kOk)
    throw StateFileError("--state " + path + ": cannot encode the learned state: " + to_string(s));
  const hal::storage::FileError e = hal::storage::replace_file(path, buf.data(), size);
  if (e.status != hal::storage::StoreStatus::kOk)
    throw StateFileError("--state " + path + ": cannot save the learned state: " + hal::storage::describe(e));
}

template bool load_learned_state_file(const std::string&, ExperimentRunner::Ilc&);
template void save_learned_state_file(const std::string&, const ExperimentRunner::Ilc&);
template bool load_learned_state_file(const std::string&, TwoCameraExperimentRunner::Ilc&);
template void save_learned_state_file(const std::string&, const TwoCameraExperimentRunner::Ilc&);

const char* state_option_help() {
  return "  --state FILE      the ILC-NN controller's learned state (docs/persistence.md): if FILE\n"
         "                    exists, ILC-NN resumes from it and its trial numbers continue (trials\n"
         "                    N+1.. after N); after every completed ILC-NN trial FILE is replaced\n"
         "                    atomically. A FILE made with another configuration (the ilc.*\n"
         "                    settings, the trajectory, the bounds, the sizes) is refused naming the\n"
         "                    field that differs; a damaged or truncated one is refused; then\n"
         "                    nothing is trained (exit 2). A FILE that cannot be written is an\n"
         "                    error (exit 4). Broyden keeps no learned state: it runs its trials\n"
         "                    1..N afresh in every run, with or without --state.\n";
}

}  // namespace ilc::experiment
