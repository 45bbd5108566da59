#pragma once
// The per-particle internal variables of a law: one row per variable with its output name, the
// State member, its unit and meaning. The particle set stores each variable as one array of
// doubles (particles::StateBlock); the packing to and from a State is derived here from the
// member's type, so an enum member (AnandGu's active set) is converted in this one place.
#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace gransph::materials {

/// One internal variable: State member of type T (a double or an enum).
template <class S, class T>
struct StateField {
  std::string_view name;
  T S::*member;
  std::string_view unit;  ///< SI; "1" for a pure number, "-" for a label (an enum)
  std::string_view description;
};

template <class S, class... T>
struct StateLayout {
  std::tuple<StateField<S, T>...> fields;
  constexpr explicit StateLayout(StateField<S, T>... f) : fields(f...) {}
  static constexpr std::size_t size = sizeof...(T);
  using Values = std::array<double, size>;

  constexpr std::array<std::string_view, size> names() const {
    return std::apply([](const auto&... f) { return std::array<std::string_view, size>{f.name...}; }, fields);
  }
  constexpr std::array<std::string_view, size> units() const {
    return std::apply([](const auto&... f) { return std::array<std::string_view, size>{f.unit...}; }, fields);
  }
  constexpr std::array<std::string_view, size> descriptions() const {
    return std::apply([](const auto&... f) { return std::array<std::string_view, size>{f.description...}; }, fields);
  }
  /// The State's variables as doubles, in the layout's order.
  constexpr Values pack(const S& s) const {
    return std::apply([&](const auto&... f) { return Values{to_double(s.*f.member)...}; }, fields);
  }
  constexpr void unpack(S& s, const Values& v) const {
    [&]<std::size_t... K>(std::index_sequence<K...>) { ((from_double(s.*std::get<K>(fields).member, v[K])), ...); }
    (std::make_index_sequence<size>{});
  }

 private:
  template <class T1>
  static constexpr double to_double(T1 x) {
    if constexpr (std::is_enum_v<T1>)
      return static_cast<double>(static_cast<std::underlying_type_t<T1>>(x));
    else
      return x;
  }
  template <class T1>
  static constexpr void from_double(T1& x, double v) {
    if constexpr (std::is_enum_v<T1>)
      x = static_cast<T1>(static_cast<std::underlying_type_t<T1>>(v));
    else
      x = v;
  }
};

/// A law's layout with the static members the material-point contract uses: state_names, pack,
/// unpack. Laws with internal variables derive from it.
template <class State, auto& Layout>
struct StateVariables {
  static constexpr auto state_names = Layout.names();
  static constexpr auto state_units = Layout.units();
  static constexpr auto state_descriptions = Layout.descriptions();
  static auto pack(const State& s) { return Layout.pack(s); }
  static void unpack(State& s, const typename std::decay_t<decltype(Layout)>::Values& v) { Layout.unpack(s, v); }
};

}  // namespace gransph::materials
