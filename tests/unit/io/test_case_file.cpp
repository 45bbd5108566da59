// Case files: the shipped cases parse; overrides apply; bad input names file, line and key.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "../case_text.hpp"
#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/io/toml_reader.hpp"

using namespace gransph;
using gransph::testing::write_case;
namespace fs = std::filesystem;

namespace {

const std::string kValid = R"([simulation]
end_time = 1e-6
cfl = 0.3

[sph]
kernel = "wendland_c2"
h_over_dx = 1.3

[[materials]]
name = "steel"
model = "elastic"
density = 7850.0
youngs_modulus = 2e11
poisson_ratio = 0.3

[[bodies]]
name = "block"
material = "steel"
dx = 1e-3
geometry = { shape = "rectangle", lower = [0.0, 0.0], upper = [0.01, 0.005] }
)";

std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    io::read_case(path, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  REQUIRE(k != std::string::npos);
  return s.replace(k, from.size(), to);
}

}  // namespace

TEST_CASE("the shipped verification cases are valid") {
  for (const auto& e : fs::directory_iterator(fs::path(GRANSPH_SOURCE_DIR) / "cases" / "verification")) {
    if (e.path().extension() != ".toml") continue;
    CAPTURE(e.path().string());
    CHECK_NOTHROW(io::read_case(e.path().string()));
  }
}

TEST_CASE("the shipped material-point cases are valid") {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(GRANSPH_SOURCE_DIR) / "cases" / "point")) {
    if (e.path().extension() != ".toml") continue;
    CAPTURE(e.path().string());
    CHECK_NOTHROW(io::read_point_case(e.path().string()));
    ++n;
  }
  CHECK(n >= 1);
}

TEST_CASE("a valid case reads into the expected settings") {
  const auto c = io::read_case(write_case("valid.toml", kValid));
  CHECK(c.name == "valid");
  CHECK(c.simulation.cfl == 0.3);
  CHECK(c.simulation.dt == 0.0);
  CHECK(std::holds_alternative<kernels::WendlandC2>(c.sph.kernel));
  CHECK(c.sph.viscosity.alpha == 0.0);  // no [sph.viscosity] table: off
  REQUIRE(c.bodies.size() == 1);
  CHECK(c.bodies[0].group == "block");
  CHECK(c.bodies[0].density == 7850.0);
}

TEST_CASE("--set overrides values, by body name or index, and parses TOML values") {
  const auto p = write_case("over.toml", kValid);
  const auto c = io::read_case(
      p, {"bodies.block.dx=5e-4", "sph.kernel=cubic_spline", "bodies.0.velocity=[1.0, 2]", "sph.viscosity.alpha=1.5"});
  CHECK(c.bodies[0].dx == 5e-4);
  CHECK(std::holds_alternative<kernels::CubicSpline>(c.sph.kernel));
  CHECK(c.bodies[0].velocity[1] == 2.0);
  CHECK(c.sph.viscosity.alpha == 1.5);
  CHECK(error_of(p, {"bodies.nobody.dx=1"}).find("no element 'nobody'") != std::string::npos);
  CHECK(error_of(p, {"sph.h_over_dx"}).find("expected dotted.key=value") != std::string::npos);
  // An override that adds an unknown key is reported like one in the file.
  CHECK(error_of(p, {"sph.colour=3"}).find("--set sph.colour:1: key 'sph.colour': unknown key") != std::string::npos);
  // An index too large to read is no element (it threw a bare std::out_of_range from stoul).
  CHECK(error_of(p, {"bodies.99999999999999999999999.dx=1"})
            .find("--set bodies.99999999999999999999999.dx=1: no element '99999999999999999999999' in 'bodies'") !=
        std::string::npos);
  // A value is one TOML value on one line: a newline's tail ("[evil]") was parsed and dropped.
  CHECK(
      error_of(p, {"simulation.end_time=1e-6\n[evil]"})
          .find("--set simulation.end_time: the value holds a control character (code 10, a newline?) at position 4") !=
      std::string::npos);
  // Inline tables 5,000 deep overflowed the stack in toml11's recursive parser.
  std::string deep;
  for (int k = 0; k < 5000; ++k) deep += "{a = ";
  deep += "1";
  for (int k = 0; k < 5000; ++k) deep += "}";
  CHECK(error_of(p, {"sph.x=" + deep}).find("--set sph.x:1: arrays and inline tables nest deeper than 64 levels") !=
        std::string::npos);
}

