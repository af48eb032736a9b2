#include "sim/gather.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "sim/simulation.hpp"

namespace inchm {
namespace {

/// A store with the fields of `like` and n particles.
void shape_like(const ParticleStore& like, ParticleStore& out, std::size_t n) {
  out.has_labels = like.has_labels;
  out.has_fields = like.has_fields;
  out.has_strength = like.has_strength;
  for (const auto& [name, f] : like.process_fields) out.process_fields[name];
  out.resize(n);
}

/// The real fields a gather carries, in a fixed order (the same for every store of the run).
std::vector<std::vector<double>*> carried_fields(ParticleStore& ps, Gathered which) {
  std::vector<std::vector<double>*> fields;
  if (which == Gathered::All) {
    ps.for_each_real_field([&](std::vector<double>& f) { fields.push_back(&f); });
    return fields;
  }
  fields = {&ps.x, &ps.y, &ps.u, &ps.w, &ps.mass, &ps.half_x, &ps.half_y};
  if (ps.has_strength) fields.push_back(&ps.plastic_strain);
  for (const char* name : {"body", "damage"})
    if (auto it = ps.process_fields.find(name); it != ps.process_fields.end()) fields.push_back(&it->second);
  return fields;
}

}  // namespace

void swap_contents(ParticleStore& a, ParticleStore& b) {
  std::vector<std::vector<double>*> fa, fb;
  a.for_each_real_field([&](std::vector<double>& f) { fa.push_back(&f); });
  b.for_each_real_field([&](std::vector<double>& f) { fb.push_back(&f); });
  for (std::size_t k = 0; k < fa.size() && k < fb.size(); ++k) fa[k]->swap(*fb[k]);
  a.material.swap(b.material);
  a.id.swap(b.id);
  a.field.swap(b.field);
}

namespace {

/// Particle p's integers packed: id, material (and velocity field).
void pack_ints(const ParticleStore& ps, std::size_t p, std::vector<std::int32_t>& ints) {
  ints.push_back(ps.id[p]);
  ints.push_back(ps.material[p]);
  if (ps.has_fields) ints.push_back(ps.field[p]);
}

/// Particle p packed: its carried real fields, then its integers.
void pack_particle(const ParticleStore& ps, const std::vector<std::vector<double>*>& sent, std::size_t p,
                   std::vector<double>& reals, std::vector<std::int32_t>& ints) {
  for (const auto* f : sent) reals.push_back((*f)[p]);
  pack_ints(ps, p, ints);
}

/// The received particles' ids (scratch.all_ints, `int_fields` a particle) ordered: scratch.order
/// lists their places in id order, scratch.slot_of_id[id - scratch.lowest_id] is each id's
/// place in that order. Returns their count.
std::size_t order_by_id(GatherScratch& scratch, std::size_t int_fields) {
  const auto& all_ints = scratch.all_ints;
  const std::size_t total = all_ints.size() / int_fields;
  // Ids are unique and dense (seeding numbers them 0.., splitting continues after the largest):
  // a table by id orders them in O(N + id range), no comparison sort.
  std::int32_t lowest = total > 0 ? all_ints[0] : 0, largest = -1;
  for (std::size_t q = 0; q < total; ++q) {
    lowest = std::min(lowest, all_ints[q * int_fields]);
    largest = std::max(largest, all_ints[q * int_fields]);
  }
  scratch.lowest_id = lowest;
  auto& slot_of_id = scratch.slot_of_id;
  slot_of_id.assign(total > 0 ? static_cast<std::size_t>(largest - lowest) + 1 : 0, -1);
  for (std::size_t q = 0; q < total; ++q)
    slot_of_id[static_cast<std::size_t>(all_ints[q * int_fields] - lowest)] = static_cast<std::int64_t>(q);
  auto& order = scratch.order;
  order.clear();
  for (auto& q : slot_of_id) {
    if (q < 0) continue;
    order.push_back(static_cast<std::size_t>(q));
    q = static_cast<std::int64_t>(order.size() - 1);  // from here on: the id's place in the store
  }
  if (order.size() != total) throw std::logic_error("gather_particles: particle ids are not unique");
  return total;
}

/// scratch.store sized for `total` particles ordered by id, with their ids, materials and fields.
void store_ints(const ParticleStore& ps, GatherScratch& scratch, Gathered which, std::size_t total,
                std::size_t int_fields) {
  ParticleStore& out = scratch.store;
  const bool resized = out.size() != total;
  shape_like(ps, out, total);
  // The fields not carried are NaN (set when the store is sized; nothing writes them after).
  if (which != Gathered::All && resized)
    out.for_each_real_field([&](std::vector<double>& f) { std::fill(f.begin(), f.end(), std::nan("")); });
  const auto& all_ints = scratch.all_ints;
  for (std::size_t q = 0; q < total; ++q) {
    const std::size_t from = scratch.order[q];
    out.id[q] = all_ints[from * int_fields];
    out.material[q] = all_ints[from * int_fields + 1];
    if (ps.has_fields) out.field[q] = all_ints[from * int_fields + 2];
  }
}

/// scratch.store from the packed particles in scratch.all_reals / all_ints, ordered by id.
void unpack_by_id(const ParticleStore& ps, GatherScratch& scratch, Gathered which, std::size_t real_fields,
                  std::size_t int_fields) {
  const std::size_t total = order_by_id(scratch, int_fields);
  store_ints(ps, scratch, which, total, int_fields);
  const auto received = carried_fields(scratch.store, which);
  const auto& all_reals = scratch.all_reals;
  for (std::size_t q = 0; q < total; ++q) {
    const std::size_t from = scratch.order[q];
    for (std::size_t k = 0; k < real_fields; ++k) (*received[k])[q] = all_reals[from * real_fields + k];
  }
}

}  // namespace

void gather_particles(const Simulation& sim, GatherScratch& scratch, bool everywhere, std::vector<std::size_t>* where,
                      Gathered which) {
  const Communicator& comm = sim.comm();
  auto& ps = const_cast<ParticleStore&>(sim.particles);  // read only: for_each_real_field is not const
  const std::size_t n = ps.size();
  const auto sent = carried_fields(ps, which);
  const std::size_t real_fields = sent.size();
  const std::size_t int_fields = ps.has_fields ? 3 : 2;
  auto& reals = scratch.reals;
  auto& ints = scratch.ints;
  reals.clear();
  ints.clear();
  for (std::size_t p = 0; p < n; ++p) pack_particle(ps, sent, p, reals, ints);
  if (everywhere) {
    comm.all_gather(std::span<const double>(reals), scratch.all_reals);
    comm.all_gather(std::span<const std::int32_t>(ints), scratch.all_ints, &scratch.counts);
  } else {
    comm.gather_to_root(std::span<const double>(reals), scratch.all_reals);
    comm.gather_to_root(std::span<const std::int32_t>(ints), scratch.all_ints);
  }
  unpack_by_id(ps, scratch, which, real_fields, int_fields);
  if (where && everywhere) {
    where->resize(n);
    for (std::size_t p = 0; p < n; ++p)
      (*where)[p] =
          static_cast<std::size_t>(scratch.slot_of_id[static_cast<std::size_t>(ps.id[p] - scratch.lowest_id)]);
  }
}

IdRange gather_id_range(const Simulation& sim, GatherScratch& scratch) {
  const Communicator& comm = sim.comm();
  auto& ps = const_cast<ParticleStore&>(sim.particles);  // read only, as above
  const auto sent = carried_fields(ps, Gathered::All);
  const std::size_t int_fields = ps.has_fields ? 3 : 2;
  long largest = -1;
  for (const auto id : ps.id) largest = std::max(largest, static_cast<long>(id));
  largest = comm.max(largest);
  // Rank r takes the ids in [r (largest + 1) / R, (r + 1) (largest + 1) / R).
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::uint32_t> to(ps.size());
  std::vector<std::size_t> count(ranks, 0);
  for (std::size_t p = 0; p < ps.size(); ++p) {
    to[p] = static_cast<std::uint32_t>(static_cast<std::int64_t>(ps.id[p]) * static_cast<std::int64_t>(ranks) /
                                       (largest + 1));
    ++count[to[p]];
  }
  {
    std::vector<std::vector<std::int32_t>> ints(ranks);
    for (std::size_t r = 0; r < ranks; ++r) ints[r].reserve(count[r] * int_fields);
    for (std::size_t p = 0; p < ps.size(); ++p) pack_ints(ps, p, ints[to[p]]);
    scratch.all_ints = comm.exchange(ints);
  }
  const std::size_t total = order_by_id(scratch, int_fields);
  store_ints(ps, scratch, Gathered::All, total, int_fields);
  // One field at a time (snapshots are rare; the memory is not): the peak is this rank's
  // particles, its piece of the id order, and one field in flight.
  const auto received = carried_fields(scratch.store, Gathered::All);
  for (std::size_t k = 0; k < sent.size(); ++k) {
    std::vector<std::vector<double>> values(ranks);
    for (std::size_t r = 0; r < ranks; ++r) values[r].reserve(count[r]);
    for (std::size_t p = 0; p < ps.size(); ++p) values[to[p]].push_back((*sent[k])[p]);
    const std::vector<double> got = comm.exchange(values);
    for (std::size_t q = 0; q < total; ++q) (*received[k])[q] = got[scratch.order[q]];
  }
  std::vector<std::int32_t>().swap(scratch.all_ints);
  const double mine = static_cast<double>(total);
  const std::vector<double> counts = comm.all_gather(std::span<const double>(&mine, 1));
  IdRange range;
  for (int r = 0; r < comm.size(); ++r) {
    if (r < comm.rank()) range.first_row += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
    range.total_rows += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
  }
  return range;
}

IdRangeParticles::IdRangeParticles(Simulation& sim, GatherScratch& scratch) : sim_(sim), own_(scratch.store) {
  if (!sim.comm().distributed()) {
    range_ = {0, sim.particles.size()};
    return;
  }
  range_ = gather_id_range(sim, scratch);
  swap_contents(sim.particles, own_);
  sim.index_materials();
  swapped_ = true;
}

IdRangeParticles::~IdRangeParticles() {
  if (!swapped_) return;
  swap_contents(sim_.particles, own_);
  sim_.index_materials();
  own_ = ParticleStore();  // the piece is written: its memory goes back until the next snapshot
}

WholeParticles::WholeParticles(Simulation& sim, GatherScratch& scratch, bool everywhere, Gathered which)
    : sim_(sim), own_(scratch.store) {
  if (!sim.comm().distributed()) return;
  gather_particles(sim, scratch, everywhere, nullptr, which);
  here_ = everywhere || sim.comm().is_root();
  if (!here_) return;
  swap_contents(sim.particles, own_);  // own_ now holds this rank's particles
  sim.index_materials();
  sim.holds_every_particle = true;
  swapped_ = true;
}

WholeParticles::~WholeParticles() {
  if (!swapped_) return;
  swap_contents(sim_.particles, own_);
  sim_.index_materials();
  sim_.holds_every_particle = false;
}

}  // namespace inchm
