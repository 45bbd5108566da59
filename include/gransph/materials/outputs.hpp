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

/// The density of a particle's permanent (plastic) state over its initial density: the contact's
/// spacing is sqrt(m / (rho_0 x this)). 1 for laws whose plastic flow keeps the volume.
template <class Law>
double permanent_compaction(const Law& law, const typename Law::State& s) {
  if constexpr (requires { law.permanent_compaction(s); })
    return law.permanent_compaction(s);
  else
    return 1.0;
}

}  // namespace gransph::materials
