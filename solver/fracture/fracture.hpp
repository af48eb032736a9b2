#pragma once
/// @file fracture.hpp
/// @brief Fracture models (M16): which particles of a material fail at their current state,
/// called once per material per batch (virtual dispatch per material, not per particle), like
/// the EOS and the strength models.
///
/// A material is composed: `[materials.eos]` + optional `[materials.strength]` + optional
/// `[materials.fracture]` (absent: the material never fails). The model only decides failure;
/// what a failed particle does (no tension, no shear while open, compression back when it
/// closes, its void volume) is the fracture process (solver/processes/fracture/).
///
/// - `pressure_cutoff` (the paper's instant fracture, the model of the EFP case):
///     spall_pressure P_sp [pressure, required, < 0];
///     criterion = "pressure" (default: fails when P < P_sp) | "principal_stress" (fails when
///     the largest principal stress of sigma = -P I + S exceeds -P_sp; without strength S = 0
///     and the two agree).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scene/block.hpp"

namespace inchm {

/// Inputs and outputs of one batched failure test, as named arrays indexed by particle.
struct FractureBatch {
  const std::vector<std::int32_t>* particles = nullptr;  ///< which particles to test
  const double* pressure = nullptr;                      ///< P [100 GPa] (from the EOS)
  /// Stress deviator S (xx, yy, xy; tt = -(xx + yy)) [100 GPa]; null without strength (S = 0).
  const double* dev_xx = nullptr;
  const double* dev_yy = nullptr;
  const double* dev_xy = nullptr;
  std::vector<std::int32_t>* failed = nullptr;  ///< out: the particles of the batch that fail now
};

class FractureModel {
 public:
  virtual ~FractureModel() = default;
  /// Append to batch.failed the particles of the batch whose state meets the criterion (the
  /// caller passes only intact particles).
  virtual void test(const FractureBatch& batch) const = 0;
  virtual std::string name() const = 0;
};

struct FractureEntry {
  const scene::BlockSpec* spec;
  std::function<std::unique_ptr<FractureModel>(const scene::Block&)> make;
};

/// The fracture registry: scene name -> keys and factory.
const std::vector<std::pair<std::string, FractureEntry>>& fracture_registry();

/// Instant fracture at a spall pressure.
class PressureCutoff final : public FractureModel {
 public:
  enum class Criterion { Pressure, PrincipalStress };
  PressureCutoff(double spall_pressure, Criterion criterion) : spall_(spall_pressure), criterion_(criterion) {}
  static const scene::BlockSpec& spec();
  static std::unique_ptr<FractureModel> make(const scene::Block& block);
  void test(const FractureBatch& batch) const override;
  std::string name() const override { return "pressure_cutoff"; }
  double spall_pressure() const { return spall_; }

 private:
  double spall_;  ///< P_sp < 0 [100 GPa]
  Criterion criterion_;
};

/// The largest principal stress of sigma = -P I + S (tension positive), S = (xx, yy, xy) with
/// the out-of-plane component tt = -(xx + yy).
double largest_principal_stress(double pressure, double sxx, double syy, double sxy);

}  // namespace inchm
