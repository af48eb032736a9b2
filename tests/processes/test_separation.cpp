// Loss of continuity (M8) as a process: [contact] fields = "fragments" puts every connected
// piece of a body on a velocity field that no neighbouring piece shares. Checked: the plan and
// the grid's fields, the colouring (pieces far apart may share a field, pieces a cell apart may
// not), a spalling plate whose two sides end on different fields with the closed-box energy
// balance to round-off, and a restart that continues bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/errors.hpp"
#include "fracture/fragments.hpp"
#include "io/snapshot.hpp"
#include "processes/separation/separation_process.hpp"
#include "sim/diagnostics.hpp"
#include "sim/driver.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

/// A planar strip in a box of walls: a steel flyer (0.2 cm, 200 m/s) into a steel plate from
/// x = 0.3 to 0.7 with a slot [slot_lo, slot_hi] cut through it (none when equal), instant
/// fracture at -1 GPa, contact with one field per fragment.
std::string strip(double slot_lo, double slot_hi, const std::string& end_time = "3.0") {
  std::string slot;
  if (slot_hi > slot_lo)
    slot = "[[bodies.shape.subtract]]\ntype = \"rectangle\"\nx_min = " + std::to_string(slot_lo) +
           "\nx_max = " + std::to_string(slot_hi) + "\ny_min = 0.0\ny_max = 0.1\n";
  return "[run]\nend_time = " + end_time + R"(
[grid]
x_min = 0.0
x_max = 1.0
y_min = 0.0
y_max = 0.1
cell = 0.025
[boundaries]
x_min = "wall"
x_max = "wall"
y_min = "wall"
y_max = "wall"
[output]
times = [1.5]
[contact]
fields = "fragments"
[[materials]]
name = "steel"
[materials.eos]
type = "mie_gruneisen"
rho0 = "7.85 g/cm3"
c0 = "5.5 km/s"
n = 3.5
gruneisen = 1.33
[materials.fracture]
type = "pressure_cutoff"
spall_pressure = "-1 GPa"
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["200 m/s", "3 m/s"]
[bodies.shape]
type = "rectangle"
x_min = 0.1
x_max = 0.3
y_min = 0.0
y_max = 0.1
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.3
x_max = 0.7
y_min = 0.0
y_max = 0.1
)" + slot;
}

std::set<std::int32_t> fields_in(const Simulation& sim, double x_lo, double x_hi) {
  std::set<std::int32_t> out;
  for (std::size_t p = 0; p < sim.particles.size(); ++p)
    if (sim.particles.x[p] > x_lo && sim.particles.x[p] < x_hi) out.insert(sim.particles.field[p]);
  return out;
}

TEST(Separation, OnWithFragmentFieldsOnly) {
  const auto scene = testing::scene_from_text(strip(0, 0));
  Simulation sim(scene);
  EXPECT_EQ(sim.process_names, (std::vector<std::string>{"contact", "fracture", "separation", "volume_audit"}));
  EXPECT_EQ(sim.grid.fields(), 16);
  const auto& plan = sim.plan;
  const auto at = [&](const std::string& name) {
    return std::find_if(plan.begin(), plan.end(), [&](const Stage& s) { return s.name == name; }) - plan.begin();
  };
  EXPECT_EQ(at("assign_fragment_fields"), at("fracture_test") + 1);  // walls: no remove_outflow
  const auto bodies =
      testing::scene_from_text(strip(0, 0), {"contact.fields=\"bodies\""});  // kept: sim holds a reference
  Simulation plain(bodies);
  EXPECT_EQ(plain.grid.fields(), 2);
  EXPECT_EQ(plain.particles.process_fields.count("body"), 0u);
  EXPECT_THROW(testing::scene_from_text(strip(0, 0), {"contact.max_fields=100"}), InputError);
}

