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

}  // namespace

std::vector<std::vector<double>*> ParticleStore::real_fields() {
  std::vector<std::vector<double>*> fields{&x,       &y,           &u,        &w,           &mass,        &volume,
                                           &density, &energy,      &pressure, &sound_speed, &half_x,      &half_y,
                                           &div_n,   &stress_half, &visc_q,   &rho_work,    &energy_work, &sound_work};
  if (has_labels) fields.insert(fields.end(), {&label_x, &label_y});
  if (has_strength)
    fields.insert(fields.end(), {&dev_xx, &dev_yy, &dev_xy, &plastic_strain, &plastic_strain_rate, &dev_half_xx,
                                 &dev_half_yy, &dev_half_xy, &yield_stress, &shear_modulus});
  for (auto& [name, f] : process_fields) fields.push_back(&f);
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

}  // namespace inchm
