#pragma once
/// @file particle_store.hpp
/// @brief Lagrangian particles as a structure of arrays with named fields.
///
/// Every field is one contiguous array with a name and a unit; the name is also the HDF5
/// dataset name. Core gas-dynamic fields always exist; fields of optional physics (stress,
/// plastic strain, damage) are allocated only when a material of the scene needs them, so a
/// gas-only scene carries none of them. Kernels use `_p` for particle quantities.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace inchm {

struct ParticleStore {
  // State carried from step to step.
  std::vector<double> x, y;            ///< centre [cm]
  std::vector<double> u, w;            ///< velocity [cm/us]
  std::vector<double> mass;            ///< [g] (axisymmetric: the whole torus)
  std::vector<double> volume;          ///< [cm^3]
  std::vector<double> density;         ///< rho [g/cm^3]
  std::vector<double> energy;          ///< specific internal energy E [cm^2/us^2]
  std::vector<double> pressure;        ///< P [100 GPa]
  std::vector<double> sound_speed;     ///< c [cm/us]
  std::vector<double> half_x, half_y;  ///< shape vector: domain half-widths [cm]
  std::vector<std::int32_t> material;  ///< index into the scene's materials
  std::vector<std::int32_t> id;        ///< stable id, kept through removals (for tracking)

  // Optional: the Lagrangian label X (position at t = 0), allocated only when a body force
  // needs it (the manufactured wave); snapshot dataset "initial_position".
  bool has_labels = false;
  std::vector<double> label_x, label_y;  ///< [cm]

  // Optional: contact ([contact]): the velocity field (= body index) each particle moves on;
  // snapshot dataset "velocity_field".
  bool has_fields = false;
  std::vector<std::int32_t> field;

  // Optional: solids (allocated only when a material has a strength model; gas-only scenes
  // carry none). State, written to snapshots ("stress_deviator" N x 3 = xx, yy, xy, plus the
  // derived "stress_deviator_tt", "plastic_strain", "plastic_strain_rate"):
  bool has_strength = false;
  std::vector<double> dev_xx, dev_yy, dev_xy;  ///< stress deviator S^n; S_tt = -(S_xx + S_yy) [100 GPa]
  std::vector<double> plastic_strain;          ///< equivalent plastic strain [1]
  std::vector<double> plastic_strain_rate;     ///< its rate over the last step [1/us]
  // ... and per-step work arrays:
  std::vector<double> dev_half_xx, dev_half_yy, dev_half_xy;  ///< S* at n+1/2 (+ lambda2 dev D) in force and work
  std::vector<double> yield_stress, shear_modulus;            ///< Y, G at n from the strength model [100 GPa]

  // Per-step work arrays (not written to snapshots).
  std::vector<double> div_n;                  ///< div v at time n from node velocities [1/us]
  std::vector<double> stress_half;            ///< P + q at n+1/2 used in force and work [100 GPa]
  std::vector<double> visc_q;                 ///< artificial viscous pressure q at n+1/2 [100 GPa]
  std::vector<double> rho_work, energy_work;  ///< predictor scratch

  /// Fields a process adds by name (processes/process.hpp), kept in step with the particles by
  /// resize and compact. std::map: a reference to one stays valid while others are added.
  std::vector<double>& add_process_field(const std::string& name) { return process_fields[name]; }
  std::map<std::string, std::vector<double>> process_fields;

  std::size_t size() const { return x.size(); }
  /// Every per-particle real array, so resize, compact and permute cannot miss a field.
  std::vector<std::vector<double>*> real_fields();
  /// fn(std::vector<double>&) for each of them (the list real_fields() returns; no allocation).
  template <class Fn>
  void for_each_real_field(Fn&& fn) {
    for (auto* f : {&x, &y, &u, &w, &mass, &volume, &density, &energy, &pressure, &sound_speed, &half_x, &half_y,
                    &div_n, &stress_half, &visc_q, &rho_work, &energy_work})
      fn(*f);
    if (has_labels) fn(label_x), fn(label_y);
    if (has_strength)
      for (auto* f : {&dev_xx, &dev_yy, &dev_xy, &plastic_strain, &plastic_strain_rate, &dev_half_xx, &dev_half_yy,
                      &dev_half_xy, &yield_stress, &shear_modulus})
        fn(*f);
    for (auto& [name, f] : process_fields) fn(f);
  }
  void resize(std::size_t n);
  /// Keep particles with keep[p] != 0, in order (deterministic compaction).
  void compact(const std::vector<std::uint8_t>& keep);
  /// Reorder the particles: particle k becomes the old particle order[k] (a permutation of
  /// 0..size()-1; ids, materials and every field travel with their particle). The scratch
  /// arrays are the caller's, kept between calls (no allocation once they have the size).
  void permute(std::span<const std::uint32_t> order, std::vector<double>& real_scratch,
               std::vector<std::int32_t>& int_scratch);
};

}  // namespace inchm
