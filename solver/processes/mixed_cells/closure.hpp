#pragma once
/// @file closure.hpp
/// @brief The closure of a mixed cell (M10, concentration method): pure functions of the
/// per-material sums of one cell, shared by the process's stages and its unit tests.
///
/// Our reading of the concentration method (S. M. Bakhrakh, V. F. Spiridonov, "Metod
/// kontsentratsii rascheta nestatsionarnykh techenii sploshnoi sredy", VANT ser. Mat.
/// modelirovanie fiz. protsessov, 1999, vyp. 4, pp. 32-36; the paper itself was not available
/// to us, see docs/mixed_cells.md): a cell of volume V holds materials k with volumes V_k
/// (volume concentrations alpha_k = V_k / V), one velocity field moves the cell, and its volume
/// change is shared among the materials so that their pressure increments are equal,
/// dP_k = -K_k dV_k / V_k with K_k = rho_k c_k^2 (isentropic):
///   1 / K_mix = sum_k alpha_k / K_k,   r_k = K_mix / K_k,   D_k = r_k D,
/// so that sum_k alpha_k D_k = D (the cell's volume change is kept) and K_k D_k = K_mix D for
/// every k. The cell pushes its nodes with one pressure, the stress its particles' work needs:
///   P_eff = sum_k w_k sigma_k,  w_k = alpha_k r_k (sum_k w_k = 1),
/// for then the node work P_eff V D equals the particles' work sum_k V_k sigma_k D_k.
/// sigma_k is the volume-weighted mean of P + q over material k's particles of the cell
/// (S_k = sum_p V_p sigma_p = V_k sigma_k).

#include <cstddef>
#include <span>

namespace inchm::mixed_cells {

/// One material's sums over its particles of a cell.
struct MaterialSums {
  double volume = 0;            ///< V_k = sum_p V_p [cm^3]
  double stiffness_volume = 0;  ///< sum_p V_p rho_p c_p^2 [g cm^-1 us^-2 cm^3]
  double stress_volume = 0;     ///< S_k = sum_p V_p sigma_p [g cm^-1 us^-2 cm^3]
};

/// The cell's closure: 1 / K_mix = sum_k alpha_k / K_k over the materials taking part; ratio[k]
/// = K_mix / K_k for them and 0 for the others (absent, or below min_fraction of the part's
/// volume). mixed: at least two take part, each with K_k > 0 (a material with no stiffness,
/// e.g. a gas at zero pressure, leaves the cell unmixed: its share would be unbounded).
struct Closure {
  bool mixed = false;
  double volume = 0;          ///< V' = sum of V_k over the materials taking part [cm^3]
  double k_mix = 0;           ///< K_mix [g cm^-1 us^-2]
  double stress = 0;          ///< P_eff = sum_k r_k S_k / V' [g cm^-1 us^-2]
  int taking_part = 0;        ///< materials taking part
  bool no_stiffness = false;  ///< two or more take part, but one has K_k <= 0
};

/// Whether material k takes part: V_k >= min_fraction * V (V: every material's volume).
inline bool takes_part(double volume_k, double volume_all, double min_fraction) {
  return volume_k > 0.0 && volume_k >= min_fraction * volume_all;
}

/// The closure of one cell from its materials' sums; ratio (one per material) receives r_k.
inline Closure close_cell(std::span<const MaterialSums> m, double min_fraction, std::span<double> ratio) {
  Closure c;
  double all = 0.0;
  for (const auto& s : m) all += s.volume;
  for (std::size_t k = 0; k < m.size(); ++k) {
    ratio[k] = 0.0;
    if (!takes_part(m[k].volume, all, min_fraction)) continue;
    ++c.taking_part;
    c.volume += m[k].volume;
    if (!(m[k].stiffness_volume > 0.0)) c.no_stiffness = true;
  }
  if (c.taking_part < 2 || c.no_stiffness) return c;
  // 1 / K_mix = sum_k (V_k / V') / K_k = sum_k V_k^2 / (V' (V K)_k).
  double compliance = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k)
    if (takes_part(m[k].volume, all, min_fraction)) compliance += m[k].volume * m[k].volume / m[k].stiffness_volume;
  c.k_mix = c.volume / compliance;
  double stress = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (!takes_part(m[k].volume, all, min_fraction)) continue;
    ratio[k] = c.k_mix * m[k].volume / m[k].stiffness_volume;  // K_mix / K_k, K_k = (V K)_k / V_k
    stress += ratio[k] * m[k].stress_volume;
  }
  c.stress = stress / c.volume;
  c.mixed = true;
  return c;
}

}  // namespace inchm::mixed_cells
