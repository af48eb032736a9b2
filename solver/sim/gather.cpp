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

void gather_particles(const Simulation& sim, GatherScratch& scratch, bool everywhere, std::vector<std::size_t>* where,
                      Gathered which) {
  const Communicator& comm = sim.comm();
  auto& ps = const_cast<ParticleStore&>(sim.particles);  // read only: for_each_real_field is not const
  ParticleStore& out = scratch.store;
  const std::size_t n = ps.size();
  const auto sent = carried_fields(ps, which);
  const std::size_t real_fields = sent.size();
  const std::size_t int_fields = ps.has_fields ? 3 : 2;
  auto& reals = scratch.reals;
  auto& ints = scratch.ints;
  reals.resize(n * real_fields);
  ints.resize(n * int_fields);
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t k = 0; k < real_fields; ++k) reals[p * real_fields + k] = (*sent[k])[p];
    ints[p * int_fields] = ps.id[p];
    ints[p * int_fields + 1] = ps.material[p];
    if (ps.has_fields) ints[p * int_fields + 2] = ps.field[p];
  }
  auto& all_reals = scratch.all_reals;
  auto& all_ints = scratch.all_ints;
  if (everywhere) {
    comm.all_gather(std::span<const double>(reals), all_reals);
    comm.all_gather(std::span<const std::int32_t>(ints), all_ints, &scratch.counts);
  } else {
    comm.gather_to_root(std::span<const double>(reals), all_reals);
    comm.gather_to_root(std::span<const std::int32_t>(ints), all_ints);
  }
  const std::size_t total = all_ints.size() / int_fields;
  // Ids are unique and dense (seeding numbers them 0.., splitting continues after the largest):
  // a table by id orders them in O(N + largest id), no comparison sort.
  std::int32_t largest = -1;
  for (std::size_t q = 0; q < total; ++q) largest = std::max(largest, all_ints[q * int_fields]);
  auto& slot_of_id = scratch.slot_of_id;
  slot_of_id.assign(static_cast<std::size_t>(largest) + 1, -1);
  for (std::size_t q = 0; q < total; ++q)
    slot_of_id[static_cast<std::size_t>(all_ints[q * int_fields])] = static_cast<std::int64_t>(q);
  auto& order = scratch.order;
  order.clear();
  for (auto& q : slot_of_id) {
    if (q < 0) continue;
    order.push_back(static_cast<std::size_t>(q));
    q = static_cast<std::int64_t>(order.size() - 1);  // from here on: the id's place in the store
  }
  if (order.size() != total) throw std::logic_error("gather_particles: particle ids are not unique");
  const bool resized = out.size() != total;
  shape_like(ps, out, total);
  // The fields not carried are NaN (set when the store is sized; nothing writes them after).
  if (which != Gathered::All && resized)
    out.for_each_real_field([&](std::vector<double>& f) { std::fill(f.begin(), f.end(), std::nan("")); });
  const auto received = carried_fields(out, which);
  for (std::size_t q = 0; q < total; ++q) {
    const std::size_t from = order[q];
    for (std::size_t k = 0; k < real_fields; ++k) (*received[k])[q] = all_reals[from * real_fields + k];
    out.id[q] = all_ints[from * int_fields];
    out.material[q] = all_ints[from * int_fields + 1];
    if (ps.has_fields) out.field[q] = all_ints[from * int_fields + 2];
  }
  if (where && everywhere) {
    where->resize(n);
    for (std::size_t p = 0; p < n; ++p)
      (*where)[p] = static_cast<std::size_t>(slot_of_id[static_cast<std::size_t>(ps.id[p])]);
  }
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
