#include "particles/particle_store.hpp"

namespace inchm {
namespace {

template <class T>
void compact_one(std::vector<T>& v, const std::vector<std::uint8_t>& keep) {
  std::size_t out = 0;
  for (std::size_t p = 0; p < keep.size(); ++p)
    if (keep[p]) v[out++] = v[p];
  v.resize(out);
}

template <class T>
void permute_one(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}

}  // namespace

std::vector<std::vector<double>*> ParticleStore::real_fields() {
  std::vector<std::vector<double>*> fields;
  for_each_real_field([&](std::vector<double>& f) { fields.push_back(&f); });
  return fields;
}

void ParticleStore::resize(std::size_t n) {
  for (auto* f : real_fields()) f->resize(n, 0.0);
  material.resize(n, 0);
  id.resize(n, 0);
  if (has_fields) field.resize(n, 0);
}

void ParticleStore::compact(const std::vector<std::uint8_t>& keep) {
  for (auto* f : real_fields()) compact_one(*f, keep);
  compact_one(material, keep);
  compact_one(id, keep);
  if (has_fields) compact_one(field, keep);
}

void ParticleStore::permute(std::span<const std::uint32_t> order, std::vector<double>& real_scratch,
                            std::vector<std::int32_t>& int_scratch) {
  for_each_real_field([&](std::vector<double>& f) { permute_one(f, order, real_scratch); });
  permute_one(material, order, int_scratch);
  permute_one(id, order, int_scratch);
  if (has_fields) permute_one(field, order, int_scratch);
}

}  // namespace inchm
