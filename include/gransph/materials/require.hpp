#pragma once
// Parameter validation shared by the laws' constructors.

namespace gransph::materials {

/// Throw std::invalid_argument("name = value must be range") unless ok and value is finite.
/// The case reader turns it into an error naming the file, line and key.
void require_param(bool ok, const char* name, double value, const char* range);

}  // namespace gransph::materials
