// The laws' parameter tables: each Params member in exactly one row, the bounds as the rows
// state them, and the API the discovery sets parameters through (set_parameter by case-file name).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/materials/law_parameters.hpp"
#include "gransph/materials/material.hpp"

using namespace gransph;
using namespace gransph::materials;

namespace {

/// A valid Params of each law (the defaults, but Elastic's, which are zero).
template <class L>
typename L::Params valid() {
  typename L::Params p;
  if constexpr (std::is_same_v<L, Elastic>) p = {7850.0, 200e9, 0.3};
  return p;
}

/// The byte offset of a member in its struct.
template <class P>
std::ptrdiff_t offset(double P::*m) {
  static P p{};
  return reinterpret_cast<const char*>(&(p.*m)) - reinterpret_cast<const char*>(&p);
}

/// The bytes of a Params before its EOS member (or all of it): its doubles.
template <class L>
std::size_t doubles_size() {
  using P = typename L::Params;
  if constexpr (requires(P p) { p.eos; })
    return offsetof(P, eos);
  else
    return sizeof(P);
}

/// A value just beyond a bound, on the wrong side.
double outside(double bound, bool below) {
  const double d = std::max(1e-6 * std::abs(bound), 1e-9);
  return below ? bound - d : bound + d;
}

}  // namespace

TEST_CASE("law tables: every double member of Params in exactly one row, every name once") {
  Laws::for_each([]<class L>() {
    CAPTURE(std::string(L::model));
    std::set<std::ptrdiff_t> offsets;
    std::set<std::string_view> names;
    for (const auto& r : L::parameters) {
      CHECK(offsets.insert(offset(r.member)).second);
      CHECK(names.insert(r.name).second);
      CHECK(!r.unit.empty());
      CHECK(!r.description.empty());
    }
    // Offsets 0, 8, 16, ...: the rows cover the struct's doubles, and nothing else.
    CHECK(offsets.size() * sizeof(double) == doubles_size<L>());
    CHECK(*offsets.rbegin() == static_cast<std::ptrdiff_t>(doubles_size<L>() - sizeof(double)));
  });
  std::set<std::ptrdiff_t> eos;
  for (const auto& r : kMieGruneisenParameters) eos.insert(offset(r.member));
  // rho0 (offset 0) is the material's density, not a key of [eos].
  CHECK(eos.size() * sizeof(double) == sizeof(MieGruneisen) - sizeof(double));
  CHECK(!eos.count(0));
}

TEST_CASE("law tables: each bound rejects beyond it and, when closed, accepts on it") {
  Laws::for_each([]<class L>() {
    for (const auto& r : L::parameters) {
      CAPTURE(std::string(L::model) + "." + std::string(r.name));
      const auto check_side = [&](double bound, Bound kind, bool lower) {
        if (kind == Bound::none) return;
        auto p = valid<L>();
        p.*r.member = outside(bound, lower);
        const auto v = check_parameters<L>(p);
        REQUIRE(v);
        CHECK(v->key == r.name);
        CHECK(v->message.find(std::string(r.name) + " = ") == 0);
        // On the bound, the rows alone (a relation may still refuse it: c1 = c5 = 0).
        p.*r.member = bound;
        const auto at = check_rows(p, L::parameters);
        if (kind == Bound::open) {
          REQUIRE(at);
          CHECK(at->key == r.name);
        } else {
          CHECK(!at);
        }
      };
      check_side(r.range.lower, r.range.lower_kind, true);
      check_side(r.range.upper, r.range.upper_kind, false);
    }
    CHECK(!check_parameters<L>(valid<L>()));
  });
}

TEST_CASE("law tables: the messages keep the validation's form") {
  CHECK(ParameterInfo{"density", "kg/m^3", above(0), ""}.violation(0) == "density = 0 must be > 0 (kg/m^3)");
  CHECK(ParameterInfo{"poisson_ratio", "1", between(-1, Bound::open, 0.5, Bound::open), ""}.violation(0.7) ==
        "poisson_ratio = 0.7 must be in (-1, 0.5)");
  CHECK(ParameterInfo{"eta_m", "1", between(0, Bound::closed, 1, Bound::open), ""}.violation(1) ==
        "eta_m = 1 must be in [0, 1)");
  CHECK(ParameterInfo{"c3", "1/K", at_least(0), ""}.violation(-1) == "c3 = -1 must be >= 0 (1/K)");
  auto p = valid<AnandGu>();
  p.cohesion_a = 2 * p.s_star;
  CHECK_THROWS_WITH_AS(AnandGu{p}, "cohesion_a = 1e+09 must be < s_star (the tension limit needs c < s*)",
                       std::invalid_argument);
}

