// Conservation with strength (M4 + M13): two elastoplastic bodies collide in a closed box of
// fixed walls. Total energy (kinetic + internal, internal including the deviatoric work) stays
// constant to round-off, mass exactly, and momentum changes only by the wall impulse; planar
// and axisymmetric, with the ideal and the Johnson-Cook models, with the M14 viscous terms, and
// with a gas between the bodies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

/// A steel disc at 500 m/s (and 100 m/s sideways) into a copper plate, in a closed box.
std::string colliding_solids(const std::string& geometry, bool with_gas) {
  const bool axi = geometry == "axisymmetric";
  std::string s = std::string("[run]\nend_time = 100.0\n[grid]\ngeometry = \"") + geometry +
                  "\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\ncell = 0.03125\n[boundaries]\ny_min = \"" +
                  (axi ? "axis" : "wall") + R"("
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "4.67 km/s"
n = 5
gruneisen = 2
[materials.strength]
type = "ideal_elastoplastic"
yield_strength = "0.7 GPa"
poisson_ratio = 0.28
[[materials]]
name = "copper"
[materials.eos]
type = "mie_gruneisen_us_up"
rho0 = "8.93 g/cm3"
c0 = "3.94 km/s"
s = 1.49
gruneisen0 = 2.02
[materials.strength]
type = "johnson_cook"
poisson_ratio = 0.34
yield_strength = "90 MPa"
hardening_modulus = "292 MPa"
hardening_exponent = 0.31
strain_rate_coefficient = 0.025
thermal_softening_exponent = 1.09
melt_temperature = 1356
specific_heat = "383 J/kg/K"
[[materials]]
name = "air"
[materials.eos]
type = "ideal_gas"
)";
  if (with_gas)
    s += "[[bodies]]\nmaterial = \"air\"\ndensity = 0.01\npressure = \"0.1 GPa\"\n[bodies.shape]\ntype = "
         "\"rectangle\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\n";
  s += R"([[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["500 m/s", "100 m/s"]
[bodies.shape]
type = "disc"
centre = [0.3, 0.2]
radius = 0.15
[[bodies]]
material = "copper"
density = "8.93 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.5
x_max = 0.8
y_min = 0.0
y_max = 0.4
)";
  return s;
}

struct Variant {
  std::string geometry;
  bool gas;
  std::vector<std::string> overrides;
};

class SolidBox : public ::testing::TestWithParam<Variant> {};

TEST_P(SolidBox, ConservesMassMomentumAndEnergyOver1000Steps) {
  const auto& v = GetParam();
  const auto scene = testing::scene_from_text(colliding_solids(v.geometry, v.gas), v.overrides);
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 3).back();
  const Baseline base = baseline_of(sim);
  testing::ForceImpulse force_impulse;
  testing::advance(sim, 1000, force_impulse);
  const auto end = conserved_sums(sim.particles, 3).back();
  const auto& ps = sim.particles;

  // It did collide and flow plastically: kinetic energy went into internal energy, both
  // materials have plastic strain.
  EXPECT_GT(start.kinetic_energy - end.kinetic_energy, 0.3 * start.kinetic_energy);
  double steel_eps = 0, copper_eps = 0;
  for (std::size_t p = 0; p < ps.size(); ++p)
    (ps.material[p] == 0 ? steel_eps : copper_eps) =
        std::max(ps.material[p] == 0 ? steel_eps : copper_eps, ps.plastic_strain[p]);
  EXPECT_GT(steel_eps, 0.01);
  EXPECT_GT(copper_eps, 0.01);

  if (sim.ledger["split_particles"] == 0.0) EXPECT_EQ(end.mass, start.mass);
  else  // the gas region's split children share their parents' mass: the sum's last bits move
    EXPECT_NEAR(end.mass, start.mass,
                static_cast<double>(ps.size() - 1) * std::numeric_limits<double>::epsilon() * start.mass);
  const double drift = std::abs(testing::balance_now(sim, base).energy_imbalance) / start.total_energy();
  EXPECT_LE(drift, 1e-12);
  std::cout << "[ measured ] " << v.geometry << (v.gas ? " +gas" : "") << ": energy drift " << drift << ", floors "
            << sim.ledger["energy_floor_count"] << ", max plastic strain steel " << steel_eps << " copper "
            << copper_eps << "\n";
  EXPECT_LE(std::abs(sim.ledger["boundary_work"]) / start.total_energy(), 1e-13);  // fixed walls: no work
  const auto& l = sim.ledger;
  const double scale = force_impulse.total + l["boundary_impulse_magnitude"];
  EXPECT_LE(std::abs(balance_residual(end.momentum_x, start.momentum_x, l, Budget::MomentumX)) / scale, 1e-12);
  if (v.geometry == "planar")
    EXPECT_LE(std::abs(balance_residual(end.momentum_y, start.momentum_y, l, Budget::MomentumY)) / scale, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Variants, SolidBox,
                         ::testing::Values(Variant{"planar", false, {}}, Variant{"axisymmetric", false, {}},
                                           Variant{"planar", true, {}},
                                           Variant{"planar",
                                                   false,
                                                   {"materials.0.strength.lambda1=\"1e4 Pa*s\"",
                                                    "materials.1.strength.lambda2=\"1e4 Pa*s\""}},
                                           Variant{"planar", false, {"numerics.time_centred_pressure=false"}},
                                           Variant{"planar", false, {"numerics.half_step_velocity=reprojected"}},
                                           Variant{"axisymmetric", false, {"numerics.half_step_velocity=reprojected"}},
                                           Variant{"planar", true, {"numerics.half_step_velocity=reprojected"}}),
                         [](const auto& info) { return "v" + std::to_string(info.index) + "_" + info.param.geometry; });

}  // namespace
}  // namespace inchm
