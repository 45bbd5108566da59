#pragma once
// A case file describes one run (cases/README.md: "Case-file reference"). It is read and validated once,
// here; every later stage trusts the resulting `Case`.
#include <map>
#include <string>
#include <vector>

#include "gransph/boundary/impedance.hpp"
#include "gransph/boundary/periodic.hpp"
#include "gransph/boundary/pressure_load.hpp"
#include "gransph/contact/contact.hpp"
#include "gransph/materials/material.hpp"
#include "gransph/materials/point_driver.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/sph/passes.hpp"

namespace gransph::io {

struct SimulationSettings {
  double end_time = 0.0;  ///< s
  double dt = 0.0;        ///< fixed time step, s (0: use cfl)
  double cfl = 0.0;       ///< safety factor of the adaptive step (0: use dt)
  double dt_min = 0.0;    ///< the run stops if the adaptive step falls below this, s (0: 1e-3 x the first step)
  long max_steps = -1;    ///< stop after this many steps (-1: no limit)
};

enum class Motion { free, rigid };

struct BodySpec {
  std::string name;
  std::string material;  ///< name of an entry of [[materials]]
  int material_index = -1;
  std::string group;  ///< SPH interaction group (default: the body's own name)
  particles::Shape shape;
  particles::Lattice lattice = particles::Lattice::square;
  particles::RowPhase row_phase = particles::RowPhase::aligned;  ///< polar lattices only
  int lattice_symmetry = 1;             ///< polar: rows hold multiples of this many points per full turn
  double dx = 0.0;                      ///< particle spacing, m
  double density = 0.0;                 ///< initial density, kg/m^3 (default: the material's)
  Vec velocity = Vec::Zero();           ///< initial translation velocity, m/s
  Spin angular_velocity = spin_zero();  ///< initial rigid spin about rotation_center, rad/s (3D: a vector)
  Vec rotation_center = Vec::Zero();
  bool has_rotation_center = false;    ///< else the centroid of the body's particles
  Mat3 initial_stress = Mat3::Zero();  ///< Pa, tension positive
  Motion motion = Motion::free;        ///< rigid: the initial rigid motion is imposed for all time
  /// [bodies.density_perturbation]: the initial relative density eta0 (1 + amplitude F(x)), F a
  /// random field of unit variance and the given correlation length (particles::RandomField), the
  /// same at every spacing; anand_gu bodies only. amplitude = 0: none.
  struct DensityPerturbation {
    double amplitude = 0.0;           ///< 1, the standard deviation of eta / eta0 - 1
    double correlation_length = 0.0;  ///< m
    long seed = 1;
    int modes = 256;
    double radius = 0.0;  ///< m, r_ref of a periodic sector's polar modes (required there)
  } density_perturbation;
};

struct OutputSettings {
  double vtk_interval = 0.0;                ///< s between VTK frames (0: first and last only)
  double history_interval = 0.0;            ///< s between histories.csv rows (0: every step)
  double progress_interval = 5.0;           ///< wall-clock s between progress lines when not on a terminal
  double checkpoint_interval = 0.0;         ///< simulated s between checkpoints (0: none on that clock)
  double checkpoint_wall_interval = 600.0;  ///< wall-clock s between checkpoints (0: none on that clock)
};

/// [guards]: physical plausibility checks that stop a run (exit 3, like a non-finite value)
/// which has gone wrong while staying finite. 0 switches a check off.
struct GuardSettings {
  /// A particle faster than speed_factor x (the largest initial wave speed + the largest
  /// initial particle speed).
  double speed_factor = 3.0;
  /// A particle whose specific internal energy falls below -negative_energy x c_ref^2 (c_ref the
  /// largest initial wave speed): beyond round-off of an energy that cannot be negative.
  double negative_energy = 1e-3;
  /// |E - E0 - W| above energy_balance x (|E0| + |W| + E_kinetic + sum m |e|): the total energy
  /// of the deformable bodies against the work of faces, loads and contact (checked every 10 steps).
  double energy_balance = 0.1;
};

struct Case {
  std::string path;  ///< the case file
  std::string name;  ///< file stem
  /// Every file the case was read from, as absolute paths: the case file, then its materials'
  /// `file`s (a restart checks that none of them changed).
  std::vector<std::string> inputs;
  SimulationSettings simulation;
  sph::Settings sph;
  double skin_over_h = 0.2;  ///< neighbour skin in units of the largest h
  std::vector<materials::Material> materials;
  std::vector<BodySpec> bodies;
  std::vector<boundary::Periodic> periodic;
  boundary::Sector sector;  ///< [periodic_sector]; copies = 1: none
  std::vector<boundary::ImpedanceFace> impedance_faces;
  std::vector<boundary::PressureLoad> pressure_loads;
  contact::Settings contact;  ///< [contact]: between bodies of different SPH groups
  OutputSettings outputs;
  GuardSettings guards;
};

/// The numeric parameters of a material of the case at path, its `file` merged in (keys beside
/// `file` win): the values its law is built from. A point case's [material] (`name` empty or
/// its name), or the [[materials]] entry of that name of an SPH case.
std::map<std::string, double> material_numbers(const std::string& path, const std::string& name);

/// A material from TOML text: a material file's table (model and its parameters, no `file`),
/// read and validated as the case reader does (a `name` key in it is dropped). `origin` stands
/// for the file in messages; the material is called `name`.
materials::Material read_material_text(const std::string& text, const std::string& origin, const std::string& name);

/// Read and validate a case file, with command-line overrides ("dotted.key=value") applied first.
/// Throws InputError naming file, line and key.
Case read_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// A material-point case (`gransph point`): one material, the driver settings, the initial state
/// and the path segments (cases/README.md: "Material-point cases").
struct PointCase {
  std::string path, name;
  materials::Material material;
  materials::PointSettings settings;
  Mat3 initial_stress = Mat3::Zero();
  double density = 0.0;  ///< initial density, kg/m^3 (default: the material's)
  std::vector<materials::PathSegment> segments;
};

PointCase read_point_case(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace gransph::io