TEST_CASE("nesting is counted outside strings and comments, and refused past 64 levels") {
  const std::string open(64, '['), close(64, ']');
  CHECK_NOTHROW(io::check_nesting("a = " + open + "1" + close + "\n", "f"));
  CHECK_THROWS_WITH_AS(io::check_nesting("a = 1\nb = [" + open + "1" + close + "]\n", "f"),
                       "f:2: arrays and inline tables nest deeper than 64 levels", InputError);
  // Brackets in strings of every kind and in comments do not count; lines are still counted.
  const std::string many(200, '[');
  const std::string quoted = "a = \"" + many + "\\\"" + many + "\"  # " + many + "\n" + "b = '" + many + "'\n" +
                             "c = \"\"\"\n" + many + "\n\"\"\"\"\n" + "d = '''" + many + "''''\n";
  CHECK_NOTHROW(io::check_nesting(quoted, "f"));
  CHECK_THROWS_WITH_AS(io::check_nesting(quoted + "e = [" + open + "]\n", "f"),
                       "f:7: arrays and inline tables nest deeper than 64 levels", InputError);
}

TEST_CASE("text that is not UTF-8 is refused with its line, valid UTF-8 of every length passes") {
  // Valid: ASCII, 2-byte (e acute), 3-byte (the micro sign's CJK neighbour U+4E2D), 4-byte (U+1F600).
  CHECK_NOTHROW(io::check_utf8("a = 'x'\nb = '\xC3\xA9 \xE4\xB8\xAD \xF0\x9F\x98\x80'\n", "f"));
  // A lone continuation byte, a truncated sequence, an overlong '/', a surrogate, above U+10FFFF.
  for (const std::string bad : {"\xAD", "\xE4\xB8", "\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80"}) {
    CAPTURE(bad.size());
    CHECK_THROWS_WITH_AS(io::check_utf8("a = 1\n# ok\nb = '" + bad + "'\n", "f"),
                         doctest::Contains("f:3: not valid UTF-8 (byte 0x"), InputError);
  }
}

TEST_CASE("a nested key override changes that key alone") {
  // The point case's copper comes from a material file: --set material.eos.sound_speed replaced
  // the file's whole [eos] table ("unknown file:1: key 'eos.model': missing").
  const std::string path = std::string(GRANSPH_SOURCE_DIR) + "/cases/point/copper_uniaxial_strain.toml";
  const auto eos_of = [](const io::PointCase& c) {
    return std::get<materials::ZerilliArmstrong>(c.material.law).params().eos;
  };
  const auto base = eos_of(io::read_point_case(path));
  const auto over = eos_of(io::read_point_case(path, {"material.eos.sound_speed=3900"}));
  CHECK(over.c == 3900.0);
  CHECK(base.c != 3900.0);
  CHECK(over.s1 == base.s1);
  CHECK(over.gamma0 == base.gamma0);
  CHECK(over.a == base.a);
  // A bad coefficient is named where the override put it.
  CHECK_THROWS_WITH_AS(
      io::read_point_case(path, {"material.eos.sound_speed=0"}),
      doctest::Contains("--set material.eos.sound_speed:1: key 'eos.sound_speed': sound_speed = 0 must be > 0"),
      InputError);
  // A nested key the file does not have is named with its whole path.
  CHECK_THROWS_WITH_AS(
      io::read_point_case(path, {"material.eos.colour=1"}),
      doctest::Contains("--set material.eos.colour:1: key 'material.eos.colour': not a key of the material file"),
      InputError);
}

