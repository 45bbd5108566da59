#pragma once
// A law's output-only state fields: values no update reads (the Anand-Gu yield functions), which
// the writers fill just before they write (VTK frames, the point driver's rows) instead of every
// step computing them.

namespace gransph::materials {

/// Fill a State's output-only fields; the laws that have some define `derive(State&) const`.
template <class Law>
void derive_outputs(const Law& law, typename Law::State& s) {
  if constexpr (requires { law.derive(s); }) law.derive(s);
}

}  // namespace gransph::materials
