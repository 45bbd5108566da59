#pragma once
// The list of laws a case file can name. A body's law is visited once per step (std::visit) and
// the per-particle loop is a template on the law: no virtual call per particle or pair.
#include <array>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "gransph/materials/anand_gu.hpp"
#include "gransph/materials/elastic.hpp"
#include "gransph/materials/johnson_cook.hpp"
#include "gransph/materials/parameters.hpp"
#include "gransph/materials/update.hpp"
#include "gransph/materials/von_mises.hpp"
#include "gransph/materials/zerilli_armstrong.hpp"

namespace gransph::materials {

/// What the solver, the point driver, the case reader and set_parameter need of a law (the
/// material-point contract): its case-file name `model`; Params with the parameter table
/// `parameters` (rows of Parameter<Params>), from which the law is built and checked; a State
/// with the stress; the initial state; the pure step `update(state, D, W, dt) const` returning
/// the end-of-step state and a Status; the longitudinal and bulk wave speeds at a density; the
/// stored elastic energy; the contact stiffness. Internal variables, if any, are described by
/// `state_names` with `pack`/`unpack` (a StateLayout).
template <class L>
concept MaterialLaw = requires(const L& law, const typename L::Params& p, const typename L::State& s, const Mat3& T,
                               double x) {
  { L::model } -> std::convertible_to<std::string_view>;
  { L::parameters[0] } -> std::convertible_to<const Parameter<typename L::Params>&>;
  {L(p)};
  { law.params() } -> std::convertible_to<const typename L::Params&>;
  { s.stress } -> std::convertible_to<Mat3>;
  { law.initial_state() } -> std::same_as<typename L::State>;
  { law.update(s, T, T, x) } -> std::same_as<Update<typename L::State>>;
  { law.wave_speed(s, x) } -> std::convertible_to<double>;
  { law.bulk_sound_speed(s, x) } -> std::convertible_to<double>;
  { law.stored_energy(s) } -> std::convertible_to<double>;
  { law.contact_modulus(s) } -> std::convertible_to<double>;
};

/// A list of laws: the variant of them, their case-file names (each law's own `model`, in the
/// list's order) and a loop over them, all from one list.
template <MaterialLaw... L>
struct LawList {
  using Variant = std::variant<L...>;
  static constexpr std::array<std::string_view, sizeof...(L)> names{L::model...};
  /// f.template operator()<L>() for each law, in order.
  template <class F>
  static void for_each(F&& f) {
    (f.template operator()<L>(), ...);
  }
};

/// Every law, once: the variant, kModelNames and the reader's dispatch come from here.
using Laws = LawList<Elastic, ZerilliArmstrong, AnandGu, VonMises, JohnsonCook>;
using Law = Laws::Variant;
/// The case-file names of the laws, in the order of Law's alternatives.
inline constexpr auto kModelNames = Laws::names;

struct Material {
  std::string name;
  Law law;
  /// The density a body of this material starts at by default, kg/m^3.
  double density() const {
    return std::visit(
        [](const auto& l) {
          if constexpr (requires { l.density(); })
            return l.density();
          else
            return l.params().density;
        },
        law);
  }
  /// The case-file name of the law ("elastic", "zerilli_armstrong", "anand_gu", "von_mises", "johnson_cook").
  const char* model_name() const { return kModelNames[law.index()].data(); }
};

/// The parameters of the law `model` (its case-file keys; an [eos] table's as table "eos"), in
/// the order of its table. InputError for an unknown model.
std::vector<ParameterInfo> law_parameters(std::string_view model);
/// The parameter `name` of the law `model`: a key of the material table, or "eos.<key>" for
/// one of its [eos] table. nullopt when the law has none of that name.
std::optional<ParameterInfo> find_parameter(std::string_view model, std::string_view name);
/// The same, or InputError "the law M has no parameter 'x'" naming the nearest one.
ParameterInfo parameter_info(std::string_view model, std::string_view name);
/// The value of a parameter (names as for find_parameter) of the material's law.
double get_parameter(const Material& m, std::string_view name);
/// Set a parameter (names as for find_parameter) of the material's law and rebuild the law from
/// its Params. InputError for an unknown name (naming the nearest), a law without an [eos] for
/// "eos.<key>", or a value outside the parameter's range or relations (the law's validation
/// message, "name = value must be ..."); the material is then unchanged. anand_gu's
/// solid_density and initial_relative_density also move Material::density(); the bodies of an
/// io::Case already read keep the density they were read with.
void set_parameter(Material& m, std::string_view name, double value);

/// Every law's parameter table and state variables in Markdown (`gransph laws`; the block of
/// cases/materials/README.md between its "gransph laws" markers is this text).
std::string law_tables_markdown();

}  // namespace gransph::materials

#include "gransph/materials/outputs.hpp"
#include "gransph/particles/particle_set.hpp"

namespace gransph::materials {

/// The law's State of particle i (a real particle), gathered from the particle set: the stress,
/// the SPH density and specific internal energy for laws that take them as inputs, and the
/// law's internal variables (`Law::state_names`) from the body's StateBlock.
template <class Law>
typename Law::State load_state(const Law&, const particles::ParticleSet& p, Index i) {
  typename Law::State s;
  s.stress = p.stress[static_cast<std::size_t>(i)];
  if constexpr (requires { s.density; }) s.density = p.rho[static_cast<std::size_t>(i)];
  if constexpr (requires { s.energy; }) s.energy = p.e[static_cast<std::size_t>(i)];
  if constexpr (requires { Law::state_names; }) {
    const auto b = static_cast<std::size_t>(p.body[static_cast<std::size_t>(i)]);
    const auto local = static_cast<std::size_t>(i - p.bodies[b].begin);
    std::array<double, Law::state_names.size()> v;
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = p.state[b].fields[k][local];
    Law::unpack(s, v);
  }
  return s;
}

/// Scatter a State back into the particle set: stress and internal variables. Density and
/// internal energy belong to the SPH equations (continuity, energy) and are not written.
template <class Law>
void store_state(const Law&, particles::ParticleSet& p, Index i, const typename Law::State& s) {
  p.stress[static_cast<std::size_t>(i)] = s.stress;
  if constexpr (requires { Law::state_names; }) {
    const auto b = static_cast<std::size_t>(p.body[static_cast<std::size_t>(i)]);
    const auto local = static_cast<std::size_t>(i - p.bodies[b].begin);
    const auto v = Law::pack(s);
    for (std::size_t k = 0; k < v.size(); ++k) p.state[b].fields[k][local] = v[k];
  }
}

/// The StateBlock of a body of `n` particles with this law: its internal variables, each at the
/// law's initial value.
template <class Law>
particles::StateBlock initial_block(const Law& law, Index n) {
  particles::StateBlock blk;
  if constexpr (requires { Law::state_names; }) {
    const auto v = Law::pack(law.initial_state());
    for (std::size_t k = 0; k < v.size(); ++k) {
      blk.names.emplace_back(Law::state_names[k]);
      blk.fields.emplace_back(static_cast<std::size_t>(n), v[k]);
    }
  }
  return blk;
}

}  // namespace gransph::materials
