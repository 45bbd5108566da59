// `gransph init`: each material template is its law's whole table with the values of the shipped
// file it names, and every value reads back to the same double. (The case templates are run
// against their shipped cases in the regression test cli_init.)
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <toml.hpp>

#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/templates.hpp"

using namespace gransph;

namespace {

/// The material a template's values come from, read from the shipped file by the case reader.
materials::Material source_material(const io::TemplateKind& k) {
  const std::string path = std::string(GRANSPH_SOURCE_DIR) + "/" + std::string(k.source);
  if (k.name == "von_mises")  // the Taylor bar's inline steel
    for (const auto& m : io::read_case(path).materials)
      if (m.name == "steel") return m;
  return io::read_material_text(io::read_file(path), path, "source");
}

}  // namespace

TEST_CASE("init: a material template holds every key of its law, with its unit, and the source's values") {
  int materials_seen = 0;
  for (const auto& k : io::template_kinds()) {
    if (k.is_case) continue;
    CAPTURE(std::string(k.name));
    const std::string text = io::template_text(k.name);
    const materials::Material t = io::read_material_text(text, "template", "t");
    const materials::Material src = source_material(k);
    REQUIRE(std::string(t.model_name()) == src.model_name());
    for (const auto& p : materials::law_parameters(t.model_name())) {
      const std::string key = p.table.empty() ? std::string(p.name) : std::string(p.table) + "." + std::string(p.name);
      CAPTURE(key);
      bool src_has = true, t_has = true;
      double a = 0, b = 0;
      try {
        a = materials::get_parameter(src, key);
      } catch (const InputError&) {
        src_has = false;  // an optional [eos] the source does not give
      }
      try {
        b = materials::get_parameter(t, key);
      } catch (const InputError&) {
        t_has = false;
      }
      CHECK(src_has == t_has);
      if (!src_has) continue;
      CHECK(a == b);  // exact: the template's digits read back to the same double
      // The key's line carries its unit in brackets.
      const auto at = text.find("\n" + key + " = ");
      REQUIRE(at != std::string::npos);
      const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
      CHECK(line.find("# [" + std::string(p.unit.empty() ? "1" : p.unit) + "]") != std::string::npos);
    }
    ++materials_seen;
  }
  CHECK(materials_seen == 6);  // one for each of the five laws, copper under two names
  CHECK_THROWS_WITH_AS(io::template_text("platee"), doctest::Contains("did you mean 'plate'"), InputError);
}

TEST_CASE("init: toml_float reads back to the same double and is a TOML float") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> exp10(-320, 306);
  std::vector<double> xs{0.0,
                         1.0,
                         3210.0,
                         415e9,
                         1e-13,
                         0.18149,
                         -1e8,
                         5e-324,
                         std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::min()};
  for (int k = 0; k < 2000; ++k) xs.push_back(mant(rng) * std::pow(10.0, exp10(rng)));
  for (const double x : xs) {
    if (!std::isfinite(x)) continue;
    const std::string s = io::toml_float(x);
    CAPTURE(s);
    std::istringstream in("x = " + s);
    const toml::value v = toml::parse(in, "toml_float");
    REQUIRE(v.at("x").is_floating());
    CHECK(v.at("x").as_floating() == x);
  }
  CHECK(io::toml_float(3210.0) == "3210.0");
  CHECK(io::toml_float(415e9) == "4.15e11");
  CHECK(io::toml_float(1e-13) == "1e-13");
}
