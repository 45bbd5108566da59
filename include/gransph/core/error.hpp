#pragma once
#include <stdexcept>
#include <string>

namespace gransph {

/// Bad input: a case file, a command-line override or a parameter. The message names the file,
/// line and key (or the option) so a user can fix it without reading the code.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A run that cannot continue: a non-finite value, a collapsed time step, a failed return mapping.
/// The message names the step, time, particle, body and field.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Output that could not be written: a full disk, a file-size limit, a directory removed or made
/// read-only mid-run. The message names the file and the system's reason. Not the user's input
/// and not the physics: its own exit code (README "Exit codes").
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gransph
