#pragma once
// The Anand-Gu two-mechanism granular law with Duvaut-Lions rate dependence, Gailly & Espinosa
// (2001) eqs. 1-29, read as documented in cases/materials/README.md, written to the
// material-point contract.
//
// Return mapping (rate independent) in the principal frame of the trial stress, which isotropic
// elasticity and the coaxial flow tensors keep fixed. The distortion mechanism acts on the planes
// of principal pairs (1,3), (1,2) and (2,3) (sorted s1 >= s2 >= s3): the main plane is (1,3); at
// the edge s1 = s2 the planes (1,3) and (2,3) are active together, at s2 = s3 the planes (1,3)
// and (1,2) (their combined flow is the trace-1 corner form of eqs. 18-21 when the two
// multipliers are equal); beyond the tension limit the stress returns to the apex
// s1 = s2 = s3 = -p0 (eq. 26). The cap (eqs. 22-24) acts alone or with the distortion planes.
// Each active set is solved by Newton's method for the principal stresses, the multipliers
// (>= 0: Koiter), the friction mu (eqs. 9-11, implicit) and ln eta (eq. 25, implicit); the first
// admissible set in a fixed order is taken; when none is, update() reports Status::failed and
// failure_message() names the state that caused it.
#include <array>
#include <string>
#include <string_view>

#include "gransph/core/types.hpp"
#include "gransph/materials/anand_gu_functions.hpp"
#include "gransph/materials/state_layout.hpp"
#include "gransph/materials/update.hpp"

namespace gransph::materials {

struct AnandGu {
  static constexpr std::string_view model = "anand_gu";
  using Params = anand_gu::Params;

  /// Active set of the last step (written as a number to outputs).
  enum Active : int {
    elastic = 0,
    main_plane = 1,
    upper_edge = 2,
    lower_edge = 3,
    apex = 4,
    cap = 5,
    main_plane_cap = 6,
    upper_edge_cap = 7,
    lower_edge_cap = 8,
    cap_cone_split = 9
  };

  struct State {
    Mat3 stress = Mat3::Zero();   ///< Pa, tension positive
    double eta = 0.378;           ///< relative density rho/rho_s (eq. 25)
    double mu = 0.05;             ///< friction coefficient (eq. 9)
    double gamma1 = 0.0;          ///< accumulated plastic shear strain of the distortion mechanism
    double gamma2 = 0.0;          ///< accumulated multiplier of the consolidation mechanism
    double plastic_volume = 0.0;  ///< accumulated plastic volumetric strain, ln(eta0/eta)
    Active active = elastic;      ///< the active set of the last step
    /// The internal length's excess e at the start of the last step (cases/materials/README.md):
    /// gamma1 - gamma1_bar, gamma1_bar its nonlocal average, or -l^2 laplacian(gamma1) in the
    /// gradient form; written by the SPH solver before each update, 0 where nothing writes it (a
    /// material point is homogeneous: gamma1_bar = gamma1, laplacian(gamma1) = 0).
    double gamma1_excess = 0.0;
    /// Output only (no update reads them): the yield functions at the stress, Pa (phi2 = -inf:
    /// cap inactive), filled by derive() where outputs are written, not by update().
    double phi1 = 0.0, phi2 = 0.0;
  };

  /// The internal variables per particle, in the order of the outputs.
  static constexpr StateLayout state_layout{
      StateField<State, double>{"eta", &State::eta, "1", "relative density rho/rho_s (eq. 25)"},
      StateField<State, double>{"mu", &State::mu, "1", "friction coefficient (eq. 9)"},
      StateField<State, double>{"gamma1", &State::gamma1, "1",
                                "accumulated plastic shear strain of the distortion mechanism"},
      StateField<State, double>{"gamma2", &State::gamma2, "1", "accumulated multiplier of the consolidation mechanism"},
      StateField<State, double>{"plastic_volume", &State::plastic_volume, "1",
                                "plastic volumetric strain ln(eta0/eta)"},
      StateField<State, Active>{"active_set", &State::active, "-", "active set of the last step (Active)"},
      StateField<State, double>{"phi1", &State::phi1, "Pa", "distortion yield function (eqs. 4-7), output only"},
      StateField<State, double>{"phi2", &State::phi2, "Pa", "cap yield function (eq. 22), output only"},
      StateField<State, double>{"gamma1_excess", &State::gamma1_excess, "1",
                                "the internal length's excess at the last step's start: gamma1 minus its nonlocal "
                                "average, or -l^2 laplacian(gamma1)"}};
  static constexpr auto state_names = state_layout.names();
  static constexpr auto state_units = state_layout.units();
  static constexpr auto state_descriptions = state_layout.descriptions();
  /// The state variables a material-point CSV carries in its shared columns, whatever the law
  /// (solver::point_table: before density and energy, nan for a law without them): the granular
  /// path's, in the order the CSVs have always had them.
  static constexpr std::array<std::string_view, 7> point_columns{"eta",  "mu",   "gamma1",    "gamma2",
                                                                 "phi1", "phi2", "active_set"};
  static auto pack(const State& s) { return state_layout.pack(s); }
  static void unpack(State& s, const decltype(state_layout)::Values& v) { state_layout.unpack(s, v); }

