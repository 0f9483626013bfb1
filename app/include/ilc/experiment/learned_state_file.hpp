// The learned-state file of `--state FILE` (ilc-demo, ilc-train): the
// ILC-NN controller's learned state (core's learned_state_codec.hpp) in a
// file that is replaced atomically (hal/storage's replace_file: temporary
// file, fsync, rename, directory fsync) after every completed trial, so a
// kill at any moment leaves the state of the last or the one before, never
// an unreadable file. docs/persistence.md has the format and the semantics.
//
//   load_learned_state_file(path, c)   before the first trial: false if there
//                                      is no file (a fresh start); otherwise
//                                      c resumes from it, or StateFileError
//                                      says why the file is refused (damaged,
//                                      truncated, or made with another
//                                      configuration: the field is named)
//   save_learned_state_file(path, c)   after a trial: replaces the file or
//                                      throws StateFileError (never silent)
//
// Defined for the experiment's two ILC-NN controllers (constant and
// first-order kernel, ExperimentRunner::Ilc).
#pragma once

#include <stdexcept>
#include <string>

namespace ilc::experiment {

class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Why a state file made by a configuration in another way than this one is
// refused, for the field that differs ("params" -> the ilc.* settings, ...).
// Empty for a field the codec does not name.
std::string state_field_hint(const char* field);

// Checks, before anything runs, that the state can be saved at `path`: an
// existing file must be a regular file, else its directory must exist and be
// writable. Throws StateFileError.
void check_state_path(const std::string& path);

template <typename Controller>
bool load_learned_state_file(const std::string& path, Controller& c);

template <typename Controller>
void save_learned_state_file(const std::string& path, const Controller& c);

// The --state option's lines for --help (the same in ilc-demo and ilc-train).
const char* state_option_help();

}  // namespace ilc::experiment
