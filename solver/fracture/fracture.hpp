#pragma once
/// @file fracture.hpp
/// @brief Fracture models (M16): how a material's damage D advances over a step and which
/// particles fail (reach D = 1), called once per material per step (virtual dispatch per
/// material, not per particle), like the EOS and the strength models.
///
/// A material is composed: `[materials.eos]` + optional `[materials.strength]` + optional
/// `[materials.fracture]` (absent: the material never fails). The model only advances damage
/// and decides failure; what a failed particle does (no tension, no shear while open,
/// compression back when it closes, its void volume) is the fracture process
/// (solver/processes/fracture/), which owns the per-particle field `damage`.
///
/// Damage D in [0, 1]: 0 intact, 1 failed; 0 < D < 1 is a damaged, still intact particle. The
/// process passes a model the material's particles with D < 1, the step dt and the state at
/// n+1 (P, S, E from the EOS and strength stages of this step, the plastic strain rate of this
/// step's radial return); the model writes their new D and lists those that reach D >= 1 (it
/// sets their D to exactly 1).
///
/// - `pressure_cutoff` (the paper's instant fracture, the model of the EFP case): D jumps 0 -> 1.
///     spall_pressure P_sp [pressure, required, < 0];
///     criterion = "pressure" (default: fails when P < P_sp) | "principal_stress" (fails when
///     the largest principal stress of sigma = -P I + S exceeds -P_sp; without strength S = 0
///     and the two agree).
/// - `tuler_butcher` (kinetic type; F.R. Tuler & B.M. Butcher, "A criterion for the time
///   dependence of dynamic fracture", Int. J. Fract. Mech. 4 (1968) 431-437):
///     K_acc(t) = integral of (sigma_1 - sigma_r)^lambda dt over the time where sigma_1 > sigma_r,
///     failure at K_acc >= K; D = K_acc / K. Explicit (forward Euler) in time: each step adds
///     (sigma_1^{n+1} - sigma_r)^lambda dt^{n+1/2} with the stress at the end of the step, so the
///     failure time is resolved to one step (first order in dt).
///     threshold_stress sigma_r [pressure, required, >= 0]; exponent lambda [1, required, > 0];
///     critical_integral K [required, > 0], a number in integral_pressure_unit^lambda *
///     integral_time_unit (defaults "1 GPa" and "1 us": K = 0.8 with lambda = 2 is
///     0.8 GPa^2 us); criterion = "principal_stress" (default; sigma_1 the largest principal
///     stress of -P I + S, tension positive) | "pressure" (sigma_1 = -P); without strength both
///     are -P. softening (below).
/// - `johnson_cook` (ductile, plastic-strain type; G.R. Johnson & W.H. Cook, "Fracture
///   characteristics of three metals subjected to various strains, strain rates, temperatures
///   and pressures", Eng. Fract. Mech. 21 (1985) 31-48):
///     D = sum over steps of d(eps_p) / eps_f,
///     eps_f = max([D1 + D2 exp(D3 sigma*)] [1 + D4 ln max(epsdot*, 1)] [1 + D5 T*], eps_f_min),
///     sigma* = -P / sigma_eq (triaxiality), sigma_eq = sqrt(3/2 S:S) (S:S with S_tt),
///     epsdot* = epsdot_p / epsdot_0, T* = clamp((T - T_room) / (T_melt - T_room), 0, 1).
///     d1..d5 [1; d1, d2 required; d3 default 0 (write the paper's sign: negative for ductile
///     metals), d4 0, d5 0]; reference_strain_rate epsdot_0 [rate, "1 1/s"]; min_failure_strain
///     eps_f_min [1, 0]; softening (below). The increment d(eps_p) = epsdot_p dt is this step's
///     radial return (the strength fields plastic_strain_rate, rate = d(eps_p) / dt). Needs a
///     `[materials.strength]` on the material (an InputError otherwise). T* uses the strength
///     model's temperature (T = T_room + E / c_v, its room_temperature, specific_heat and
///     melt_temperature: johnson_cook and steinberg_guinan have them); d5 != 0 with a strength
///     model without temperature (ideal_elastoplastic) is an InputError. Choices stated as
///     approximations: the rate term is not applied below epsdot_0 (ln max(epsdot*, 1), as the
///     strength model's Johnson-Cook rate term); no damage where sigma_eq = 0 (a melted or
///     unstressed particle: the triaxiality is undefined); eps_f <= 0 (a fit with D1 < 0 at high
///     triaxiality and eps_f_min = 0) fails the particle at its first plastic increment; no
///     triaxiality cut-off in compression (the 1985 form; Bao-Wierzbicki's sigma* < -1/3 is not
///     applied); the increment uses sigma*, epsdot*, T* at the end of the step.
///
/// - `plastic_work` (energy type: failure at a critical plastic work per unit volume; the
///   tensile weighting is M.G. Cockcroft & D.J. Latham, "Ductility and the workability of
///   metals", J. Inst. Metals 96 (1968) 33-39):
///     D = sum over steps of sigma_w d(eps_p) / W_c, sigma_w = sigma_eq (weighting =
///     "equivalent", default: the plastic work sigma_eq d(eps_p) per unit volume, von Mises flow)
///     or max(sigma_1, 0) (weighting = "tensile": Cockcroft-Latham, the largest principal stress
///     of -P I + S; no damage while it is compressive, so a penetrator's nose under pressure
///     does not fail by its shear work alone). critical_work W_c [pressure = energy per volume,
///     required, > 0]; softening (below). The increment d(eps_p) = epsdot_p dt and the stresses
///     are this step's radial return and EOS (end of the step), as for johnson_cook. Needs a
///     `[materials.strength]` (an InputError otherwise).
///
/// Damage softening (`softening` key of tuler_butcher, johnson_cook and plastic_work): "linear" (default):
/// an intact particle with 0 < D < 1 has Y and G of its strength model scaled by (1 - D) (the
/// strength models get D through StrengthBatch::damage; solver/strength/strength.hpp). Y and G
/// at n+1 see D^{n+1}: where a model softens, fracture_test runs before strength_state (it
/// needs no Y or G of the new state), so a restart, which evaluates Y and G from the dumped D,
/// continues bit for bit; "none": damage only decides failure. A failed particle (D = 1) keeps its unscaled Y, G: it
/// carries no shear anyway (the process zeroes S) and G enters the time step and the shear-release diagnostic as
/// before. pressure_cutoff has no intermediate damage and never softens.
///
/// Energy: a model changes no energy (D is a state variable), so nothing is booked for it
/// beyond the process's fracture_failures count and fracture_shear_release diagnostic.
/// Softening lowers Y: the next radial return takes S to the lower yield surface; that part of
/// the deviator's elastic energy becomes plastic work. It stays in E either way: E holds the
/// deviatoric work dt V S* : D done on the particle (update_deviator), elastic and dissipated
/// alike, and is not recomputed from S, so the balance needs no term (it closes to round-off
/// with softening, tests/processes/test_fracture.cpp). Lowering G at fixed S changes no energy
/// either (it changes how fast S grows, and S:S / (4 G), the estimate of the elastic part
/// used by fracture_shear_release when the particle fails).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scene/block.hpp"