TEST_CASE("set_parameter: by case-file name, checked, the law rebuilt") {
  Material ag{"al2o3", AnandGu(valid<AnandGu>())};
  set_parameter(ag, "relaxation_time", 2e-9);
  CHECK(get_parameter(ag, "relaxation_time") == 2e-9);
  CHECK(std::get<AnandGu>(ag.law).params().relaxation_time == 2e-9);
  set_parameter(ag, "initial_relative_density", 0.5);
  CHECK(std::get<AnandGu>(ag.law).initial_state().eta == 0.5);
  CHECK(ag.density() == doctest::Approx(0.5 * 3970.0));
  // Out of range: the law's message, the material unchanged.
  CHECK_THROWS_WITH_AS(set_parameter(ag, "h_mu", -1.0), "h_mu = -1 must be >= 0", InputError);
  CHECK(get_parameter(ag, "h_mu") == 300.0);
  // A relation between keys.
  CHECK_THROWS_WITH_AS(set_parameter(ag, "s_star", 1e6), doctest::Contains("cohesion_a = 1e+07 must be < s_star"),
                       InputError);
  // An unknown name names the nearest.
  CHECK_THROWS_WITH_AS(set_parameter(ag, "h_mux", 1.0),
                       "the law anand_gu has no parameter 'h_mux' (a misspelling of 'h_mu'?)", InputError);
  CHECK_THROWS_WITH_AS(set_parameter(ag, "eos.sound_speed", 1.0), "the law anand_gu has no parameter 'eos.sound_speed'",
                       InputError);

  Material cu{"copper", ZerilliArmstrong(valid<ZerilliArmstrong>())};
  set_parameter(cu, "eos.sound_speed", 4000.0);
  CHECK(std::get<ZerilliArmstrong>(cu.law).params().eos.c == 4000.0);
  CHECK_THROWS_WITH_AS(set_parameter(cu, "eos.sound_speed", 0.0), "sound_speed = 0 must be > 0 (m/s)", InputError);
  set_parameter(cu, "density", 8900.0);  // the EOS's rho0 follows, as the reader sets it
  CHECK(std::get<ZerilliArmstrong>(cu.law).params().eos.rho0 == 8900.0);
  CHECK_THROWS_WITH_AS(set_parameter(cu, "eos.sound_sped", 1.0), doctest::Contains("'eos.sound_speed'?"), InputError);

  Material jc{"steel", JohnsonCook(valid<JohnsonCook>())};
  CHECK_THROWS_WITH_AS(set_parameter(jc, "eos.s1", 1.5), "the johnson_cook material \"steel\" has no [eos]",
                       InputError);
}

TEST_CASE("find_parameter: the bounds by name") {
  const auto tr = find_parameter("anand_gu", "relaxation_time");
  REQUIRE(tr);
  CHECK(tr->unit == "s");
  CHECK(tr->range.lower == 0.0);
  CHECK(tr->range.lower_kind == Bound::closed);
  CHECK(tr->range.upper_kind == Bound::none);
  const auto c = find_parameter("zerilli_armstrong", "eos.sound_speed");
  REQUIRE(c);
  CHECK(c->table == "eos");
  CHECK(c->range.lower_kind == Bound::open);
  CHECK(!find_parameter("anand_gu", "sound_speed"));
  CHECK(!find_parameter("elastic", "eos.sound_speed"));
  CHECK_THROWS_WITH_AS(parameter_info("von_mises", "yeld_stress"), doctest::Contains("'yield_stress'?"), InputError);
  CHECK_THROWS_AS(law_parameters("plasticine"), InputError);
  CHECK(law_parameters("anand_gu").size() == 22 + 3);  // Table 3 and eta0, and the internal length's three
  CHECK(law_parameters("zerilli_armstrong").size() == 12 + 6);
}

TEST_CASE("README: the law tables are the laws' own") {
  std::ifstream f(std::string(GRANSPH_SOURCE_DIR) + "/cases/materials/README.md");
  REQUIRE(f);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const std::string begin = "<!-- begin: gransph laws -->\n", end = "<!-- end: gransph laws -->";
  const auto b = text.find(begin), e = text.find(end);
  REQUIRE(b != std::string::npos);
  REQUIRE(e != std::string::npos);
  // Regenerate with: build/gransph laws (and paste between the markers).
  CHECK(text.substr(b + begin.size(), e - b - begin.size()) == law_tables_markdown());

  // The table of the shipped sets' values names keys of anand_gu only, each once.
  const auto v = text.find("### Values of the shipped sets");
  REQUIRE(v != std::string::npos);
  std::istringstream rows(text.substr(v, text.find("\n\n**", v) - v));
  std::set<std::string> seen;
  for (std::string line; std::getline(rows, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string keys = line.substr(2, line.find(" |", 2) - 2);
    for (std::size_t at = keys.find('`'); at != std::string::npos; at = keys.find('`', keys.find('`', at + 1) + 1)) {
      const std::string key = keys.substr(at + 1, keys.find('`', at + 1) - at - 1);
      CAPTURE(key);
      CHECK(find_parameter("anand_gu", key));
      CHECK(seen.insert(key).second);
    }
  }
  CHECK(seen.size() == anand_gu::kParameters.size());
}

TEST_CASE("case reader: a value out of its row's range is named at its key, an [eos] key in its table") {
  const std::string src = GRANSPH_SOURCE_DIR;
  const std::string ag = src + "/cases/point/al2o3_compaction.toml",
                    cu = src + "/cases/point/copper_uniaxial_strain.toml";
  CHECK_THROWS_WITH_AS(io::read_point_case(ag, {"material.h_mu=-1.0"}),
                       doctest::Contains("--set material.h_mu:1: key 'h_mu': h_mu = -1 must be >= 0"), InputError);
  CHECK_THROWS_WITH_AS(io::read_point_case(ag, {"material.s_star=1e6"}),
                       doctest::Contains("key 'cohesion_a': cohesion_a = 1e+07 must be < s_star"), InputError);
  CHECK_THROWS_WITH_AS(io::read_point_case(ag, {"material.initial_relative_density=1.0"}),
                       doctest::Contains("initial_relative_density = 1 must be in (0, 1)"), InputError);
  CHECK_THROWS_WITH_AS(io::read_point_case(cu, {"material.eos.gamma0=-1.0"}),
                       doctest::Contains("--set material.eos.gamma0:1: key 'eos.gamma0': gamma0 = -1 must be >= 0"),
                       InputError);
  // Read and set by name agree.
  auto m = io::read_point_case(ag, {"material.h_mu=250.0"}).material;
  CHECK(get_parameter(m, "h_mu") == 250.0);
  set_parameter(m, "h_mu", 300.0);
  CHECK(get_parameter(m, "h_mu") == 300.0);
}
