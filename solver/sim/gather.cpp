#include "sim/gather.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>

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

void gather_particles(const Simulation& sim, ParticleStore& out, bool everywhere, std::vector<std::size_t>* where,
                      Gathered which) {
  const Communicator& comm = sim.comm();
  auto& ps = const_cast<ParticleStore&>(sim.particles);  // read only: for_each_real_field is not const
  const std::size_t n = ps.size();
  const auto sent = carried_fields(ps, which);
  const std::size_t real_fields = sent.size();
  const std::size_t int_fields = ps.has_fields ? 3 : 2;
  std::vector<double> reals;
  reals.reserve(n * real_fields);
  std::vector<std::int32_t> ints;
  ints.reserve(n * int_fields);
  for (std::size_t p = 0; p < n; ++p) {
    for (const auto* f : sent) reals.push_back((*f)[p]);
    ints.push_back(ps.id[p]);
    ints.push_back(ps.material[p]);
    if (ps.has_fields) ints.push_back(ps.field[p]);
  }
  std::vector<int> counts;
  const std::vector<double> all_reals = everywhere ? comm.all_gather(std::span<const double>(reals))
                                                   : comm.gather_to_root(std::span<const double>(reals));
  const std::vector<std::int32_t> all_ints = everywhere ? comm.all_gather(std::span<const std::int32_t>(ints), &counts)
                                                        : comm.gather_to_root(std::span<const std::int32_t>(ints));
  const std::size_t total = all_ints.size() / int_fields;
  std::vector<std::size_t> order(total);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return all_ints[a * int_fields] < all_ints[b * int_fields]; });
  shape_like(ps, out, total);
  if (which != Gathered::All)
    out.for_each_real_field([&](std::vector<double>& f) { std::fill(f.begin(), f.end(), std::nan("")); });
  const auto received = carried_fields(out, which);
  for (std::size_t k = 0; k < received.size(); ++k) {
    auto& f = *received[k];
    for (std::size_t q = 0; q < total; ++q) f[q] = all_reals[order[q] * real_fields + k];
  }
  for (std::size_t q = 0; q < total; ++q) {
    out.id[q] = all_ints[order[q] * int_fields];
    out.material[q] = all_ints[order[q] * int_fields + 1];
    if (ps.has_fields) out.field[q] = all_ints[order[q] * int_fields + 2];
  }
  if (where && everywhere) {
    std::size_t offset = 0;
    for (int r = 0; r < comm.rank(); ++r)
      offset += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]) / int_fields;
    std::vector<std::size_t> slot(total);
    for (std::size_t q = 0; q < total; ++q) slot[order[q]] = q;
    where->resize(n);
    for (std::size_t p = 0; p < n; ++p) (*where)[p] = slot[offset + p];
  }
}

WholeParticles::WholeParticles(Simulation& sim, ParticleStore& scratch, bool everywhere, Gathered which)
    : sim_(sim), own_(scratch) {
  if (!sim.comm().distributed()) return;
  gather_particles(sim, own_, everywhere, nullptr, which);
  here_ = everywhere || sim.comm().is_root();
  if (!here_) return;
  swap_contents(sim.particles, own_);  // own_ now holds this rank's particles
  sim.index_materials();
  swapped_ = true;
}

WholeParticles::~WholeParticles() {
  if (!swapped_) return;
  swap_contents(sim_.particles, own_);
  sim_.index_materials();
}

}  // namespace inchm