namespace inchm {

class StrengthModel;

/// Inputs and outputs of one batched damage step, as named arrays indexed by particle.
struct FractureBatch {
  const std::vector<std::int32_t>* particles = nullptr;  ///< which particles to advance (intact: D < 1)
  double dt = 0;                                         ///< the step [us]
  const double* pressure = nullptr;                      ///< P^{n+1} [100 GPa] (from the EOS)
  /// Stress deviator S^{n+1} (xx, yy, xy; tt = -(xx + yy)) [100 GPa]; null without strength (S = 0).
  const double* dev_xx = nullptr;
  const double* dev_yy = nullptr;
  const double* dev_xy = nullptr;
  /// Equivalent plastic strain rate of this step's radial return [1/us]: the increment is
  /// rate * dt. Null without strength (no plastic flow).
  const double* plastic_strain_rate = nullptr;
  const double* energy = nullptr;               ///< specific internal energy E^{n+1} [cm^2/us^2]
  double* damage = nullptr;                     ///< in/out: D [1] (set to 1 for the particles that fail)
  std::vector<std::int32_t>* failed = nullptr;  ///< out: the particles of the batch that fail now (appended)
};

class FractureModel {
 public:
  virtual ~FractureModel() = default;
  /// Advance D of the batch's particles over the step dt and append to batch.failed those that
  /// reach D >= 1 (their D becomes exactly 1). The caller passes only intact particles (D < 1).
  virtual void advance(const FractureBatch& batch) const = 0;
  virtual std::string name() const = 0;
  /// Whether intact particles with 0 < D < 1 get Y and G scaled by (1 - D) (the `softening` key).
  virtual bool softens() const { return false; }
};

struct FractureEntry {
  const scene::BlockSpec* spec;
  /// Build from the validated block; `strength` is the material's strength model (null: none),
  /// for the models that need plastic strain and temperature.
  std::function<std::unique_ptr<FractureModel>(const scene::Block&, const StrengthModel* strength)> make;
};

/// The fracture registry: scene name -> keys and factory.
const std::vector<std::pair<std::string, FractureEntry>>& fracture_registry();

/// What a stress-based model compares: the pressure (sigma_1 = -P) or the largest principal stress.
enum class StressCriterion { Pressure, PrincipalStress };

/// Instant fracture at a spall pressure.
class PressureCutoff final : public FractureModel {
 public:
  using Criterion = StressCriterion;
  PressureCutoff(double spall_pressure, Criterion criterion) : spall_(spall_pressure), criterion_(criterion) {}
  static const scene::BlockSpec& spec();
  static std::unique_ptr<FractureModel> make(const scene::Block& block, const StrengthModel* strength);
  void advance(const FractureBatch& batch) const override;
  std::string name() const override { return "pressure_cutoff"; }
  double spall_pressure() const { return spall_; }

