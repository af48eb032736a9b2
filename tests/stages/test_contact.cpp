// Contact between bodies (M6, solver/processes/contact/contact_stages.cpp): each body on its own velocity field.
// - A closed box with an elastoplastic disc thrown into a plate: energy (with the contact's
//   heat or its ledger term) and momentum (against the walls' impulse) to round-off, planar and
//   axisymmetric, with and without friction; the contact did act.
// - Two elastic blocks meeting head on separate again with [contact]; with one shared field
//   (no [contact]) they stay stuck: the test that the contact is what lets them go.
// - The normal of a flat face across the axis of an axisymmetric grid is axial.
// - Restart from a mid-run dump continues bit for bit (the velocity field is in the dump); a
//   dump without it is an input error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "io/snapshot.hpp"
#include "sim/diagnostics.hpp"
#include "sim/driver.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

const char* kSteel = R"([[materials]]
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
)";

/// A steel disc at 500 m/s (and 100 m/s sideways) into a steel plate, in a closed box.
std::string disc_into_plate(const std::string& geometry, const std::string& contact) {
  const bool axi = geometry == "axisymmetric";
  return std::string("[run]\nend_time = 100.0\n[grid]\ngeometry = \"") + geometry +
         "\"\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 0.5\ncell = 0.03125\n[boundaries]\ny_min = \"" +
         (axi ? "axis" : "wall") + "\"\n" + contact + kSteel + R"([[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["500 m/s", "100 m/s"]
[bodies.shape]
type = "disc"
centre = [0.3, 0.2]
radius = 0.15
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
[bodies.shape]
type = "rectangle"
x_min = 0.47
x_max = 0.8
y_min = 0.0
y_max = 0.4
)";
}

struct Variant {
  std::string geometry;
  std::string contact;
};

class ContactBox : public ::testing::TestWithParam<Variant> {};

TEST_P(ContactBox, ConservesMomentumAndEnergyAndActs) {
  const auto& v = GetParam();
  const auto scene = testing::scene_from_text(disc_into_plate(v.geometry, v.contact));
  Simulation sim(scene);
  seed_particles(sim);
  ASSERT_EQ(sim.grid.fields(), 2);
  const auto start = conserved_sums(sim.particles, 1).back();
  const Baseline base = baseline_of(sim);
  testing::ForceImpulse force_impulse;
  long contact_steps = 0;
  testing::advance(sim, 600, [&](const Simulation& s, const Stage& stage) {
    force_impulse(s, stage);
    if (stage.name == "resolve_contact") contact_steps += s.contact_nodes > 0;
  });
  const auto end = conserved_sums(sim.particles, 1).back();
  const auto& l = sim.ledger;
  EXPECT_GT(contact_steps, 300);
  EXPECT_LT(l["contact_work"], -1e-6 * start.total_energy());  // an inelastic impact: it took energy
  if (sim.settings.contact_heat_to_internal)
    EXPECT_NEAR(l["contact_heat"], -l["contact_work"], 1e-12 * start.total_energy());  // all of it returned
  else EXPECT_EQ(l["contact_heat"], 0.0);
  EXPECT_EQ(end.mass, start.mass);
  const double drift = std::abs(testing::balance_now(sim, base).energy_imbalance) / start.total_energy();
  EXPECT_LE(drift, 1e-12);
  const double scale = force_impulse.total + l["boundary_impulse_magnitude"];
  EXPECT_LE(std::abs(balance_residual(end.momentum_x, start.momentum_x, l, Budget::MomentumX)) / scale, 1e-12);
  if (v.geometry == "planar")
    EXPECT_LE(std::abs(balance_residual(end.momentum_y, start.momentum_y, l, Budget::MomentumY)) / scale, 1e-12);
  std::string label = v.contact;
  std::replace(label.begin(), label.end(), '\n', ' ');
  std::cout << "[ measured ] " << v.geometry << " " << label << ": energy drift " << drift << ", contact work / E0 "
            << l["contact_work"] / start.total_energy() << ", contact steps " << contact_steps << "\n";
}

INSTANTIATE_TEST_SUITE_P(
    Variants, ContactBox,
    ::testing::Values(
        Variant{"planar", "[contact]\n"}, Variant{"axisymmetric", "[contact]\n"},
        Variant{"planar", "[contact]\nfriction = 0.3\n"},
        Variant{"axisymmetric", "[contact]\nfriction = 0.3\nheat = \"ledger\"\n"},
        // The re-projected half-step velocity rebooks the contact's energy terms.
        Variant{"planar", "[contact]\nfriction = 0.3\n[numerics]\nhalf_step_velocity = \"reprojected\"\n"},
        Variant{"axisymmetric", "[contact]\nheat = \"ledger\"\n[numerics]\nhalf_step_velocity = \"reprojected\"\n"},
        Variant{"planar", "[contact]\n[numerics]\nhalf_step_velocity = \"reprojected\"\n"},
        Variant{"planar",
                "[contact]\nfriction = 0.3\nheat = \"ledger\"\n[numerics]\nhalf_step_velocity = \"reprojected\"\n"}),
    [](const auto& info) { return "v" + std::to_string(info.index) + "_" + info.param.geometry; });