  /// The case-file keys (anand_gu::kParameters) and their relations.
  static constexpr const auto& parameters = anand_gu::kParameters;
  static constexpr const auto& relations = anand_gu::kRelations;

  /// eta0 = p.initial_relative_density.
  explicit AnandGu(const Params& p);
  /// `initial_eta`: the relative density the bodies start at (their density / rho_s); replaces
  /// p.initial_relative_density.
  AnandGu(const Params& p, double initial_eta);
  State initial_state() const;

  /// Hughes-Winget rotation, elastic trial with the moduli at eta_n (eq. 3), rate-independent
  /// return (above; an elastic trial is its own return), Duvaut-Lions by backward Euler
  /// (eqs. 27-29: T = T_trial + w (Tbar - T_trial), q = q_n + w (qbar - q_n), w = dt/(dt + T_R)).
  /// Status::failed (the state s0) when no active set admits a return.
  Update<State> update(const State& s0, const Mat3& D, const Mat3& W, double dt) const;
  /// Why update(s0, D, W, dt) failed: the trial principal stresses, mu and eta.
  std::string failure_message(const State& s0, const Mat3& D, const Mat3& W, double dt) const;
  /// The output-only fields at the state's stress, mu and eta: phi1 (eqs. 4-7), phi2 (eq. 22).
  /// (Computed for every step they cost a fifth of the update; outputs call this instead.)
  void derive(State& s) const;

  /// The rate-independent return from a trial state in principal values (sorted s1 >= s2 >= s3);
  /// exposed for tests. Returns the principal stresses, mu, eta, the multipliers and the set.
  struct Return {
    std::array<double, 3> s;
    double mu, eta, dgamma1, dgamma2;
    Active active;
  };
  /// `hint`: the active set of the previous step, tried first. Throws NumericalError
  /// (failure_message's text) when no active set admits a return.
  Return return_map(const std::array<double, 3>& trial, double mu_n, double eta_n, int hint = -1) const;

  double wave_speed(const State& s, double rho) const;
  double bulk_sound_speed(const State& s, double rho) const;
  double stored_energy(const State& s) const;  ///< p^2/(2K) + S:S/(4G) at the state's eta, J/m^3
  /// The contact stiffness and spacing follow the plastic compaction only (eta moves only
  /// plastically, eq. 25): K + 4G/3 at eta (eq. 3), Pa, and eta / eta0, the permanent density ratio.
  double contact_modulus(const State& s) const;
  double permanent_compaction(const State& s) const { return s.eta / eta0_; }
  /// bulk_sound_speed, wave_speed and contact_modulus from one evaluation of the moduli (eq. 3):
  /// the solver's per-particle terms after each update (each alone evaluates them).
  struct ElasticTerms {
    double bulk_sound_speed, wave_speed, contact_modulus;
  };
  ElasticTerms elastic_terms(const State& s, double rho) const;

  /// The internal length: the radius R of the nonlocal average of gamma1 (m; 0: none), the length
  /// l of the gradient form (m; 0: none; both 0: the local law), and the state fields the solver
  /// reads (gamma1) and writes (the excess e: gamma1 - gamma1_bar, or -l^2 laplacian(gamma1)).
  double nonlocal_radius() const { return p_.nonlocal_length; }
  double gradient_length() const { return p_.gradient_length; }
  static constexpr std::string_view nonlocal_variable = "gamma1", nonlocal_excess = "gamma1_excess";
  /// The parameters of a step from state s: p_ with cohesion_shift = g e (e = s.gamma1_excess),
  /// bounded so that the effective cohesion stays in [0, 0.9 s*] (eq. 26's atanh(c/s*) needs |c| < s*; a strength lowered by more than its cohesion would move the
  /// cone's apex into compression).
  anand_gu::StepParams step_params(const State& s) const;

  const Params& params() const { return p_; }
  double density() const { return p_.solid_density * eta0_; }  ///< the bodies' initial density

 private:
  /// update() with the step's parameters p (step_params).
  Update<State> update_with(const anand_gu::StepParams& p, const State& s0, const Mat3& D, const Mat3& W,
                            double dt) const;
  Params p_;
  double eta0_;
};

}  // namespace gransph::materials
