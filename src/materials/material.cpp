#include "gransph/materials/material.hpp"

#include <cstdio>
#include <type_traits>

#include "gransph/core/edit_distance.hpp"
#include "gransph/core/error.hpp"
#include "gransph/materials/law_parameters.hpp"

namespace gransph::materials {
namespace {

constexpr std::string_view kEos = "eos.";

/// Whether the law's Params carry an EOS (required or optional).
template <class L>
constexpr bool has_eos() {
  return requires(typename L::Params p) { p.eos; };
}

/// The rows of L as infos, the [eos] rows (table "eos") after them.
template <class L>
std::vector<ParameterInfo> infos() {
  std::vector<ParameterInfo> out;
  for (const auto& r : L::parameters) out.push_back(r.info());
  if constexpr (has_eos<L>())
    for (const auto& r : kMieGruneisenParameters) {
      ParameterInfo i = r.info();
      i.table = "eos";
      out.push_back(i);
    }
  return out;
}

/// f.template operator()<L>() for the law named `model`; InputError if there is none.
template <class F>
void with_model(std::string_view model, F&& f) {
  bool found = false;
  Laws::for_each([&]<class L>() {
    if (!found && L::model == model) {
      found = true;
      f.template operator()<L>();
    }
  });
  if (!found) {
    std::string known;
    for (const auto n : kModelNames) known += (known.empty() ? "" : ", ") + std::string(n);
    throw InputError("unknown law '" + std::string(model) + "' (laws: " + known + ")");
  }
}

/// The member of p named `name` ("eos.<key>" for the EOS's), or nullptr; `no_eos` is set when the
/// name is an EOS key of a law whose Params have no EOS set.
template <class L>
double* slot(typename L::Params& p, std::string_view name, bool& no_eos) {
  no_eos = false;
  if (name.starts_with(kEos)) {
    const std::string_view key = name.substr(kEos.size());
    if constexpr (has_eos<L>()) {
      for (const auto& r : kMieGruneisenParameters)
        if (r.name == key) {
          MieGruneisen* e = eos_of(p);
          if (!e) {
            no_eos = true;
            return nullptr;
          }
          return &(e->*r.member);
        }
    }
    return nullptr;
  }
  for (const auto& r : L::parameters)
    if (r.name == name) return &(p.*r.member);
  return nullptr;
}

[[noreturn]] void unknown(std::string_view model, std::string_view name) {
  std::string hint;
  std::size_t best = 3;
  for (const auto& i : law_parameters(model)) {
    const std::string full = i.table.empty() ? std::string(i.name) : std::string(i.table) + "." + std::string(i.name);
    const std::size_t d = edit_distance(full, name);
    if (d < best) {
      best = d;
      hint = " (a misspelling of '" + full + "'?)";
    }
  }
  throw InputError("the law " + std::string(model) + " has no parameter '" + std::string(name) + "'" + hint);
}

}  // namespace

std::vector<ParameterInfo> law_parameters(std::string_view model) {
  std::vector<ParameterInfo> out;
  with_model(model, [&]<class L>() { out = infos<L>(); });
  return out;
}

std::optional<ParameterInfo> find_parameter(std::string_view model, std::string_view name) {
  for (const auto& i : law_parameters(model)) {
    if (i.table.empty() ? i.name == name
                        : name.size() == i.table.size() + 1 + i.name.size() && name.starts_with(i.table) &&
                              name[i.table.size()] == '.' && name.ends_with(i.name))
      return i;
  }
  return std::nullopt;
}

ParameterInfo parameter_info(std::string_view model, std::string_view name) {
  if (auto i = find_parameter(model, name)) return *i;
  unknown(model, name);
}

double get_parameter(const Material& m, std::string_view name) {
  return std::visit(
      [&](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        auto p = law.params();
        bool no_eos = false;
        const double* v = slot<L>(p, name, no_eos);
        if (no_eos) throw InputError("the " + std::string(L::model) + " material \"" + m.name + "\" has no [eos]");
        if (!v) unknown(L::model, name);
        return *v;
      },
      m.law);
}

void set_parameter(Material& m, std::string_view name, double value) {
  std::visit(
      [&](auto& law) {
        using L = std::decay_t<decltype(law)>;
        auto p = law.params();
        bool no_eos = false;
        double* v = slot<L>(p, name, no_eos);
        if (no_eos) throw InputError("the " + std::string(L::model) + " material \"" + m.name + "\" has no [eos]");
        if (!v) unknown(L::model, name);
        *v = value;
        // The reader gives an EOS the material's density as its rho0; so does this.
        if constexpr (has_eos<L>())
          if (MieGruneisen* e = eos_of(p); e && name == "density") e->rho0 = p.density;
        if (auto bad = check_parameters<L>(p)) throw InputError(bad->message);
        law = L(p);
      },
      m.law);
}

namespace {

std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

template <class L>
void law_markdown(std::string& out) {
  out += "#### `" + std::string(L::model) + "`\n\n| key | unit | range | meaning |\n|---|---|---|---|\n";
  const typename L::Params defaults{};
  for (const auto& r : L::parameters) {
    out += "| `" + std::string(r.name) + "` | " + std::string(r.unit) + " | " + r.range.text() + " | " +
           std::string(r.description);
    if (r.need == Need::optional) out += " (optional, default " + g(defaults.*r.member) + ")";
    // The discovery workflow's prior, where one is stated.
    const ParameterInfo i = r.info();
    if (i.plausible.lower_kind != Bound::none || i.plausible.upper_kind != Bound::none)
      out += "; plausible " + i.plausible.text() + (i.calibrated ? ", calibrated " + g(*i.calibrated) : "");
    out += " |\n";
  }
  if constexpr (has_eos<L>()) {
    const bool required = std::is_same_v<std::decay_t<decltype(defaults.eos)>, MieGruneisen>;
    for (const auto& r : kMieGruneisenParameters)
      out += "| `eos." + std::string(r.name) + "` | " + std::string(r.unit) + " | " + r.range.text() + " | " +
             std::string(r.description) + (required ? "" : " (with an optional [eos])") + " |\n";
  }
  if constexpr (requires { L::state_names; }) {
    out += "\nState per particle:\n\n| variable | unit | meaning |\n|---|---|---|\n";
    for (std::size_t k = 0; k < L::state_names.size(); ++k)
      out += "| `" + std::string(L::state_names[k]) + "` | " + std::string(L::state_units[k]) + " | " +
             std::string(L::state_descriptions[k]) + " |\n";
  }
}

}  // namespace

std::string law_tables_markdown() {
  std::string out;
  Laws::for_each([&]<class L>() {
    if (!out.empty()) out += "\n";
    law_markdown<L>(out);
  });
  return out;
}

}  // namespace gransph::materials
