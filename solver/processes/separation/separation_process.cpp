// Loss of continuity (M8): fragments found from the particles, coloured onto the contact's
// velocity fields (processes/separation/separation_process.hpp).
#include "processes/separation/separation_process.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>

#include "core/communicator.hpp"
#include "core/fail_together.hpp"
#include "fracture/fragments.hpp"
#include "fracture/fragments_across_ranks.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace inchm {
namespace {

using W = Placement::Where;

/// The pairs of fragments (a < b, sorted, unique) whose particles reach a common node, or
/// would after moving `margin` cells: a particle at x with half-width l reaches the nodes
/// within h + l of it (the GIMP stencil), widened by margin h. Two passes over a node mark:
/// the first fragment at each node, then (node, fragment) entries only where a second one
/// arrives, so the sort sees the interfaces, not the bulk.
/// neighbouring_fragments' working arrays, kept between searches (no allocation inside a step
/// once they have grown); `pairs` is its result.
struct NeighbourScratch {
  std::vector<std::int32_t> first;
  std::vector<std::uint8_t> shared;
  std::vector<std::pair<long, std::int32_t>> at_node;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
};

/// The particles' centres and domain half-widths (of one store, or of a rank's local set).
struct ParticleBoxes {
  std::span<const double> x, y, half_x, half_y;
};

const std::vector<std::pair<std::int32_t, std::int32_t>>& neighbouring_fragments(const ParticleBoxes& ps, const Grid& g,
                                                                                 std::span<const std::int32_t> label,
                                                                                 double margin,
                                                                                 NeighbourScratch& work) {
  const long nx = g.cells_x() + 1 + 2 * Grid::kGhost, ny = g.cells_y() + 1 + 2 * Grid::kGhost;
  const double h = g.h();
  struct Span {
    long i0, i1, j0, j1;
  };
  auto reach = [&](std::size_t p) {
    const double rx = h * (1.0 + margin) + ps.half_x[p], ry = h * (1.0 + margin) + ps.half_y[p];
    return Span{std::max(0L, static_cast<long>(std::ceil((ps.x[p] - rx - g.x_min()) / h)) + Grid::kGhost),
                std::min(nx - 1, static_cast<long>(std::floor((ps.x[p] + rx - g.x_min()) / h)) + Grid::kGhost),
                std::max(0L, static_cast<long>(std::ceil((ps.y[p] - ry - g.y_min()) / h)) + Grid::kGhost),
                std::min(ny - 1, static_cast<long>(std::floor((ps.y[p] + ry - g.y_min()) / h)) + Grid::kGhost)};
  };
  // The nodes the particles reach: their box of the grid's nodes, not the whole grid (a rank's
  // particles reach its part of it).
  Span box{nx, -1, ny, -1};
  for (std::size_t p = 0; p < label.size(); ++p) {
    if (label[p] < 0) continue;
    const Span r = reach(p);
    box = {std::min(box.i0, r.i0), std::max(box.i1, r.i1), std::min(box.j0, r.j0), std::max(box.j1, r.j1)};
  }
  auto& pairs = work.pairs;
  pairs.clear();
  if (box.i1 < box.i0 || box.j1 < box.j0) return pairs;
  const long width = box.i1 - box.i0 + 1;
  auto for_nodes = [&](std::size_t p, auto&& visit) {
    const Span r = reach(p);
    for (long j = r.j0; j <= r.j1; ++j)
      for (long i = r.i0; i <= r.i1; ++i) visit((j - box.j0) * width + (i - box.i0));
  };
  std::vector<std::int32_t>& first = work.first;
  first.assign(static_cast<std::size_t>(width * (box.j1 - box.j0 + 1)), -1);
  std::vector<std::uint8_t>& shared = work.shared;
  shared.assign(first.size(), 0);
  for (std::size_t p = 0; p < label.size(); ++p) {
    const std::int32_t f = label[p];
    if (f < 0) continue;
    for_nodes(p, [&](long n) {
      if (first[n] < 0) first[n] = f;
      else if (first[n] != f) shared[n] = 1;
    });
  }
  // (node, fragment) at the shared nodes; `first` now remembers the last fragment entered at
  // each node, so a fragment's particles enter a node once per run of them, not once each
  // (the sort below was 5.6 % of an EFP step at 0.1 cm).
  auto& at_node = work.at_node;
  at_node.clear();
  at_node.reserve(label.size() / 8 + 64);  // room from the start, as the fragment search's lists
  std::fill(first.begin(), first.end(), -1);
  for (std::size_t p = 0; p < label.size(); ++p) {
    const std::int32_t f = label[p];
    if (f < 0) continue;
    for_nodes(p, [&](long n) {
      if (shared[n] && first[n] != f) {
        at_node.emplace_back(n, f);
        first[n] = f;
      }
    });
  }
  std::sort(at_node.begin(), at_node.end());
  at_node.erase(std::unique(at_node.begin(), at_node.end()), at_node.end());
  pairs.reserve(label.size() / 8 + 64);
  for (std::size_t a = 0; a < at_node.size();) {
    std::size_t b = a;
    while (b < at_node.size() && at_node[b].first == at_node[a].first) ++b;
    for (std::size_t k = a; k < b; ++k)
      for (std::size_t l = k + 1; l < b; ++l) pairs.emplace_back(at_node[k].second, at_node[l].second);
    a = b;
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

class SeparationProcess final : public Process {
 public:
  explicit SeparationProcess(Simulation& sim) : body_(sim.particles.add_process_field("body")) {
    const auto& scene = sim.scene();
    const auto& block = *scene.contact;
    const int bodies = static_cast<int>(scene.bodies.size());
    fields_ = std::max(bodies, static_cast<int>(block.integer("max_fields")));
    if (fields_ > Grid::kMaxFields)
      block.fail("max_fields", "the scene has " + std::to_string(bodies) + " bodies; at most " +
                                   std::to_string(Grid::kMaxFields) + " fields");
    interval_ = block.integer("fragment_interval");
    options_.linking_factor = block.real("linking_factor");
    // A failed zone several particles wide splits between its two sides (fragments.hpp);
    // with direct reach only its inside was one dust piece on one field, averaging the two
    // sides' failed particles (pulled bar at 0.02 cm: the inner ones of the right half at
    // -0.19 v while its intact ones flew at 0.99 v).
    options_.failed_links = kSeparationFailedLinks;
    sim.grid.set_fields(fields_);
  }

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    std::vector<std::string> reads{"particles.position", "particles.domain", "particles.mass", "particles.velocity",
                                   "particles.body"};
    if (has_damage(sim)) reads.push_back("particles.damage");
    return {{{"assign_fragment_fields",
              "loss of continuity: the bodies' connected pieces found again as particles fail, each on a velocity "
              "field no neighbouring piece shares",
              [this](Simulation& s) { maybe_assign(s); },
              {reads, {"particles.velocity_field"}, {}}},
             {W::After, {"remove_outflow", "fracture_test", "strength_state", "equation_of_state"}}}};
  }

  std::vector<std::string> carried() const override { return {"particles.body"}; }

  void seeded(Simulation& sim, const std::vector<std::int32_t>& body_of) const override {
    body_.assign(body_of.begin(), body_of.end());
    assign(sim);
  }

  void write_fields(const Simulation& sim, SnapshotFields& out) const override {
    out.reals.push_back({"body", body_.data(), sim.particles.size(), 1, "1"});
  }

  void read_fields(Simulation& sim, const DumpReader& dump) const override {
    // Checked on every rank before the search below, a collective in a distributed run.
    inputs_fail_together(sim.comm(), [&] {
      if (dump.has("body")) {
        body_ = dump.reals("body", 1);
        // Each value is a body's index (a velocity field at the start): assign() casts it to an
        // integer and indexes with it.
        for (std::size_t p = 0; p < body_.size(); ++p)
          if (!(body_[p] >= 0 && body_[p] < sim.grid.fields() && body_[p] == std::floor(body_[p])))
            dump.fail("dataset 'body' has " + std::to_string(body_[p]) + " at particle " + std::to_string(dump.row(p)) +
                      "; expected a body index 0.." + std::to_string(sim.grid.fields() - 1));
      } else {
        if (dump.restart()) dump.fail("restart dump has no dataset 'body' ([contact] fields = \"fragments\")");
        // An initial state: the velocity field it gives is the body.
        body_.assign(sim.particles.field.begin(), sim.particles.field.end());
      }
    });
    assign(sim);
  }

 private:
  static bool has_damage(const Simulation& sim) { return sim.particles.process_fields.count("damage") != 0; }

  void maybe_assign(Simulation& sim) {
    ++since_;
    const double failures = sim.ledger_total("fracture_failures");  // every rank decides alike
    const bool failed_since = failures != failures_at_search_;
    if ((failed_since && since_ >= interval_) || since_ >= 20 * interval_) assign(sim);
  }

  /// Find the fragments and give each a field.
  void assign(Simulation& sim) const {
    since_ = 0;
    failures_at_search_ = sim.ledger_total("fracture_failures");
    colour_pieces(sim);
  }

  /// The fragments of the particles, each given a field in sim.particles.field.
  void colour_pieces(Simulation& sim) const {
    ParticleStore& ps = sim.particles;
    group_.resize(ps.size());
    for (std::size_t p = 0; p < ps.size(); ++p) group_[p] = static_cast<std::int32_t>(body_[p]);
    const auto it = ps.process_fields.find("damage");
    if (it == ps.process_fields.end()) failed_.clear();
    else failed_from_damage(it->second, failed_);
    const Communicator& comm = sim.comm();
    // The particles whose shared nodes are looked at, and their fragments: this store's, or a
    // rank's own and halo particles (fracture/fragments_across_ranks.hpp). The halo reaches as
    // far as the nodes two pieces may share (margin 1 below).
    ParticleBoxes boxes{ps.x, ps.y, ps.half_x, ps.half_y};
    std::span<const std::int32_t> boxes_label;
    if (!comm.distributed()) {
      find_fragments(fragment_input(ps, group_, failed_), options_, search_, found_);
      boxes_label = found_.label;
    } else {
      const RankFragmentInput in{fragment_input(ps, group_, failed_), ps.id, 2.0 * sim.grid.h()};
      find_fragments_across_ranks(comm, in, options_, across_work_, across_);
      const LocalParticles& local = across_.local;
      boxes = {local.x, local.y, local.half_x, local.half_y};
      boxes_label = local.label;
    }
    const Fragments& found = comm.distributed() ? across_.found : found_;
    // Colouring units: every piece with intact particles is one; a body's dust (failed
    // particles out of reach of any intact one) is one more, its debris: debris carries no
    // tension, so sharing a field among it only averages the velocities of debris particles
    // that overlap, like a granular flow; giving every dust cluster a field of its own needed
    // more than 8 colours at the nodes of the EFP channel (measured: ~9 pieces per search left
    // to share on the 0.1 cm grid).
    // Per-unit arrays: room for n / 64 pieces from the start (no doubling from nothing).
    const std::size_t room = ps.size() / 64 + 64;
    for (auto* v : {&unit_of_, &debris_of_body_, &degree_, &colour_, &fill_}) v->reserve(room);
    unit_mass_.reserve(room);
    adjacent_.reserve(ps.size() / 4 + 64);
    auto& unit_of = unit_of_;
    unit_of.resize(found.fragments.size());
    auto& unit_mass = unit_mass_;
    unit_mass.clear();
    auto& debris_of_body = debris_of_body_;
    debris_of_body.clear();
    for (std::size_t f = 0; f < found.fragments.size(); ++f) {
      const auto& frag = found.fragments[f];
      if (frag.dust) {
        const auto b = static_cast<std::size_t>(frag.group);
        if (debris_of_body.size() <= b) debris_of_body.resize(b + 1, -1);
        if (debris_of_body[b] < 0)
          debris_of_body[b] = static_cast<std::int32_t>(unit_mass.size()), unit_mass.push_back(0.0);
        unit_of[f] = debris_of_body[b];
      } else {
        unit_of[f] = static_cast<std::int32_t>(unit_mass.size());
        unit_mass.push_back(0.0);
      }
      unit_mass[unit_of[f]] += frag.mass;
    }
    const auto k = static_cast<std::int32_t>(unit_mass.size());
    auto unit = [&](std::int32_t label) { return label < 0 ? -1 : unit_of[label]; };
    auto& unit_label = unit_label_;
    unit_label.resize(boxes_label.size());
    for (std::size_t p = 0; p < unit_label.size(); ++p) unit_label[p] = unit(boxes_label[p]);
    // Pieces that share a node now, or would once they have moved a cell (the particles move
    // less than a cell a step, and a piece keeps its field until the next search).
    const auto& pairs =
        shared_across_ranks(comm, neighbouring_fragments(boxes, sim.grid, unit_label, 1.0, neighbours_));
    // Adjacency lists (CSR) and a greedy colouring in label order.
    auto& degree = degree_;
    degree.assign(static_cast<std::size_t>(k) + 1, 0);
    for (const auto& [a, b] : pairs) ++degree[a + 1], ++degree[b + 1];
    for (std::int32_t f = 0; f < k; ++f) degree[f + 1] += degree[f];
    auto& adjacent = adjacent_;
    adjacent.resize(static_cast<std::size_t>(degree[k]));
    auto& fill = fill_;
    fill.assign(degree.begin(), degree.end() - 1);
    for (const auto& [a, b] : pairs) adjacent[fill[a]++] = b, adjacent[fill[b]++] = a;
    colour_.assign(k, -1);
    double shared = 0.0;
    for (std::int32_t f = 0; f < k; ++f) {
      std::uint64_t taken = 0;
      std::int32_t heaviest = -1;
      for (std::int32_t e = degree[f]; e < degree[f + 1]; ++e) {
        const std::int32_t n = adjacent[e];
        if (colour_[n] < 0) continue;
        taken |= std::uint64_t{1} << colour_[n];
        if (heaviest < 0 || unit_mass[n] > unit_mass[heaviest]) heaviest = n;
      }
      int c = 0;
      while (c < fields_ && ((taken >> c) & 1u)) ++c;
      if (c == fields_) {
        c = colour_[heaviest];
        shared += 1.0;
      }
      colour_[f] = c;
    }
    for (std::size_t p = 0; p < ps.size(); ++p) {
      const std::int32_t u = unit(found.label[p]);
      ps.field[p] = u < 0 ? 0 : colour_[u];
    }
    if (!sim.books_node_terms()) return;  // every rank found the same
    sim.ledger["separation_fragments"] = static_cast<double>(found.fragments.size());
    sim.ledger["separation_shared"] += shared;
    sim.ledger["separation_searches"] += 1.0;
  }

  /// The pairs every rank found, on every rank (sorted, unique); on one rank `pairs` itself.
  const std::vector<std::pair<std::int32_t, std::int32_t>>& shared_across_ranks(
      const Communicator& comm, const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs) const {
    if (!comm.distributed()) return pairs;
    flat_.clear();
    for (const auto& [a, b] : pairs) flat_.insert(flat_.end(), {a, b});
    const std::vector<std::int32_t> all = comm.all_gather(std::span<const std::int32_t>(flat_));
    all_pairs_.clear();
    for (std::size_t k = 0; k + 1 < all.size(); k += 2) all_pairs_.emplace_back(all[k], all[k + 1]);
    std::sort(all_pairs_.begin(), all_pairs_.end());
    all_pairs_.erase(std::unique(all_pairs_.begin(), all_pairs_.end()), all_pairs_.end());
    return all_pairs_;
  }

  std::vector<double>& body_;
  int fields_ = 1;
  long interval_ = 1;
  FragmentOptions options_;
  mutable long since_ = 0;
  mutable double failures_at_search_ = 0.0;
  mutable std::vector<std::int32_t> group_, colour_;
  // The search's working arrays, kept so that a search inside the step allocates nothing once
  // they have grown (tests/sim/test_no_allocation.cpp).
  mutable std::vector<std::uint8_t> failed_;
  mutable FragmentWorkspace search_;
  mutable Fragments found_;
  mutable NeighbourScratch neighbours_;
  mutable std::vector<std::int32_t> unit_of_, debris_of_body_, unit_label_, degree_, adjacent_, fill_;
  mutable std::vector<double> unit_mass_;
  // A distributed run's search across the ranks and its result, and the gathered node pairs.
  mutable RankFragmentWorkspace across_work_;
  mutable FragmentsAcrossRanks across_;
  mutable std::vector<std::int32_t> flat_;
  mutable std::vector<std::pair<std::int32_t, std::int32_t>> all_pairs_;
};

}  // namespace

ProcessSpec separation_process() {
  return {
      "separation",
      "[contact] fields = \"fragments\": one velocity field per fragment; opened cracks part freely (M8)",
      {{"separation_fragments", "1", "fragments (connected pieces of the bodies) at the last search", Budget::None, 0,
        false, "separation"},
       {"separation_shared", "1", "pieces that found every field taken by a neighbour and joined the heaviest one's",
        Budget::None, 0, true, "separation"},
       {"separation_searches", "1", "fragment searches", Budget::None, 0, true, "separation"}},
      [](const scene::Scene& s) { return s.contact.has_value() && s.contact->text("fields") == "fragments"; },
      [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<SeparationProcess>(sim); }};
}

}  // namespace inchm
