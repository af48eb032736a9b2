// Particle splitting (numerics.split_volume): children that fill the parent's domain, with its
// density, velocity and specific energy, so mass, momentum and energy stay the parent's.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "sim/diagnostics.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

/// A gas block moving inside a closed box; `filled`: the block fills the box (no free surface).
std::string moving_box(const std::string& geometry, bool filled = false) {
  const std::string extent = filled ? "x_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\n"
                                    : "x_min = 0.125\nx_max = 0.875\ny_min = 0.125\ny_max = 0.375\n";
  return "[run]\nend_time = 10.0\n[grid]\ngeometry = \"" + geometry +
         "\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\ncell = 0.0625\n"
         "[boundaries]\nx_min = \"wall\"\nx_max = \"wall\"\ny_min = \"" +
         (geometry == "axisymmetric" ? "axis" : "wall") +
         "\"\ny_max = \"wall\"\n"
         "[[materials]]\nname = \"gas\"\n[materials.eos]\ntype = \"ideal_gas\"\ngamma = 1.4\n"
         "[[bodies]]\nmaterial = \"gas\"\ndensity = 1.0\npressure = 1.0\nvelocity = [0.3, 0.2]\n"
         "[bodies.shape]\ntype = \"rectangle\"\n" +
         extent;
}

TEST(ParticleSplitting, ChildrenKeepMassMomentumEnergyAndDensity) {
  for (const std::string geometry : {"planar", "axisymmetric"}) {
    // Every particle starts at a quarter cell: a threshold of 0.2 cells splits them all at once.
    const auto scene = testing::scene_from_text(moving_box(geometry), {"numerics.split_volume=0.2"});
    Simulation sim(scene);
    seed_particles(sim);
    const std::size_t n0 = sim.particles.size();
    const auto before = conserved_sums(sim.particles, 2).back();
    const std::vector<double> density0 = sim.particles.density;
    testing::advance(sim, 1);
    const auto& ps = sim.particles;
    EXPECT_EQ(ps.size(), 4 * n0) << geometry;
    EXPECT_EQ(sim.ledger["split_particles"], static_cast<double>(n0)) << geometry;
    const auto after = conserved_sums(ps, 2).back();
    EXPECT_NEAR(after.mass, before.mass, 1e-14 * before.mass) << geometry;
    EXPECT_NEAR(after.momentum_x, before.momentum_x, 1e-12 * before.mass) << geometry;
    EXPECT_NEAR(after.total_energy(), before.total_energy(), 1e-12 * before.total_energy()) << geometry;
    std::set<std::int32_t> ids(ps.id.begin(), ps.id.end());
    EXPECT_EQ(ids.size(), ps.size()) << geometry;  // every child has its own id
    for (std::size_t p = 0; p < ps.size(); ++p) {
      // the density a child carries is its own volume's: the axisymmetric mass shares follow the radius
      ASSERT_NEAR(ps.mass[p] / ps.volume[p], ps.density[p], 1e-12 * ps.density[p]) << geometry << " " << p;
      ASSERT_NEAR(ps.half_x[p], 0.125 * 0.0625, 0.05 * 0.125 * 0.0625) << geometry;  // a quarter of a quarter cell
    }
  }
}

TEST(ParticleSplitting, OnByDefaultForAFluidAndQuietBelowTheThreshold) {
  const auto fluid = testing::scene_from_text(moving_box("planar"));
  const Simulation on(fluid);
  EXPECT_EQ(std::count(on.process_names.begin(), on.process_names.end(), "particle_splitting"), 1);
  const auto plain = testing::scene_from_text(moving_box("planar"), {"numerics.split_volume=0"});
  Simulation a(plain);
  EXPECT_EQ(std::count(a.process_names.begin(), a.process_names.end(), "particle_splitting"), 0);
  // A gas sloshing in a closed box never expands to a cell per particle (a free surface would:
  // the block's edge particles expanding into vacuum pass 1 cell within 20 steps and split).
  const auto scene = testing::scene_from_text(moving_box("planar", true), {"numerics.split_volume=1"});
  Simulation sim(scene);
  seed_particles(sim);
  const std::size_t n0 = sim.particles.size();
  testing::advance(sim, 20);
  EXPECT_EQ(sim.particles.size(), n0);
  EXPECT_EQ(sim.ledger["split_particles"], 0.0);
}

}  // namespace
}  // namespace inchm
