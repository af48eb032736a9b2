// The process interface (processes/process.hpp), proved with a process that exists only here: a
// particle field, a stage placed by anchor and checked by contract, a ledger term, its snapshot
// dataset, and a restart that continues bit for bit, all without touching the core or the driver.
// Also: every registered ledger term survives a dump and a restart bit for bit.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/snapshot.hpp"
#include "sim/driver.hpp"
#include "sim/output_folder.hpp"
#include "sim/restore.hpp"
#include "sim/simulation.hpp"
#include "support/scene_fixture.hpp"

namespace inchm {
namespace {

namespace fs = std::filesystem;

/// A passive tracer: each particle accumulates dt |v|^2 (a made-up quantity whose value
/// depends on every step), booked as a ledger total.
class Tracer final : public Process {
 public:
  explicit Tracer(Simulation& sim) : tracer_(sim.particles.add_process_field("tracer")) {}

  std::vector<PlacedStage> stages(const Simulation&) override {
    return {{{"advance_tracer",
              "tracer += dt |v|^2 (test-only process)",
              [this](Simulation& s) { advance(s); },
              {{"particles.velocity", "particles.tracer"}, {"particles.tracer"}, {}}},
             {Placement::Where::After, {"update_particles"}}}};
  }
  std::vector<std::string> carried() const override { return {"particles.tracer"}; }
  void seeded(Simulation& sim, const std::vector<std::int32_t>&) const override { tracer_ = sim.particles.x; }
  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    out.reals.push_back({"tracer", tracer_.data(), sim.particles.size(), 1, "cm^2/us"});
  }
  void read_fields(Simulation&, const DumpReader& dump) const override {
    if (dump.has("tracer")) tracer_ = dump.reals("tracer", 1);
    else if (dump.restart()) dump.fail("restart dump has no dataset 'tracer'");
  }

 private:
  void advance(Simulation& sim) {
    const auto& ps = sim.particles;
    double total = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      const double d = sim.dt * (ps.u[p] * ps.u[p] + ps.w[p] * ps.w[p]);
      tracer_[p] += d;
      total += ps.mass[p] * d;
    }
    sim.ledger["tracer_total"] += total;
  }
  std::vector<double>& tracer_;  ///< lives in the particle store (resized and compacted with it)
};

ProcessRegistry with_tracer() {
  ProcessRegistry r = process_registry();
  r.push_back({"tracer",
               "test-only",
               {{"tracer_total", "g cm^2/us", "sum of m dt |v|^2", Budget::None, 0, false, "tracer"}},
               [](const scene::Scene&) { return true; },
               [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<Tracer>(sim); }});
  return r;
}

std::string short_box() {
  std::string text = testing::colliding_box_scene("planar");
  text.replace(text.find("end_time = 10.0"), 15, "end_time = 0.2");
  return text + "[output]\ntimes = [0.1]\n";
}

TEST(ProcessInterface, ATestOnlyProcessAddsAFieldAStageAndALedgerTerm) {
  const auto registry = with_tracer();
  const auto scene = testing::scene_from_text(
      short_box(), {"run.instability_check=false", "run.volume_check=false", "numerics.state_smoothing=0",
                    "numerics.noise_smoothing=0", "numerics.split_volume=0"});
  Simulation sim(scene, registry);
  ASSERT_EQ(sim.process_names, std::vector<std::string>{"tracer"});
  const auto at =
      std::find_if(sim.plan.begin(), sim.plan.end(), [](const Stage& s) { return s.name == "advance_tracer"; });
  ASSERT_NE(at, sim.plan.end());
  EXPECT_EQ((at - 1)->name, "update_particles");
  EXPECT_EQ(at->owner, "tracer");
  EXPECT_TRUE(sim.ledger.has("tracer_total"));
  seed_particles(sim);
  ASSERT_EQ(sim.particles.process_fields.at("tracer").size(), sim.particles.size());
  EXPECT_EQ(sim.particles.process_fields.at("tracer"), sim.particles.x);
  testing::advance(sim, 20);
  EXPECT_GT(sim.ledger["tracer_total"], 0.0);
  // The same scene with the solver's own registry has no trace of it.
  Simulation plain(scene);
  EXPECT_TRUE(plain.processes.empty());
  EXPECT_TRUE(plain.particles.process_fields.empty());
}

