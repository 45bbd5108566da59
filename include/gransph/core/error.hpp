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

}  // namespace gransph
