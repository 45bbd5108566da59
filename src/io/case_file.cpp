#include "gransph/io/case_file.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "gransph/io/toml_reader.hpp"
#include "gransph/materials/law_parameters.hpp"

namespace gransph::io {
namespace {

SimulationSettings read_simulation(TableReader t) {
  SimulationSettings s;
  s.end_time = t.positive("end_time");
  const bool has_dt = t.has("dt"), has_cfl = t.has("cfl");
  if (has_dt == has_cfl) t.fail("", "give exactly one of 'dt' (fixed step, s) or 'cfl' (adaptive step factor)");
  if (has_dt) s.dt = t.positive("dt");
  if (has_cfl) {
    s.cfl = t.positive("cfl");
    if (s.cfl > 1.0) t.fail("cfl", "must be <= 1");
  }
  s.dt_min = t.non_negative("dt_min", 0.0);
  s.max_steps = t.integer("max_steps", std::numeric_limits<long>::min(), std::numeric_limits<long>::max(), -1);
  if (s.max_steps == 0 || s.max_steps < -1) t.fail("max_steps", "must be a positive integer");
  t.finish();
  return s;
}

sph::Settings read_sph(TableReader t, double& skin_over_h) {
  sph::Settings s;
  const std::string k = t.choice("kernel", {"cubic_spline", "wendland_c2"});
  kernels::kernel_from_name(k, s.kernel);
  s.h_over_dx = t.positive("h_over_dx");
  if (s.h_over_dx < 1.0 || s.h_over_dx > 3.0) t.fail("h_over_dx", "must be in [1, 3]");
  skin_over_h = t.non_negative("neighbor_skin_over_h", 0.2);
  // The search radius is (support + skin) h: past a skin of 2h the lists only grow, as its square
  // (1e3 listed every pair, and check ran for minutes).
  if (skin_over_h > 2.0)
    t.fail("neighbor_skin_over_h", "must be in [0, 2] (a skin of up to twice h: the lists grow as its square)");
  s.correct_gradient = t.boolean("correct_velocity_gradient", true);
  s.xsph_epsilon = t.non_negative("xsph", 0.0);
  if (s.xsph_epsilon > 1.0) t.fail("xsph", "must be in [0, 1]");
  if (auto v = t.optional_table("viscosity")) {
    s.viscosity.alpha = v->non_negative("alpha", 1.0);
    s.viscosity.beta = v->non_negative("beta", 1.0);
    s.viscosity.eta2 = v->positive("eta2", 0.01);
    v->finish();
  } else {
    s.viscosity.alpha = s.viscosity.beta = 0.0;
  }
  if (auto a = t.optional_table("artificial_stress")) {
    s.art_stress_epsilon = a->non_negative("epsilon", 0.3);
    s.art_stress_exponent = static_cast<int>(a->integer("exponent", 1, 12, 4));
    a->finish();
  }
  t.finish();
  return s;
}

/// A law table's rows from its TOML table: a required key must be given, an optional one keeps
/// the Params default.
template <class P, std::size_t N>
void read_rows(TableReader& t, P& p, const std::array<materials::Parameter<P>, N>& rows) {
  // Every missing required key at once (an inline law has about twenty).
  std::vector<std::string> missing;
  for (const auto& r : rows)
    if (r.need == materials::Need::required && !t.has(std::string(r.name))) missing.emplace_back(r.name);
  if (missing.size() > 1) {
    std::string rest;
    for (std::size_t k = 1; k < missing.size(); ++k) rest += (k > 1 ? ", " : "") + missing[k];
    t.fail(missing.front(), "missing, and so are " + std::to_string(missing.size() - 1) + " more required keys: " +
                                rest + " (gransph laws lists every law's keys with their units and ranges)");
  }
  for (const auto& r : rows) {
    const std::string key(r.name);
    p.*r.member = r.need == materials::Need::required ? t.number(key) : t.number(key, p.*r.member);
  }
}

/// An [eos] table: model = "mie_gruneisen" and its coefficients (kMieGruneisenParameters, all
/// required); rho0 is the material's density.
materials::MieGruneisen read_mie_gruneisen(TableReader e, double rho0) {
  e.choice("model", {"mie_gruneisen"});
  materials::MieGruneisen eos;
  eos.rho0 = rho0;
  read_rows(e, eos, materials::kMieGruneisenParameters);
  e.finish();
  return eos;
}

/// A law of type L from its material table: the rows of L::parameters, its [eos] table (required
/// where Params holds a MieGruneisen, optional where a std::optional), then the table's check,
/// reported at the key it names (an [eos] key in its table, where it was written or overridden).
template <class L>
L read_typed_law(TableReader& t) {
  typename L::Params p;
  read_rows(t, p, L::parameters);
  if constexpr (std::is_same_v<L, materials::VonMises>) {
    // The power term k eps_p^n: both keys or neither.
    const bool has_k = t.has("hardening_coefficient"), has_n = t.has("hardening_exponent");
    if (has_k != has_n)
      t.fail(has_k ? "hardening_coefficient" : "hardening_exponent",
             "give hardening_coefficient and hardening_exponent together (the power term k eps_p^n)");
  }
  if constexpr (requires { p.eos; }) {
    if constexpr (std::is_same_v<decltype(p.eos), materials::MieGruneisen>)
      p.eos = read_mie_gruneisen(t.table("eos"), p.density);
    else if (auto e = t.optional_table("eos"))
      p.eos = read_mie_gruneisen(*e, p.density);
  }
  if (const auto bad = materials::check_parameters<L>(p)) {
    const std::string_view key = bad->key;
    if (key.starts_with("eos.")) t.table("eos").fail(std::string(key.substr(4)), bad->message);
    t.fail(bad->key, bad->message);
  }
  return L(p);
}

materials::Law read_law(TableReader& t, const std::string& model) {
  std::optional<materials::Law> law;
  materials::Laws::for_each([&]<class L>() {
    if (!law && L::model == model) law.emplace(std::in_place_type<L>, read_typed_law<L>(t));
  });
  if (!law) t.fail("model", "unknown model \"" + model + "\"");
  return std::move(*law);
}

const std::vector<std::string> kModels(materials::kModelNames.begin(), materials::kModelNames.end());

/// A [[materials]] entry: name, and either the model and its parameters inline or
/// `file = "path"` (relative to the case file) holding them.
/// The index of the entry named `name` in a list of named entries, or -1.
template <class T>
int index_by_name(const std::vector<T>& list, const std::string& name) {
  for (std::size_t k = 0; k < list.size(); ++k)
    if (list[k].name == name) return static_cast<int>(k);
  return -1;
}

/// Every table of the array `key`, read by `read`; two entries of one name are an error naming
/// the second's line (`what` says what they are).
template <class Read>
auto read_named(TableReader& top, const std::string& key, const std::string& what, Read&& read) {
  std::vector<std::decay_t<decltype(read(std::declval<TableReader>()))>> out;
  for (auto& t : top.array_of_tables(key)) {
    const auto& raw = t.value();
    out.push_back(read(std::move(t)));
    if (index_by_name(out, out.back().name) != static_cast<int>(out.size()) - 1)
      throw InputError(where(raw) + ": " + what + " \"" + out.back().name + "\" defined twice");
  }
  return out;
}

/// Put the table `from` into the table `into` key by key: a table into a table merges, so a
/// nested key (--set materials.copper.eos.sound_speed=...) changes that key alone (it replaced
/// the whole [eos], which then missed its model). Each key must be one of `into`'s; `key` is
/// from's dotted key, for messages.
void merge_keys(toml::value& into, const toml::value& from, const std::string& key, const std::string& file) {
  for (const auto& [k, v] : from.as_table()) {
    const std::string at = key + "." + k;
    if (!into.contains(k)) throw InputError(where(v) + ": key '" + at + "': not a key of the material file " + file);
    toml::value& old = into.as_table()[k];
    if (v.is_table() && old.is_table())
      merge_keys(old, v, at, file);
    else
      old = v;
  }
}

/// A material table that names a `file`: the file's table with the keys given beside `file`
/// put in (parameter studies, --set); each of them must be a key of the file.
/// A material table's `file`, relative to the case file that names it.
std::string material_file_path(const std::string& case_path, const std::string& file) {
  return (std::filesystem::path(case_path).parent_path() / file).string();
}

/// Whether `key` is an optional parameter (Need::optional) of the model the material file names.
bool optional_key_of(const toml::value& root, const std::string& key) {
  if (!root.is_table() || !root.contains("model") || !root.at("model").is_string()) return false;
  const std::string& model = root.at("model").as_string();
  if (std::find(kModels.begin(), kModels.end(), model) == kModels.end()) return false;
  const auto info = materials::find_parameter(model, key);
  return info && info->need == materials::Need::optional && info->table.empty();
}

toml::value merged_material_file(TableReader& t, const std::string& case_path) {
  const auto path = material_file_path(case_path, t.string("file"));
  if (!std::filesystem::exists(path))
    t.fail("file", "no material file " + path + " (a relative path is taken from the case file's directory)");
  if (!std::filesystem::is_regular_file(path)) t.fail("file", path + " is not a material file (a directory?)");
  toml::value root = parse_file(path);
  for (const auto& [key, value] : t.value().as_table()) {
    if (key == "name" || key == "file") continue;
    // A key the file leaves out may be given only if the law has it as an optional key (the
    // internal length's nonlocal_length beside a file of the paper's parameters).
    if (!root.contains(key) && !optional_key_of(root, key)) t.fail(key, "not a key of the material file " + path);
    const toml::value& v = t.raw(key);
    toml::value& old = root.as_table()[key];
    if (v.is_table() && old.is_table())
      merge_keys(old, v, t.key_path(key), path);
    else
      old = v;
  }
  return root;
}

/// A material file's table (model and parameters) read as the material `name`.
materials::Material material_from_table(const toml::value& root, const std::string& name) {
  TableReader m(root, "");
  const std::string model = m.choice("model", kModels);
  materials::Material mat{name, read_law(m, model)};
  m.finish();
  return mat;
}

materials::Material read_material(TableReader t, const std::string& case_path) {
  const std::string name = t.identifier("name");
  if (t.has("file")) {
    const toml::value root = merged_material_file(t, case_path);
    t.finish();
    return material_from_table(root, name);
  }
  const std::string model = t.choice("model", kModels);
  materials::Material m{name, read_law(t, model)};
  t.finish();
  return m;
}

particles::Shape read_shape(TableReader g) {
  // 2D: rectangle, disc, annulus, annular_sector; 3D: box, sphere, and the round shapes extruded
  // along `axis` (default z) for `length` from `center`: cylinder (a tube with inner_radius > 0)
  // and cylinder_sector.
  const std::string shape = dim == 2 ? g.choice("shape", {"rectangle", "disc", "annulus", "annular_sector"})
                                     : g.choice("shape", {"box", "sphere", "cylinder", "cylinder_sector"});
  particles::Shape out;
  if (shape == "rectangle" || shape == "box") {
    particles::Rectangle r{g.vec("lower"), g.vec("upper")};
    if (!((r.upper - r.lower).array() > 0).all()) g.fail("upper", "must exceed 'lower' in every coordinate");
    out = r;
  } else if (shape == "disc" || shape == "sphere") {
    out = particles::Disc{g.vec("center"), g.positive("radius")};
  } else {
    const Vec c = g.vec("center");
    const double ri = g.non_negative("inner_radius", 0.0);
    const double ro = g.positive("outer_radius");
    if (!(ro > ri)) g.fail("outer_radius", "must exceed inner_radius");
    particles::Extrusion along{};
#if GRANSPH_DIM == 3
    along.axis = g.vec("axis", Vec::UnitZ());
    if (!(along.axis.norm() > 0)) g.fail("axis", "must be a non-zero vector");
    along.axis.normalize();
    along.length = g.positive("length");
#endif
    if (shape == "annulus" || shape == "cylinder") {
      out = particles::Annulus{c, ri, ro, along};
    } else {
      // Angles in rad (start_angle, end_angle) or in degrees (start_angle_deg, end_angle_deg).
      const bool deg = g.has("start_angle_deg") || g.has("end_angle_deg");
      const double f = deg ? std::numbers::pi / 180.0 : 1.0;
      const double t0 = f * g.number(deg ? "start_angle_deg" : "start_angle");
      const double t1 = f * g.number(deg ? "end_angle_deg" : "end_angle");
      if (!(t1 > t0) || t1 - t0 > 2 * std::numbers::pi + 1e-12)
        g.fail("end_angle", "must exceed start_angle by at most 2 pi (rad)");
      out = particles::AnnularSector{c, ri, ro, t0, t1, along};
    }
  }
  g.finish();
  return out;
}

Mat3 read_stress(TableReader s) {
  Mat3 m = Mat3::Zero();
  m(0, 0) = s.number("xx", 0.0);
  m(1, 1) = s.number("yy", 0.0);
  m(2, 2) = s.number("zz", 0.0);
  m(0, 1) = m(1, 0) = s.number("xy", 0.0);
  m(0, 2) = m(2, 0) = s.number("xz", 0.0);
  m(1, 2) = m(2, 1) = s.number("yz", 0.0);
  s.finish();
  return m;
}

BodySpec read_body(TableReader t, const std::vector<materials::Material>& mats, double spacing) {
  BodySpec b;
  b.name = t.identifier("name");
  b.material = t.string("material");
  b.material_index = index_by_name(mats, b.material);
  if (b.material_index < 0) t.fail("material", "no material named \"" + b.material + "\" in [[materials]]");
  b.group = t.string("group", b.name);
  b.shape = read_shape(t.table("geometry"));
  b.lattice = t.choice("lattice", {"square", "polar"}, "square") == "polar" ? particles::Lattice::polar
                                                                            : particles::Lattice::square;
  if (b.lattice == particles::Lattice::polar) {
    const auto ph = t.choice("row_phase", {"aligned", "golden", "scattered", "mirrored"}, "aligned");
    b.row_phase = ph == "golden"      ? particles::RowPhase::golden
                  : ph == "scattered" ? particles::RowPhase::scattered
                  : ph == "mirrored"  ? particles::RowPhase::mirrored
                                      : particles::RowPhase::aligned;
    // Every polar row holds a multiple of it points: past the sector's 3600 copies it only
    // crowds the rows (and 2^32 + 1, wrapped into the int, was read as 1).
    b.lattice_symmetry = static_cast<int>(t.integer("lattice_symmetry", 1, 3600, 1));
  }
  if (spacing > 0 && !t.has("dx"))
    b.dx = spacing;
  else
    b.dx = t.positive("dx");  // names the key when neither is given
  const auto& mat = mats[static_cast<std::size_t>(b.material_index)];
  b.density = t.positive("density", mat.density());
  // The granular law carries the relative density itself (eq. 25): the body must start at it.
  if (std::holds_alternative<materials::AnandGu>(mat.law) && std::abs(b.density - mat.density()) > 1e-9 * mat.density())
    t.fail("density", "must equal solid_density x initial_relative_density = " + std::to_string(mat.density()) +
                          " kg/m^3 for the anand_gu material \"" + mat.name + "\" (or leave it out)");
  b.velocity = t.vec("velocity", Vec::Zero());
#if GRANSPH_DIM == 3
  b.angular_velocity = t.vec("angular_velocity", Vec::Zero());  // rad/s, the spin vector
#else
  b.angular_velocity = t.number("angular_velocity", 0.0);  // rad/s, about z
#endif
  if (t.has("rotation_center")) {
    b.rotation_center = t.vec("rotation_center");
    b.has_rotation_center = true;
  }
  if (auto s = t.optional_table("initial_stress")) b.initial_stress = read_stress(*s);
  b.motion = t.choice("motion", {"free", "rigid"}, "free") == "rigid" ? Motion::rigid : Motion::free;
  if (auto d = t.optional_table("density_perturbation")) {
    if (!std::holds_alternative<materials::AnandGu>(mat.law))
      t.fail("density_perturbation",
             "needs an anand_gu material (it perturbs the relative density eta0); \"" + mat.name + "\" is not one");
    auto& q = b.density_perturbation;
    q.amplitude = d->positive("amplitude");
    if (q.amplitude > 0.1) d->fail("amplitude", "must be at most 0.1 (a standard deviation of eta / eta0)");
    q.correlation_length = d->positive("correlation_length");
    q.seed = d->integer("seed", 0, std::numeric_limits<long>::max(), 1);
    q.modes = static_cast<int>(d->integer("modes", 1, 65536, 256));
    q.radius = d->positive("radius", 0.0);  // 0: not given (a sector requires it: read_case)
    d->finish();
  }
  t.finish();
  return b;
}

boundary::Periodic read_periodic(TableReader t) {
  boundary::Periodic p;
  const std::string axis = dim == 2 ? t.choice("axis", {"x", "y"}) : t.choice("axis", {"x", "y", "z"});
  p.axis = axis == "x" ? 0 : axis == "y" ? 1 : 2;
  p.lower = t.number("lower");
  p.upper = t.number("upper");
  if (!(p.upper > p.lower)) t.fail("upper", "must exceed 'lower'");
  t.finish();
  return p;
}

boundary::Sector read_sector(TableReader t) {
  boundary::Sector s;
  s.center = t.vec("center", Vec::Zero());
  s.start = t.number("start_angle_deg", 0.0) * std::numbers::pi / 180.0;
  const double a = t.positive("angle_deg");
  const double copies = 360.0 / a;
  if (a > 360.0 || std::abs(copies - std::round(copies)) > 1e-9 * copies)
    t.fail("angle_deg", "must divide 360 deg a whole number of times (360: the full ring, no periodicity)");
  // Each particle near a face gets an image per copy in the ghost search: a sector of 1e-6 deg
  // (3.6e8 copies) ran out of memory, and 1e-9 deg wrapped the int to -2147483648.
  constexpr double kMaxCopies = 3600;
  if (copies > kMaxCopies) t.fail("angle_deg", "must be at least 0.1 deg (at most 3600 copies of the sector)");
  s.copies = static_cast<int>(std::round(copies));
  t.finish();
  return s;
}

boundary::PressureLoad read_pressure_load(TableReader t, const std::vector<BodySpec>& bodies) {
  boundary::PressureLoad l;
  l.name = t.identifier("name");
  const std::string body = t.string("body");
  l.body = index_by_name(bodies, body);
  if (l.body < 0) t.fail("body", "no body named \"" + body + "\" in [[bodies]]");
  if (bodies[static_cast<std::size_t>(l.body)].motion == Motion::rigid)
    t.fail("body", "the body \"" + body + "\" moves rigidly: a pressure load needs a free body");
  l.away_from = t.vec("normal_away_from");
  l.time = t.numbers("time");
  l.pressure = t.numbers("pressure");
  if (l.time.empty()) t.fail("time", "needs at least one point");
  if (l.time.size() != l.pressure.size())
    t.fail("pressure", "needs as many values as 'time' (" + std::to_string(l.time.size()) + ")");
  for (std::size_t k = 1; k < l.time.size(); ++k)
    if (!(l.time[k] > l.time[k - 1])) t.fail("time", "must increase strictly (entry " + std::to_string(k) + ")");
  t.finish();
  return l;
}

contact::Settings read_contact(TableReader t) {
  contact::Settings s;
  s.enabled = true;
  s.friction = t.non_negative("friction", 0.0);
  t.finish();
  return s;
}

Vec unit_vec(TableReader& t, const std::string& key) {
  const Vec v = t.vec(key);
  if (!(v.norm() > 0)) t.fail(key, "must be a non-zero vector");
  return v / v.norm();
}

boundary::ImpedanceFace read_impedance_face(TableReader t, const std::vector<BodySpec>& bodies) {
  boundary::ImpedanceFace f;
  f.name = t.identifier("name");
  const std::string body = t.string("body");
  f.body = index_by_name(bodies, body);
  if (f.body < 0) t.fail("body", "no body named \"" + body + "\" in [[bodies]]");
  if (bodies[static_cast<std::size_t>(f.body)].motion == Motion::rigid)
    t.fail("body", "the body \"" + body + "\" moves rigidly: an impedance face needs a free body");
  f.normal = unit_vec(t, "normal");
  f.tangent = unit_vec(t, "tangent");
  if (std::abs(f.normal.dot(f.tangent)) > 1e-12) t.fail("tangent", "must be orthogonal to 'normal'");
  f.longitudinal_impedance = t.positive("longitudinal_impedance");
  f.shear_impedance = t.positive("shear_impedance");
  f.probe_interval = t.non_negative("probe_interval", 0.0);
  if (auto fl = t.optional_table("flyer")) {
    if (t.has("incoming_normal_velocity") || t.has("incoming_shear_velocity"))
      t.fail("flyer", "give either 'flyer' or the incoming velocities, not both");
    boundary::Flyer flyer;
    flyer.velocity = fl->number("velocity");
    const double deg = fl->number("skew_angle_deg");
    if (!(deg >= 0 && deg < 90)) fl->fail("skew_angle_deg", "must be in [0, 90)");
    flyer.skew_angle = deg * std::numbers::pi / 180.0;
    flyer.longitudinal_impedance = fl->positive("longitudinal_impedance");
    flyer.shear_impedance = fl->positive("shear_impedance");
    f.normal_arrival_time = fl->non_negative("normal_arrival_time", 0.0);
    f.shear_arrival_time = fl->non_negative("shear_arrival_time", 0.0);
    fl->finish();
    const auto [un, ut] = boundary::flyer_particle_velocity(flyer, f.longitudinal_impedance, f.shear_impedance);
    f.incoming_normal_velocity = -un;  // toward the body: against the outward normal
    f.incoming_shear_velocity = ut;
  } else {
    f.incoming_normal_velocity = t.number("incoming_normal_velocity", 0.0);
    f.incoming_shear_velocity = t.number("incoming_shear_velocity", 0.0);
    f.normal_arrival_time = t.non_negative("normal_arrival_time", 0.0);
    f.shear_arrival_time = t.non_negative("shear_arrival_time", 0.0);
  }
  t.finish();
  return f;
}

OutputSettings read_outputs(TableReader t) {
  OutputSettings o;
  o.vtk_interval = t.non_negative("vtk_interval", 0.0);
  o.history_interval = t.non_negative("history_interval", 0.0);
  o.progress_interval = t.positive("progress_interval", 5.0);
  o.checkpoint_interval = t.non_negative("checkpoint_interval", 0.0);
  o.checkpoint_wall_interval = t.non_negative("checkpoint_wall_interval", 600.0);
  t.finish();
  return o;
}

GuardSettings read_guards(TableReader t) {
  GuardSettings g;
  g.speed_factor = t.non_negative("speed_factor", g.speed_factor);
  if (g.speed_factor > 0 && g.speed_factor < 1) t.fail("speed_factor", "must be >= 1 (or 0: off)");
  g.negative_energy = t.non_negative("negative_energy", g.negative_energy);
  g.energy_balance = t.non_negative("energy_balance", g.energy_balance);
  t.finish();
  return g;
}

/// A segment runs round(duration / dt) steps: more than this is refused before any is run.
constexpr double kMaxPointSteps = 1e9;

materials::PathSegment read_segment(TableReader t, double dt) {
  using materials::PathKind;
  static const std::vector<std::pair<std::string, PathKind>> kinds = {
      {"velocity_gradient", PathKind::velocity_gradient},
      {"hydrostatic", PathKind::hydrostatic},
      {"uniaxial_strain", PathKind::uniaxial_strain},
      {"simple_shear", PathKind::simple_shear},
      {"simple_shear_constant_normal_stress", PathKind::simple_shear_constant_normal_stress},
      {"plane_strain_compression", PathKind::plane_strain_compression},
      {"triaxial", PathKind::triaxial}};
  std::vector<std::string> names;
  for (const auto& k : kinds) names.push_back(k.first);
  const std::string path = t.choice("path", names);
  materials::PathSegment seg;
  for (const auto& k : kinds)
    if (k.first == path) seg.kind = k.second;
  seg.duration = t.positive("duration");
  // dt = 1e-300 overflowed the driver's lround into one step a segment (a wrong stress, rc 0), and
  // duration = 1e300 into a non-finite stress at step 0.
  if (const double steps = seg.duration / dt; !(steps <= kMaxPointSteps)) {
    std::ostringstream m;
    m << seg.duration << " s in steps of point.dt = " << dt << " s needs " << steps << " steps, more than "
      << kMaxPointSteps << ": raise 'point.dt' or shorten the segment";
    t.fail("duration", m.str());
  }
  if (seg.kind == PathKind::velocity_gradient) {
    const toml::value& L = t.raw("L");
    if (!L.is_array() || L.as_array().size() != 3) t.fail("L", "expected a 3x3 array of numbers (1/s)");
    for (int r = 0; r < 3; ++r) {
      const auto& row = L.as_array()[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.as_array().size() != 3) t.fail("L", "expected a 3x3 array of numbers (1/s)");
      for (int c = 0; c < 3; ++c) {
        const auto& x = row.as_array()[static_cast<std::size_t>(c)];
        if (!x.is_floating() && !x.is_integer()) t.fail("L", "expected a 3x3 array of numbers (1/s)");
        seg.L(r, c) = x.is_floating() ? x.as_floating() : static_cast<double>(x.as_integer());
        if (!std::isfinite(seg.L(r, c))) t.fail("L", "must be finite");
      }
    }
  } else {
    seg.rate = t.number("rate");
  }
  if (seg.kind == PathKind::simple_shear_constant_normal_stress) seg.normal_stress = t.number("normal_stress");
  if (seg.kind == PathKind::triaxial) seg.confining_stress = t.number("confining_stress");
  t.finish();
  return seg;
}

}  // namespace

materials::Material read_material_text(const std::string& text, const std::string& origin, const std::string& name) {
  toml::value root = parse_text(text, origin);
  if (root.is_table()) root.as_table().erase("name");
  return material_from_table(root, name);
}

std::map<std::string, double> material_numbers(const std::string& path, const std::string& name) {
  const toml::value root = parse_file(path);
  TableReader top(root, "");
  auto table = [&]() -> TableReader {
    if (top.has("material")) return top.table("material");
    for (auto& t : top.array_of_tables("materials"))
      if (t.string("name") == name) return std::move(t);
    top.fail("materials", "no material named '" + name + "'");
  };
  TableReader t = table();
  const toml::value m = t.has("file") ? merged_material_file(t, path) : t.value();
  std::map<std::string, double> out;
  for (const auto& [k, x] : m.as_table())
    if (x.is_floating())
      out[k] = x.as_floating();
    else if (x.is_integer())
      out[k] = static_cast<double>(x.as_integer());
  return out;
}

PointCase read_point_case(const std::string& path, const std::vector<std::string>& overrides) {
  toml::value root = parse_file(path);
  for (const auto& o : overrides) apply_override(root, o);
  TableReader top(root, "");
  PointCase c{
      path, std::filesystem::path(path).stem().string(), read_material(top.table("material"), path), {}, {}, 0.0, {}};
  TableReader pt = top.table("point");
  c.settings.dt = pt.positive("dt");
  c.settings.output_every = pt.integer("output_every", 1, std::numeric_limits<long>::max(), 1);
  c.density = pt.positive("density", c.material.density());
  if (auto s = pt.optional_table("initial_stress")) c.initial_stress = read_stress(*s);
  pt.finish();
  for (auto& s : top.array_of_tables("segments")) c.segments.push_back(read_segment(std::move(s), c.settings.dt));
  if (c.segments.empty()) top.fail("", "no [[segments]] given");
  top.finish();
  return c;
}

Case read_case(const std::string& path, const std::vector<std::string>& overrides) {
  toml::value root = parse_file(path);
  for (const auto& o : overrides) apply_override(root, o);
  TableReader top(root, "");
  require_dimension(top, path);
  Case c;
  c.path = path;
  c.name = std::filesystem::path(path).stem().string();
  c.simulation = read_simulation(top.table("simulation"));
  c.sph = read_sph(top.table("sph"), c.skin_over_h);
  c.materials =
      read_named(top, "materials", "material", [&](TableReader t) { return read_material(std::move(t), path); });
  if (c.materials.empty()) top.fail("", "no [[materials]] given");
  // `spacing` (m): the particle spacing of every body that gives no dx of its own.
  const double spacing = top.has("spacing") ? top.positive("spacing") : 0.0;
  c.bodies =
      read_named(top, "bodies", "body", [&](TableReader t) { return read_body(std::move(t), c.materials, spacing); });
  if (c.bodies.empty()) top.fail("", "no [[bodies]] given");
  for (auto& p : top.array_of_tables("periodic")) c.periodic.push_back(read_periodic(std::move(p)));
  if (auto s = top.optional_table("periodic_sector")) {
    for (const auto& p : c.periodic)
      if (p.axis != 2)
        top.fail("periodic_sector", dim == 2
                                        ? "cannot be combined with [[periodic]]"
                                        : "can be combined only with a [[periodic]] axis along z, the sector's axis");
    c.sector = read_sector(*s);
    for (const auto& b : c.bodies)
      if (b.motion == Motion::rigid)
        top.fail("periodic_sector", "body \"" + b.name + "\" moves rigidly: not in a sector");
    for (const auto& b : c.bodies)
      if (b.lattice_symmetry % c.sector.copies != 0 && b.lattice_symmetry != 1)
        top.fail("periodic_sector",
                 "body \"" + b.name + "\": lattice_symmetry = " + std::to_string(b.lattice_symmetry) +
                     " is not a multiple of the sector's " + std::to_string(c.sector.copies) + " copies");
    // The perturbation's modes are periodic over the sector; their arc wavelength needs a radius.
    for (const auto& b : c.bodies)
      if (b.density_perturbation.amplitude > 0 && !(b.density_perturbation.radius > 0))
        top.fail("periodic_sector", "body \"" + b.name +
                                        "\": its density_perturbation needs a radius (m) in a periodic sector "
                                        "(the radius at which the correlation length holds along the arc)");
  }
  c.pressure_loads = read_named(top, "pressure_loads", "pressure load",
                                [&](TableReader t) { return read_pressure_load(std::move(t), c.bodies); });
  if (auto k = top.optional_table("contact")) c.contact = read_contact(*k);
  c.impedance_faces = read_named(top, "impedance_faces", "impedance face",
                                 [&](TableReader t) { return read_impedance_face(std::move(t), c.bodies); });
  if (auto o = top.optional_table("outputs")) c.outputs = read_outputs(*o);
  if (auto g = top.optional_table("guards")) c.guards = read_guards(*g);
  top.finish();
  c.inputs.push_back(std::filesystem::absolute(path).lexically_normal().string());
  if (root.contains("materials") && root.at("materials").is_array())
    for (const auto& m : root.at("materials").as_array())
      if (m.is_table() && m.contains("file") && m.at("file").is_string())
        c.inputs.push_back(
            std::filesystem::absolute(material_file_path(path, m.at("file").as_string())).lexically_normal().string());
  return c;
}

}  // namespace gransph::io