TEST_CASE("bad case files are rejected with file, line and key") {
  struct Bad {
    std::string name, text, message;
  };
  const std::vector<Bad> bad = {
      {"unknown_key.toml", replace(kValid, "h_over_dx = 1.3", "h_over_dx = 1.3\nsmoothing = 2"),
       "unknown_key.toml:8: key 'sph.smoothing': unknown key"},
      {"wrong_type.toml", replace(kValid, "h_over_dx = 1.3", "h_over_dx = \"big\""),
       "wrong_type.toml:7: key 'sph.h_over_dx': expected a number, got string"},
      {"missing.toml", replace(kValid, "end_time = 1e-6\n", ""), "key 'simulation.end_time': missing"},
      {"negative_dx.toml", replace(kValid, "dx = 1e-3", "dx = -1e-3"),
       "negative_dx.toml:19: key 'bodies[0].dx': must be > 0"},
      {"unknown_kernel.toml", replace(kValid, "wendland_c2", "gauss"),
       "unknown_kernel.toml:6: key 'sph.kernel': unknown value \"gauss\""},
      {"no_material.toml", replace(kValid, "material = \"steel\"", "material = \"iron\""),
       "no_material.toml:18: key 'bodies[0].material': no material named \"iron\""},
      {"bad_nu.toml", replace(kValid, "poisson_ratio = 0.3", "poisson_ratio = 0.7"),
       "bad_nu.toml:14: key 'materials[0].poisson_ratio': poisson_ratio = 0.7 must be in (-1, 0.5)"},
      {"both_dt.toml", replace(kValid, "cfl = 0.3", "cfl = 0.3\ndt = 1e-9"), "give exactly one of 'dt'"},
      {"syntax.toml", replace(kValid, "[sph]", "[sph"), "syntax.toml:5: syntax error"},
      {"bad_shape.toml", replace(kValid, "\"rectangle\"", "\"hexagon\""),
       "key 'bodies[0].geometry.shape': unknown value"},
      {"inverted.toml", replace(kValid, "upper = [0.01, 0.005]", "upper = [0.01, -0.005]"),
       "key 'bodies[0].geometry.upper': must exceed 'lower'"},
      {"nan.toml", replace(kValid, "end_time = 1e-6", "end_time = nan"), "key 'simulation.end_time': must be finite"},
      {"sector_angle.toml", kValid + "\n[periodic_sector]\nangle_deg = 7.0\n",
       "sector_angle.toml:23: key 'periodic_sector.angle_deg': must divide 360 deg a whole number of times"},
      {"sector_key.toml", kValid + "\n[periodic_sector]\nangle_deg = 15.0\naxis = [0.0, 0.0]\n",
       "key 'periodic_sector.axis': unknown key"},
      {"load_times.toml",
       kValid + "\n[[pressure_loads]]\nname = \"p\"\nbody = \"block\"\nnormal_away_from = [0.0, 0.0]\n"
                "time = [0.0, 2e-6, 1e-6]\npressure = [0.0, 1e9, 0.0]\n",
       "key 'pressure_loads[0].time': must increase strictly (entry 2)"},
      {"load_lengths.toml",
       kValid + "\n[[pressure_loads]]\nname = \"p\"\nbody = \"block\"\nnormal_away_from = [0.0, 0.0]\n"
                "time = [0.0, 2e-6]\npressure = [0.0, 1e9, 0.0]\n",
       "key 'pressure_loads[0].pressure': needs as many values as 'time' (2)"},
      {"load_body.toml",
       kValid + "\n[[pressure_loads]]\nname = \"p\"\nbody = \"slab\"\nnormal_away_from = [0.0, 0.0]\n"
                "time = [0.0]\npressure = [1e9]\n",
       "key 'pressure_loads[0].body': no body named \"slab\""},
      {"contact_key.toml", kValid + "\n[contact]\nstiffness = 1e12\n", "key 'contact.stiffness': unknown key"},
      {"contact_friction.toml", kValid + "\n[contact]\nfriction = -0.1\n", "key 'contact.friction': must be >= 0"},
  };
  for (const auto& b : bad) {
    CAPTURE(b.name);
    const std::string msg = error_of(write_case(b.name, b.text));
    CAPTURE(msg);
    CHECK(msg.find(b.message) != std::string::npos);
  }
}

TEST_CASE(
    "density_perturbation: refused on a law without a relative density, out of range, and in a sector without a "
    "radius") {
  const std::string elastic =
      replace(kValid, "geometry = { shape = \"rectangle\", lower = [0.0, 0.0], upper = [0.01, 0.005] }",
              "geometry = { shape = \"rectangle\", lower = [0.0, 0.0], upper = [0.01, 0.005] }\n"
              "density_perturbation = { amplitude = 0.01, correlation_length = 1e-4 }");
  CHECK(error_of(write_case("perturb_elastic.toml", elastic))
            .find("key 'bodies[0].density_perturbation': needs an anand_gu material") != std::string::npos);
  const std::string cylinder = std::string(GRANSPH_SOURCE_DIR) + "/cases/cylinder_collapse/sic.toml";
  const std::string big = error_of(
      cylinder, {"bodies.ceramic.density_perturbation={amplitude = 0.5, correlation_length = 1e-4, radius = 9.5e-3}"});
  CAPTURE(big);
  CHECK(big.find("key 'bodies[1].density_perturbation.amplitude': must be at most 0.1") != std::string::npos);
  const std::string no_radius =
      error_of(cylinder, {"bodies.ceramic.density_perturbation={amplitude = 0.01, correlation_length = 1e-4}"});
  CAPTURE(no_radius);
  CHECK(no_radius.find("density_perturbation needs a radius") != std::string::npos);
  CHECK(error_of(cylinder,
                 {"bodies.ceramic.density_perturbation={amplitude = 0.01, correlation_length = 1e-4, radius = 9.5e-3}"})
            .empty());
}
