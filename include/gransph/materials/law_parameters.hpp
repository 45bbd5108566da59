#pragma once
// A law's whole parameter check from its tables: its rows (`L::parameters`), the rows of its
// [eos] table when it has one (kMieGruneisenParameters; reported as "eos.<key>"), then its
// relations (`L::relations`, if any).
#include <optional>
#include <type_traits>

#include "gransph/materials/mie_gruneisen.hpp"
#include "gransph/materials/parameters.hpp"

namespace gransph::materials {

/// The EOS of a law's Params: the member `eos` (required) or the optional's value; nullptr if
/// the law has none.
template <class P>
const MieGruneisen* eos_of(const P& p) {
  if constexpr (requires { p.eos; }) {
    if constexpr (std::is_same_v<std::decay_t<decltype(p.eos)>, MieGruneisen>)
      return &p.eos;
    else
      return p.eos ? &*p.eos : nullptr;
  } else {
    return nullptr;
  }
}
template <class P>
MieGruneisen* eos_of(P& p) {
  return const_cast<MieGruneisen*>(eos_of(static_cast<const P&>(p)));
}

template <class L>
std::optional<Violation> check_parameters(const typename L::Params& p) {
  if (auto v = check_rows(p, L::parameters)) return v;
  if (const MieGruneisen* e = eos_of(p))
    if (auto v = check_rows(*e, kMieGruneisenParameters)) {
      v->key = "eos." + v->key;
      return v;
    }
  if constexpr (requires { L::relations; }) return check_relations(p, L::relations);
  return std::nullopt;
}

}  // namespace gransph::materials