 private:
  double spall_;  ///< P_sp < 0 [100 GPa]
  Criterion criterion_;
};

/// Tuler-Butcher's damage integral, resolved to internal units.
struct TulerButcherParameters {
  double threshold = 0;          ///< sigma_r [100 GPa]
  double exponent = 1;           ///< lambda [1]
  double critical_integral = 1;  ///< K [(100 GPa)^lambda us]
  StressCriterion criterion = StressCriterion::PrincipalStress;
  bool softening = true;
};

/// Kinetic (cumulative-stress) fracture: D += (sigma_1 - sigma_r)^lambda dt / K while sigma_1 > sigma_r.
class TulerButcher final : public FractureModel {
 public:
  explicit TulerButcher(const TulerButcherParameters& p) : p_(p), inv_k_(1.0 / p.critical_integral) {}
  static const scene::BlockSpec& spec();
  static std::unique_ptr<FractureModel> make(const scene::Block& block, const StrengthModel* strength);
  void advance(const FractureBatch& batch) const override;
  std::string name() const override { return "tuler_butcher"; }
  bool softens() const override { return p_.softening; }
  /// The damage rate dD/dt = (sigma_1 - sigma_r)^lambda / K at a stress sigma_1 [1/us] (0 at or below sigma_r).
  double damage_rate(double sigma1) const;
  const TulerButcherParameters& parameters() const { return p_; }

 private:
  TulerButcherParameters p_;
  double inv_k_;  ///< 1 / K
};

/// Johnson-Cook failure, resolved to internal units.
struct JohnsonCookFailureParameters {
  double d1 = 0, d2 = 0, d3 = 0, d4 = 0, d5 = 0;
  double reference_rate = 1e-6;  ///< epsdot_0 [1/us]
  double min_failure_strain = 0;
  /// T = T_room + E / c_v and T_melt, from the strength model (inv_cv = 0 when it has none: T* = 0).
  double room_temperature = 300, inv_cv = 0, melt_temperature = 1;
  bool softening = true;
};

/// Ductile failure by accumulated plastic strain: D += d(eps_p) / eps_f(sigma*, epsdot*, T*).
class JohnsonCookFailure final : public FractureModel {
 public:
  explicit JohnsonCookFailure(const JohnsonCookFailureParameters& p) : p_(p) {}
  static const scene::BlockSpec& spec();
  static std::unique_ptr<FractureModel> make(const scene::Block& block, const StrengthModel* strength);
  void advance(const FractureBatch& batch) const override;
  std::string name() const override { return "johnson_cook"; }
  bool softens() const override { return p_.softening; }
  /// eps_f at a triaxiality sigma* = -P / sigma_eq, a plastic strain rate [1/us] and a specific
  /// internal energy [cm^2/us^2] (for T*), floored at min_failure_strain.
  double failure_strain(double triaxiality, double plastic_strain_rate, double energy) const;
  /// T* = clamp((T - T_room) / (T_melt - T_room), 0, 1) at a specific internal energy.
  double homologous_temperature(double energy) const;
  const JohnsonCookFailureParameters& parameters() const { return p_; }

 private:
  JohnsonCookFailureParameters p_;
};

/// Critical plastic work, resolved to internal units.
struct PlasticWorkParameters {
  double critical_work = 1;  ///< W_c [100 GPa = 1e11 J/m^3]
  bool tensile = false;      ///< weight by max(sigma_1, 0) (Cockcroft-Latham) instead of sigma_eq
  bool softening = true;
};

/// Energy-type failure: D += sigma_w d(eps_p) / W_c.
class PlasticWork final : public FractureModel {
 public:
  explicit PlasticWork(const PlasticWorkParameters& p) : p_(p), inv_critical_(1.0 / p.critical_work) {}
  static const scene::BlockSpec& spec();
  static std::unique_ptr<FractureModel> make(const scene::Block& block, const StrengthModel* strength);
  void advance(const FractureBatch& batch) const override;
  std::string name() const override { return "plastic_work"; }
  bool softens() const override { return p_.softening; }
  /// sigma_w of the weighting at a state [100 GPa].
  double work_stress(double pressure, double sxx, double syy, double sxy) const;
  const PlasticWorkParameters& parameters() const { return p_; }

 private:
  PlasticWorkParameters p_;
  double inv_critical_;  ///< 1 / W_c
};

/// Store a particle's new damage d of a batch: at d >= 1 it fails (D exactly 1, listed in
/// batch.failed), below it keeps d.
inline void settle_damage(const FractureBatch& batch, std::int32_t p, double d) {
  if (d >= 1.0) {
    batch.damage[p] = 1.0;
    batch.failed->push_back(p);
  } else {
    batch.damage[p] = d;
  }
}

/// The largest principal stress of sigma = -P I + S (tension positive), S = (xx, yy, xy) with
/// the out-of-plane component tt = -(xx + yy).
double largest_principal_stress(double pressure, double sxx, double syy, double sxy);

/// The von Mises equivalent stress sqrt(3/2 S:S) of a deviator (xx, yy, xy; tt = -(xx + yy)).
double equivalent_stress(double sxx, double syy, double sxy);

namespace fracture_keys {
/// The `softening` key of the damage models ("linear" | "none", default "linear").
scene::KeySpec softening_key();
}  // namespace fracture_keys

}  // namespace inchm