/// Two steel blocks 0.5 cm long meeting at x = 1 with +-10 m/s (uniaxial strain).
std::string head_on(bool contact) {
  return std::string(R"([run]
end_time = 3.0
[grid]
x_min = 0.0
x_max = 2.0
y_min = 0.0
y_max = 0.0625
cell = 0.03125
[output]
times = [1.5]
)") + (contact ? "[contact]\n" : "") +
         kSteel + R"([[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["10 m/s", 0]
[bodies.shape]
type = "rectangle"
x_min = 0.5
x_max = 1.0
y_min = 0.0
y_max = 0.0625
[[bodies]]
material = "steel"
density = "7.85 g/cm3"
velocity = ["-10 m/s", 0]
[bodies.shape]
type = "rectangle"
x_min = 1.0
x_max = 1.5
y_min = 0.0
y_max = 0.0625
)";
}

/// Momentum of the left block (particles starting left of x = 1) after end_time.
double left_momentum(bool contact, double* gap = nullptr) {
  const auto scene = testing::scene_from_text(head_on(contact));
  Simulation sim(scene);
  seed_particles(sim);
  std::vector<char> left(sim.particles.size());
  for (std::size_t p = 0; p < left.size(); ++p) left[p] = static_cast<char>(sim.particles.x[p] < 1.0);
  // The contact time 2 L / c_L = 1 cm / 0.607 cm/us = 1.65 us; run to 3 us.
  testing::advance(sim, 1);
  while (sim.time < 3.0) testing::advance(sim, 1);
  double p = 0, right_edge = -1e9, left_edge = 1e9;
  const auto& ps = sim.particles;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    if (left[k]) p += ps.mass[k] * ps.u[k], right_edge = std::max(right_edge, ps.x[k] + ps.half_x[k]);
    else left_edge = std::min(left_edge, ps.x[k] - ps.half_x[k]);
  }
  if (gap) *gap = left_edge - right_edge;
  return p;
}

TEST(Contact, HeadOnBlocksReboundWithContactAndStickWithout) {
  // Incoming momentum of the left block: m v = 7.85 * 0.5 * 0.0625 * 0.001.
  const double incoming = 7.85 * 0.5 * 0.0625 * 0.001;
  double gap = 0;
  const double with = left_momentum(true, &gap);
  const double without = left_momentum(false);
  std::cout << "[ measured ] left block momentum / incoming: with contact " << with / incoming << " (gap " << gap
            << " cm), one shared field " << without / incoming << "\n";
  EXPECT_LT(with / incoming, -0.8);     // rebound (elastic theory: -1)
  EXPECT_GT(gap, 0.001);                // they separated
  EXPECT_GT(without / incoming, -0.5);  // stuck together: no clean rebound
}

