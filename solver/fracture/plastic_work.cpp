// Energy-type failure by critical plastic work (fracture/fracture.hpp): damage as the plastic
// work per unit volume done on a particle, weighted by the equivalent stress or by the
// tensile principal stress (Cockcroft & Latham), over its critical value.
#include <algorithm>

#include "fracture/fracture.hpp"

namespace inchm {

const scene::BlockSpec& PlasticWork::spec() {
  using scene::key::quantity;
  static const scene::BlockSpec s{
      "materials.fracture (type = \"plastic_work\")",
      "Energy-type failure by critical plastic work (M16): D = sum sigma_w d(eps_p) / W_c, sigma_w = sigma_eq "
      "(weighting = \"equivalent\": the plastic work per unit volume) or max(sigma_1, 0) (\"tensile\": Cockcroft & "
      "Latham 1968); fails at D = 1. Needs [materials.strength].",
      {scene::key::choice("type", "", {"plastic_work"}, "fracture model name"),
       quantity("critical_work", "", units::pressure(),
                "W_c: plastic work per unit volume at failure (energy / volume = pressure, e.g. \"0.6 GPa\" = 600 "
                "MJ/m3)",
                "> 0"),
       scene::key::choice("weighting", "\"equivalent\"", {"equivalent", "tensile"},
                          "\"equivalent\": sigma_eq d(eps_p), all plastic work; \"tensile\": max(sigma_1, 0) "
                          "d(eps_p), no damage while the largest principal stress is compressive"),
       fracture_keys::softening_key()}};
  return s;
}

std::unique_ptr<FractureModel> PlasticWork::make(const scene::Block& block, const StrengthModel* strength) {
  if (strength == nullptr)
    block.fail("type",
               "plastic_work failure accumulates plastic work: the material needs a [materials.strength] block");
  PlasticWorkParameters p;
  p.critical_work = block.real("critical_work");
  p.tensile = block.text("weighting") == "tensile";
  p.softening = block.text("softening") == "linear";
  return std::make_unique<PlasticWork>(p);
}

double PlasticWork::work_stress(double pressure, double sxx, double syy, double sxy) const {
  if (p_.tensile) return std::max(largest_principal_stress(pressure, sxx, syy, sxy), 0.0);
  return equivalent_stress(sxx, syy, sxy);
}

void PlasticWork::advance(const FractureBatch& b) const {
  if (b.plastic_strain_rate == nullptr || b.dev_xx == nullptr) return;  // no strength: no plastic flow
  for (const auto p : *b.particles) {
    const double rate = b.plastic_strain_rate[p];
    if (!(rate > 0.0)) continue;
    const double sigma = work_stress(b.pressure[p], b.dev_xx[p], b.dev_yy[p], b.dev_xy[p]);
    settle_damage(b, p, b.damage[p] + sigma * rate * b.dt * inv_critical_);
  }
}

}  // namespace inchm