TEST(Separation, PiecesSharingANodeNeverShareAField) {
  // A slot of one cell: the plate's two pieces reach common nodes, so their fields differ;
  // the front piece's differs from the flyer's (they touch). (A Simulation keeps a reference
  // to its scene: each scene is a named local.)
  {
    const auto scene = testing::scene_from_text(strip(0.5, 0.525));
    Simulation sim(scene);
    seed_particles(sim);
    EXPECT_EQ(sim.ledger["separation_fragments"], 3.0);
    const auto flyer = fields_in(sim, 0.1, 0.3), front = fields_in(sim, 0.3, 0.5), rear = fields_in(sim, 0.525, 0.7);
    ASSERT_EQ(flyer.size(), 1u);
    ASSERT_EQ(front.size(), 1u);
    ASSERT_EQ(rear.size(), 1u);
    EXPECT_NE(*front.begin(), *rear.begin());
    EXPECT_NE(*flyer.begin(), *front.begin());
  }
  // A slot of 12 cells: no node in common (a particle reaches 2 h + its half-width, with the
  // one-cell margin), so the colouring may give the rear piece the flyer's field: it does
  // (greedy, label order: flyer 0, front 1, rear the lowest free colour, 0).
  {
    const auto scene = testing::scene_from_text(strip(0.35, 0.65));
    Simulation sim(scene);
    seed_particles(sim);
    const auto flyer = fields_in(sim, 0.1, 0.3), rear = fields_in(sim, 0.65, 0.7);
    ASSERT_EQ(rear.size(), 1u);
    EXPECT_EQ(*flyer.begin(), *rear.begin());
    EXPECT_EQ(sim.ledger["separation_shared"], 0.0);
  }
}

TEST(Separation, SpallingPiecesNeverShareAFieldAndEnergyBalances) {
  const auto scene = testing::scene_from_text(strip(0, 0));
  Simulation sim(scene);
  seed_particles(sim);
  const auto start = conserved_sums(sim.particles, 1).back();
  const Baseline base = baseline_of(sim);
  double worst = 0.0;
  testing::advance(sim, 200, [&](const Simulation& s, const Stage& stage) {
    if (stage.name != "choose_time_step") return;
    worst = std::max(worst, std::abs(testing::balance_now(s, base).energy_imbalance) / start.total_energy());
  });
  // The invariant, checked pair by pair on the final state: two particles of different pieces
  // whose stencils share a node (centres within 2 h + their half-widths on both axes) move on
  // different fields, unless both are dust of one body (its debris shares one field). The
  // pieces: the process's own rule, found again here with the finder.
  const auto& ps = sim.particles;
  const auto& damage = ps.process_fields.at("damage");
  const auto& body = ps.process_fields.at("body");
  std::vector<std::int32_t> group(ps.size());
  for (std::size_t p = 0; p < ps.size(); ++p) group[p] = static_cast<std::int32_t>(body[p]);
  const auto failed = failed_from_damage(damage);
  FragmentOptions options;
  options.failed_links = kSeparationFailedLinks;
  const Fragments found = find_fragments(fragment_input(ps, group, failed), options);
  const double h = sim.grid.h();
  long pairs = 0, sharing = 0;
  for (std::size_t p = 0; p < ps.size(); ++p)
    for (std::size_t q = p + 1; q < ps.size(); ++q) {
      const auto fp = found.label[p], fq = found.label[q];
      if (fp == fq) continue;
      if (found.fragments[fp].dust && found.fragments[fq].dust && group[p] == group[q]) continue;
      if (std::abs(ps.x[p] - ps.x[q]) >= 2 * h + ps.half_x[p] + ps.half_x[q]) continue;
      if (std::abs(ps.y[p] - ps.y[q]) >= 2 * h + ps.half_y[p] + ps.half_y[q]) continue;
      ++pairs;
      if (ps.field[p] == ps.field[q]) ++sharing;
    }
  EXPECT_GT(pairs, 0);  // pieces do neighbour each other (the spall planes)
  EXPECT_EQ(sharing, 0);
  double failed_count = 0;
  for (const auto d : damage) failed_count += d >= 1.0 ? 1.0 : 0.0;
  EXPECT_GT(failed_count, 0.0);
  EXPECT_GE(sim.ledger["separation_fragments"], 3.0);
  EXPECT_GT(sim.ledger["separation_searches"], 1.0);
  EXPECT_LE(worst, 1e-12);
  std::cout << "[ measured ] " << failed_count << " failed, fragments " << sim.ledger["separation_fragments"] << ", "
            << pairs << " neighbouring pairs of different pieces, worst energy drift " << worst << "\n";
}

TEST(Separation, RestartsBitForBit) {
  const fs::path base = fs::temp_directory_path() / ("inchm_separation_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto scene = testing::scene_from_text(strip(0, 0));
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  straight.threads = 1;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);
  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  ASSERT_TRUE(a.real_fields.count("body"));
  for (const auto& [name, values] : a.real_fields) EXPECT_EQ(values, b.real_fields.at(name)) << name;
  for (const auto& [name, values] : a.int_fields) EXPECT_EQ(values, b.int_fields.at(name)) << name;
  fs::remove_all(base);
}

}  // namespace
}  // namespace inchm