TEST(Contact, RestartContinuesBitForBit) {
  const fs::path base = fs::temp_directory_path() / ("inchm_contact_restart_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto scene = testing::scene_from_text(head_on(true));
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);
  const auto mid = io::read_snapshot(base / "straight" / "fields" / "snapshot_00001.h5");
  EXPECT_LT(mid.attributes.numbers.at("ledger_contact_work"), 0.0);  // contact happened before the dump
  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  EXPECT_EQ(a.int_fields.at("velocity_field"), b.int_fields.at("velocity_field"));
  for (const auto& [name, values] : a.real_fields) EXPECT_EQ(values, b.real_fields.at(name)) << name;
  EXPECT_EQ(a.attributes.numbers.at("ledger_contact_heat"), b.attributes.numbers.at("ledger_contact_heat"));

  // A dump of the same bodies without contact: switching contact on is refused (the restart
  // policy names the contact's keys; the dump would also lack the velocity field).
  RunOptions plain = straight;
  plain.out_dir = (base / "plain").string();
  ASSERT_EQ(run_scene(testing::scene_from_text(head_on(false)), plain), 0);
  RunOptions bad = straight;
  bad.out_dir = (base / "bad").string();
  bad.restart_file = (base / "plain" / "fields" / "snapshot_00001.h5").string();
  try {
    run_scene(scene, bad);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.fields: (absent) -> "), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

/// The head-on blocks with the right one moved `gap` cm to the right and the given [contact] keys.
std::string head_on_gapped(double gap, const std::string& keys) {
  std::string text = head_on(true);
  const auto at = text.find("[contact]\n") + std::string("[contact]\n").size();
  text.insert(at, keys);
  auto move = [&](const std::string& from, double to) {
    const auto k = text.rfind(from);
    text.replace(k, from.size(), from.substr(0, from.find('=') + 2) + std::to_string(to));
  };
  move("x_max = 1.5", 1.5 + gap);
  move("x_min = 1.0", 1.0 + gap);
  return text;
}

/// First time the left block's momentum moves (relative 1e-12), or -1 if not before end.
double first_touch(const std::string& text, double end) {
  const auto scene = testing::scene_from_text(text);
  Simulation sim(scene);
  seed_particles(sim);
  std::vector<char> left(sim.particles.size());
  for (std::size_t p = 0; p < left.size(); ++p) left[p] = static_cast<char>(sim.particles.x[p] < 1.0);
  auto momentum = [&] {
    double p = 0;
    for (std::size_t k = 0; k < left.size(); ++k)
      if (left[k]) p += sim.particles.mass[k] * sim.particles.u[k];
    return p;
  };
  const double p0 = momentum();
  while (sim.time < end) {
    testing::advance(sim, 1);
    if (std::abs(momentum() / p0 - 1) > 1e-12) return sim.time;
  }
  return -1;
}

TEST(Contact, GapCheckKeepsApartBodiesFree) {
  // A gap of one cell (2 particle spacings): the blocks meet at gap / (2 v) = 0.03125 / 0.002
  // = 15.6 us. With the gap check nothing happens before that (stand-off 0.01 cell = 0.16 us);
  // without it the blocks share nodes and interact at once.
  const double gap = 0.03125, meet = gap / 0.002;
  const double with = first_touch(head_on_gapped(gap, ""), meet + 1.0);
  const double without = first_touch(head_on_gapped(gap, "gap_check = false\n"), meet + 1.0);
  std::cout << "[ measured ] gapped blocks first interact at " << with << " us with the gap check, " << without
            << " us without (they meet at " << meet << " us)\n";
  EXPECT_GT(with, meet - 0.01 * 0.03125 / 0.002 - 0.01);
  EXPECT_LT(with, meet + 0.02);
  EXPECT_GT(without, 0.0);
  EXPECT_LT(without, 1.0);
}

TEST(Contact, AxisymmetricFaceAcrossTheAxisHasAnAxialNormal) {
  // A torus's mass grows with its radius, so the gradient of the nodes' mass has a radial part
  // that has nothing to do with the interface: one cell off the axis it tilted the normal of
  // this flat face by 45 degrees, and the penetrator of the EFP case ran ahead along the axis.
  // The normal at the face's nodes below the outer corner must be along x. The head-on blocks
  // as two cylinders of radius 0.25 cm (8 cells) on the axis, meeting at x = 1.
  const auto scene = testing::scene_from_text(
      head_on(true), {"grid.geometry=\"axisymmetric\"", "boundaries.y_min=\"axis\"", "grid.y_max=0.5",
                      "bodies.0.shape.y_max=0.25", "bodies.1.shape.y_max=0.25"});
  Simulation sim(scene);
  seed_particles(sim);
  double worst = 0;
  int seen = 0;
  testing::advance(sim, 3, [&](const Simulation& s, const Stage& stage) {
    if (stage.name != "resolve_contact") return;
    const Grid& g = s.grid;
    for (int j = 0; j <= 5; ++j) {           // rows y = 0 ... 0.156, the corner at 0.25 is 3 rows away
      const std::size_t i = g.index(32, j);  // x = 1
      const double nx = g.contact_normal_x[i], ny = g.contact_normal_y[i];
      if (nx == 0.0 && ny == 0.0) continue;
      ++seen;
      worst = std::max(worst, std::abs(ny) / std::hypot(nx, ny));
    }
  });
  std::cout << "[ measured ] face nodes with a normal: " << seen << ", largest |n_y| " << worst << "\n";
  EXPECT_GE(seen, 12);
  EXPECT_LT(worst, 0.02);
}

TEST(Contact, GapToleranceOutOfRangeIsAnInputError) {
  EXPECT_THROW(testing::scene_from_text(head_on_gapped(0.0, "gap_tolerance = -0.1\n")), InputError);
  EXPECT_THROW(testing::scene_from_text(head_on_gapped(0.0, "gap_tolerance = 2\n")), InputError);
  EXPECT_NO_THROW(testing::scene_from_text(head_on_gapped(0.0, "gap_tolerance = 0\n")));
}

TEST(Contact, NeedsTwoBodiesUnlessFragmentsGetTheFields) {
  std::string one = head_on(true);
  one = one.substr(0, one.rfind("[[bodies]]"));
  try {
    testing::scene_from_text(one);
    ADD_FAILURE() << "one body with [contact] loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fragments"), std::string::npos) << e.what();
  }
  // With fields = "fragments" one body is enough: its pieces get the fields as it breaks.
  const auto scene = testing::scene_from_text(one, {"contact.fields=\"fragments\""});
  Simulation sim(scene);
  seed_particles(sim);
  EXPECT_GE(sim.grid.fields(), 2);
  testing::advance(sim, 5);
  for (const auto f : sim.particles.field) EXPECT_EQ(f, 0);
}

}  // namespace
}  // namespace inchm