TEST(ProcessInterface, ATestOnlyProcessRestartsBitForBit) {
  const fs::path base = fs::temp_directory_path() / ("inchm_tracer_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto registry = with_tracer();
  const auto scene = testing::scene_from_text(short_box());
  RunOptions straight;
  straight.out_dir = (base / "straight").string();
  straight.quiet = true;
  straight.processes = &registry;
  ASSERT_EQ(run_scene(scene, straight), 0);
  RunOptions resumed = straight;
  resumed.out_dir = (base / "resumed").string();
  resumed.restart_file = (base / "straight" / "fields" / "snapshot_00001.h5").string();
  ASSERT_EQ(run_scene(scene, resumed), 0);

  const auto a = io::read_snapshot(base / "straight" / "fields" / "snapshot_00002.h5");
  const auto b = io::read_snapshot(base / "resumed" / "fields" / "snapshot_00001.h5");
  ASSERT_TRUE(a.real_fields.count("tracer"));
  for (const auto& [name, values] : a.real_fields) EXPECT_EQ(values, b.real_fields.at(name)) << name;
  EXPECT_GT(a.attributes.numbers.at("ledger_tracer_total"), 0.0);
  for (const auto& [key, value] : a.attributes.numbers) EXPECT_EQ(value, b.attributes.numbers.at(key)) << key;

  // A restart dump without the process's dataset is refused, naming it.
  RunOptions plain = straight;
  plain.processes = nullptr;
  plain.out_dir = (base / "plain").string();
  ASSERT_EQ(run_scene(scene, plain), 0);
  resumed.restart_file = (base / "plain" / "fields" / "snapshot_00001.h5").string();
  try {
    run_scene(scene, resumed);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracer"), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

// Every ledger term the solver registers, each given its own value, goes out in a snapshot and
// comes back bit for bit (a term missing from either side fails here: the lists of old drifted,
// and boundary_impulse_magnitude was reset to zero by every restart).
TEST(Ledger, EveryRegisteredTermSurvivesARestartBitForBit) {
  const fs::path dir = fs::temp_directory_path() / ("inchm_ledger_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // A scene with contact and a body force, so that every process's terms are required back.
  std::string text = testing::colliding_box_scene("planar");
  text += "[contact]\n[body_force]\ntype = \"gravity\"\nacceleration = [0.0, -0.01]\n";
  const auto scene = testing::scene_from_text(text);
  Simulation sim(scene);
  seed_particles(sim);
  auto& values = sim.ledger.values();
  ASSERT_GE(values.size(), 20u);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = 0.1 + 1.0 / 3.0 * static_cast<double>(k + 1);
  for (std::size_t k = 0; k < values.size(); ++k)
    if (sim.ledger.terms()[k].count) values[k] = static_cast<double>(7 * (k + 1));
  const Baseline base = baseline_of(sim);
  {
    OutputFolder out(dir, sim);
    out.snapshot("dump", base);
  }
  Simulation back(scene);
  Baseline base_back;
  restore(back, (dir / "fields" / "dump.h5").string(), base_back, true);
  ASSERT_EQ(back.ledger.terms().size(), sim.ledger.terms().size());
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_EQ(back.ledger.values()[k], values[k]) << sim.ledger.terms()[k].name;
  EXPECT_EQ(base_back.energy, base.energy);
  EXPECT_EQ(base_back.momentum_scale, base.momentum_scale);
  fs::remove_all(dir);
}

TEST(Ledger, TermsAreDeclaredOnceWithABudgetAndASign) {
  const auto scene = testing::scene_from_text(testing::colliding_box_scene("planar"));
  Simulation sim(scene);
  for (const auto& t : sim.ledger.terms()) {
    EXPECT_FALSE(t.unit.empty()) << t.name;
    EXPECT_FALSE(t.doc.empty()) << t.name;
    if (t.budget != Budget::None) EXPECT_TRUE(t.sign == 1 || t.sign == -1) << t.name;
  }
  LedgerTerm twice;
  twice.name = "boundary_work";
  EXPECT_THROW(sim.ledger.add(twice), std::logic_error);
  EXPECT_THROW(sim.ledger["no_such_term"], std::logic_error);
}

}  // namespace
}  // namespace inchm
