// Mixed cells by the concentration method (M10): the stages of mixed_cells_process.hpp.
//
// Energy identity (docs/scheme.md, stages/stages.hpp). The node force of the core scheme is
// f_i = sum_p V_p^n sigma_p* grad S_ip (+ hoop), so the grid's work over the step is
// dt sum_p V_p^n sigma_p* div_p, div_p the divergence of v^{n+1/2} at particle p with the same
// operator. In a mixed cell every particle taking part pushes with sigma_p* = P_eff (stage
// mixed_cells_pressure), so the cell's node work is dt P_eff sum_p V_p^n div_p = dt P_eff V' D.
// Each of its particles then does the work dt V_p^n sigma_p D_k(p) with its own sigma_p = P + q
// and D_k = r_k D (stage mixed_cells_update): summed over the cell, dt D sum_k r_k S_k =
// dt D V' P_eff, the node work. update_particles itself has already booked
// -dt V_p^n P_eff div_p / m_p into E_p (it read stress_half = P_eff); the correction replaces
// that term by -dt V_p^n sigma_p D_k / m_p, so E, V = V^n (1 + dt D_k) and rho = m / V are
// those of a particle that took D_k, and dE = -sigma dV / m holds per particle as in the core.
//
// Fallbacks (counted in the ledger's mixed_cell_fallbacks): a cell where one material has no
// stiffness (K_k <= 0), or where dt |D_k| would exceed run.max_volume_change, keeps the
// core update for that step (each particle its own div_p; in the second case it has pushed the
// nodes with P_eff and did its work with P_eff: energy conserved, the per-particle EOS
// consistency of that one step lost).
#include "processes/mixed_cells/mixed_cells_process.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "core/errors.hpp"
#include "processes/mixed_cells/closure.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "stages/parallel.hpp"
#include "stages/stencil.hpp"

namespace inchm {
namespace {

using W = Placement::Where;
using mixed_cells::Closure;
using mixed_cells::MaterialSums;

constexpr std::size_t kNoCell = std::numeric_limits<std::size_t>::max();
/// The most materials a scene may have with the option (the closure's per-cell scratch is on
/// the stack).
constexpr std::size_t kMaxMaterials = 16;

/// q of stages/stress.cpp (viscous_pressure): rho (c_lin c h |div| + c_quad h^2 div^2) in
/// compression.
inline double viscous_pressure(const SchemeSettings& s, double h, double rho, double c, double div) {
  if (div >= 0.0) return 0.0;
  return rho * (s.c_linear * c * h * (-div) + s.c_quadratic * h * h * div * div);
}

class MixedCellsProcess final : public Process {
 public:
  explicit MixedCellsProcess(Simulation& sim)
      : block_(*sim.scene().mixed_cells), min_fraction_(block_.real("min_fraction")) {
    if (sim.materials.size() > kMaxMaterials)
      block_.fail("method", "the concentration method takes at most " + std::to_string(kMaxMaterials) +
                                " materials; the scene has " + std::to_string(sim.materials.size()));
    const std::size_t m = sim.materials.size();
    volume_.resize(m), stiffness_.resize(m), stress_.resize(m), ratio_node_.resize(m);
  }

  std::vector<PlacedStage> stages(const Simulation& sim) override {
    const bool centred = sim.settings.time_centred_pressure;
    std::vector<std::string> at_n_reads{"particles.position",    "particles.volume",   "particles.density",
                                        "particles.sound_speed", "particles.pressure", "particles.div_n",
                                        "particles.visc_q"};
    std::vector<std::string> half_reads{"mixed_cells.cell", "particles.volume", "particles.stress_half",
                                        centred ? "particles.rho_work" : "particles.density",
                                        centred ? "particles.sound_speed_half" : "particles.sound_speed"};
    return {
        {{"mixed_cells_at_n",
          "mixed cells (concentrations) at n: div_n := D_k^n = D^n K_mix / K_k, q from it, P^n + q",
          [this](Simulation& s) { at_n(s); },
          {at_n_reads, {"mixed_cells.cell", "particles.div_n", "particles.visc_q", "particles.stress_half"}, {}}},
         {W::After, {"pressure_at_n"}}},
        {{"mixed_cells_pressure",
          "mixed cells at n+1/2: concentrations, K_mix; the cell's particles push with P_eff = sum w_k (P + q)_k",
          [this](Simulation& s) { pressure(s); },
          {half_reads, {"particles.stress_half", "mixed_cells.ratio", "mixed_cells.stress_own"}, {}}},
         {W::Before, {"node_forces"}}},
        {{"mixed_cells_rate",
          "mixed cells: D = sum V div / sum V from v^{n+1/2}, D_k = D K_mix / K_k per particle; V^n kept",
          [this](Simulation& s) { rate(s); },
          {{"shape", "grid.half_velocity", "particles.position", "particles.volume", "mixed_cells.cell",
            "mixed_cells.ratio"},
           {"mixed_cells.rate", "mixed_cells.div", "mixed_cells.volume_n"},
           {}}},
         {W::Before, {"update_particles"}}},
        {{"mixed_cells_update",
          "mixed cells: E, V, rho (and the domain) with D_k and the particle's own P + q",
          [this](Simulation& s) { update(s); },
          {{"mixed_cells.rate", "mixed_cells.div", "mixed_cells.volume_n", "mixed_cells.stress_own", "particles.mass",
            "particles.energy", "particles.volume", "particles.position", "particles.stress_half"},
           {"particles.energy", "particles.volume", "particles.density", "particles.domain", "particles.stress_half"},
           {}}},
         {W::After, {"update_particles"}}}};
  }

 private:
  /// Every particle's cell (node (i, j) of cell (i, j)) at x^n; node arrays sized for the grid.
  void locate(Simulation& sim) {
    if (sim.grid.fields() != 1)
      block_.fail("method", "the concentration method needs one shared velocity field (the scene has " +
                                std::to_string(sim.grid.fields()) + ": contact or separation)");
    const Grid& g = sim.grid;
    const auto& ps = sim.particles;
    const std::size_t n = ps.size();
    cell_.resize(n);
    const int nx = g.cells_x(), ny = g.cells_y();
    const double h = g.h();
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      const double fi = std::floor((ps.x[p] - g.x_min()) / h), fj = std::floor((ps.y[p] - g.y_min()) / h);
      if (!(fi >= -1.0 && fi <= nx && fj >= -1.0 && fj <= ny)) {
        cell_[p] = kNoCell;  // outside the grid (not expected at x^n)
        continue;
      }
      const int i = std::clamp(static_cast<int>(fi), 0, nx - 1), j = std::clamp(static_cast<int>(fj), 0, ny - 1);
      cell_[p] = g.index(i, j);
    }
    const std::size_t nodes = g.node_count();
    for (std::size_t k = 0; k < volume_.size(); ++k) {
      volume_[k].resize(nodes), stiffness_[k].resize(nodes), stress_[k].resize(nodes), ratio_node_[k].resize(nodes);
    }
    part_volume_.resize(nodes), cell_stress_.resize(nodes), cell_rate_.resize(nodes), fallback_.resize(nodes);
    ratio_.resize(n);
  }

  /// The closure of every cell from the particles' stiffness K_p (and stress sigma_p when
  /// `stress` is given): ratio_node_, part_volume_, cell_stress_ per cell, ratio_ per particle
  /// (0: not in a mixed cell). Returns the cells without stiffness that this rank books.
  template <class Stiffness>
  double close_cells(Simulation& sim, Stiffness&& stiffness, const std::vector<double>* stress) {
    const Grid& g = sim.grid;
    const auto& ps = sim.particles;
    const std::size_t m = sim.materials.size();
    for (std::size_t k = 0; k < m; ++k) {
      const auto& list = sim.materials[k].particles;
      scatter_to_nodes<3>(list.size(), g, {volume_[k].data(), stiffness_[k].data(), stress_[k].data()},
                          sim.scatter_buffer, [&](std::size_t q, std::array<double*, 3>& out) {
                            const auto p = static_cast<std::size_t>(list[q]);
                            const std::size_t c = cell_[p];
                            if (c == kNoCell) return;
                            const double v = ps.volume[p];
                            out[0][c] += v;
                            out[1][c] += v * stiffness(p);
                            if (stress) out[2][c] += v * (*stress)[p];
                          });
    }
    const double floor = min_fraction_;
    const auto counts = parallel_sums_active<2>(g, [&](std::size_t c, std::array<double, 2>& acc) {
      std::array<MaterialSums, kMaxMaterials> sums;
      std::array<double, kMaxMaterials> ratio{};
      for (std::size_t k = 0; k < m; ++k) sums[k] = {volume_[k][c], stiffness_[k][c], stress_[k][c]};
      const Closure cl = mixed_cells::close_cell(std::span(sums.data(), m), floor, std::span(ratio.data(), m));
      for (std::size_t k = 0; k < m; ++k) ratio_node_[k][c] = cl.mixed ? ratio[k] : 0.0;
      part_volume_[c] = cl.volume;
      cell_stress_[c] = cl.stress;
      if (g.books(c)) {
        if (cl.mixed) acc[0] += 1.0;
        if (cl.no_stiffness) acc[1] += 1.0;
      }
    });
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      const std::size_t c = cell_[p];
      ratio_[p] = c == kNoCell ? 0.0 : ratio_node_[static_cast<std::size_t>(ps.material[p])][c];
    }
    mixed_cells_ = counts[0];
    return counts[1];
  }

  /// D = sum_p V_p rate_p / V' over the particles taking part, per cell (cell_rate_).
  void cell_rates(Simulation& sim, const std::vector<double>& rate) {
    const Grid& g = sim.grid;
    const auto& ps = sim.particles;
    scatter_to_nodes<1>(ps.size(), g, {cell_rate_.data()}, sim.scatter_buffer,
                        [&](std::size_t p, std::array<double*, 1>& out) {
                          if (ratio_[p] > 0.0) out[0][cell_[p]] += ps.volume[p] * rate[p];
                        });
    for_active_nodes(
        g, [&](std::size_t c) { cell_rate_[c] = part_volume_[c] > 0.0 ? cell_rate_[c] / part_volume_[c] : 0.0; });
  }

  /// Stage mixed_cells_at_n: the predictor's rates. Each particle of a mixed cell takes
  /// D_k^n (unless 0.5 dt |D_k^n| exceeds max_volume_change: its own div_n then); q follows.
  void at_n(Simulation& sim) {
    locate(sim);
    auto& ps = sim.particles;
    const double* rho = ps.density.data();
    const double* c = ps.sound_speed.data();
    close_cells(
        sim, [&](std::size_t p) { return rho[p] * c[p] * c[p]; }, nullptr);
    cell_rates(sim, ps.div_n);
    const std::size_t n = ps.size();
    const double half_dt = 0.5 * sim.dt, limit = sim.settings.max_volume_change, h = sim.grid.h();
    const SchemeSettings& s = sim.settings;
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      if (!(ratio_[p] > 0.0)) continue;
      const double d = ratio_[p] * cell_rate_[cell_[p]];
      if (half_dt * std::abs(d) > limit) continue;
      const double plain_old = viscous_pressure(s, h, ps.density[p], ps.sound_speed[p], ps.div_n[p]);
      const double plain_new = viscous_pressure(s, h, ps.density[p], ps.sound_speed[p], d);
      // The limiter's factor (1 - phi) of stages/stress.cpp kept where it acted.
      double q = plain_new;
      if (s.viscosity_limited && plain_old > 0.0) q = ps.visc_q[p] * (plain_new / plain_old);
      ps.div_n[p] = d;
      ps.visc_q[p] = q;
      ps.stress_half[p] = ps.pressure[p] + q;
    }
  }

  /// Stage mixed_cells_pressure: the closure at n+1/2 (rho*, c* of the predictor; rho^n, c^n
  /// without it), stress_half := P_eff in the mixed cells, each particle's own kept.
  void pressure(Simulation& sim) {
    auto& ps = sim.particles;
    const bool centred = sim.settings.time_centred_pressure;
    const double* rho = centred ? ps.rho_work.data() : ps.density.data();
    const double* c = ps.sound_speed.data();  // c* until equation_of_state (stages/stress.cpp)
    const double no_stiffness = close_cells(
        sim, [&](std::size_t p) { return rho[p] * c[p] * c[p]; }, &ps.stress_half);
    const std::size_t n = ps.size();
    stress_own_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      stress_own_[p] = ps.stress_half[p];
      if (ratio_[p] > 0.0) ps.stress_half[p] = cell_stress_[cell_[p]];
    }
    sim.ledger["mixed_cell_steps"] += mixed_cells_;
    sim.ledger["mixed_cell_fallbacks"] += no_stiffness;
  }

  /// Stage mixed_cells_rate: div_p of v^{n+1/2} (the operator of update_particles), the cell's
  /// D and each particle's D_k; a cell where dt |D_k| would pass max_volume_change falls back.
  void rate(Simulation& sim) {
    const auto& ps = sim.particles;
    const Grid& g = sim.grid;
    const std::size_t n = ps.size();
    div_.resize(n), rate_.resize(n), volume_n_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      volume_n_[p] = ps.volume[p];
      if (!(ratio_[p] > 0.0)) {
        div_[p] = 0.0;
        continue;
      }
      double lxx = 0.0, lyy = 0.0, vhy_area = 0.0;
      for_each_node_hoop(g, sim.shape, p, [&](std::size_t i, double, double dx, double dy, double sa) {
        vhy_area += sa * g.half_y[i];
        lxx += g.half_x[i] * dx;
        lyy += g.half_y[i] * dy;
      });
      div_[p] = lxx + lyy + sim.geometry.hoop(ps.y[p]) * vhy_area;
    }
    cell_rates(sim, div_);
    const double dt = sim.dt, limit = sim.settings.max_volume_change;
    const std::size_t m = sim.materials.size();
    const auto counts = parallel_sums_active<1>(g, [&](std::size_t c, std::array<double, 1>& acc) {
      double largest = 0.0;
      for (std::size_t k = 0; k < m; ++k) largest = std::max(largest, ratio_node_[k][c]);
      fallback_[c] = dt * largest * std::abs(cell_rate_[c]) > limit ? 1.0 : 0.0;
      if (fallback_[c] > 0.0 && g.books(c)) acc[0] += 1.0;
    });
    sim.ledger["mixed_cell_fallbacks"] += counts[0];
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) {
      const bool on = ratio_[p] > 0.0 && fallback_[cell_[p]] == 0.0;
      rate_[p] = on ? ratio_[p] * cell_rate_[cell_[p]] : std::numeric_limits<double>::quiet_NaN();
    }
  }

  /// Stage mixed_cells_update: replace update_particles' work -dt V^n P_eff div_p / m by
  /// -dt V^n sigma_p D_k / m, V = V^n (1 + dt D_k), rho = m / V; the domain rescaled to the new
  /// area (numerics.shape = "gimp"); each particle's own P + q back in stress_half.
  void update(Simulation& sim) {
    auto& ps = sim.particles;
    const std::size_t n = ps.size();
    const double dt = sim.dt, max_half = sim.settings.max_half_width;
    const bool gimp = sim.settings.shape == ShapeKind::Gimp;
    const auto floors = parallel_sums<2>(n, [&](std::size_t p, std::array<double, 2>& acc) {
      if (!(ratio_[p] > 0.0)) return;
      const double own = stress_own_[p];
      const double pushed = ps.stress_half[p];  // P_eff, what update_particles' work used
      ps.stress_half[p] = own;
      const double d = rate_[p];
      if (std::isnan(d)) return;  // fallback cell: the core update stands
      const double m = ps.mass[p], v_n = volume_n_[p];
      double e = ps.energy[p] + dt * v_n * (pushed * div_[p] - own * d) / m;
      if (e < 0.0) {
        acc[0] += -e * m;
        acc[1] += 1.0;
        e = 0.0;
      }
      ps.energy[p] = e;
      const double v_core = ps.volume[p];
      const double v = v_n * (1.0 + dt * d);
      ps.volume[p] = v;
      ps.density[p] = m / v;
      if (gimp && v > 0.0 && v_core > 0.0) {
        const double scale = std::sqrt(v / v_core);
        ps.half_x[p] = std::min(ps.half_x[p] * scale, max_half);
        ps.half_y[p] = std::min(ps.half_y[p] * scale, max_half);
      }
    });
    sim.ledger["energy_floor_added"] += floors[0];
    sim.ledger["energy_floor_count"] += floors[1];
  }

  const scene::Block& block_;
  double min_fraction_;
  // Per particle, within one step (never across a compaction: not particle fields).
  std::vector<std::size_t> cell_;   ///< node index of the particle's cell
  std::vector<double> ratio_;       ///< r_k = K_mix / K_k of its material in its cell; 0: not mixed
  std::vector<double> stress_own_;  ///< its own P + q at n+1/2
  std::vector<double> div_;         ///< its div v^{n+1/2}
  std::vector<double> rate_;        ///< D_k (NaN: fallback cell)
  std::vector<double> volume_n_;    ///< V^n
  // Per cell (node-indexed), per material.
  std::vector<std::vector<double>> volume_, stiffness_, stress_, ratio_node_;
  std::vector<double> part_volume_, cell_stress_, cell_rate_, fallback_;
  double mixed_cells_ = 0;
};

}  // namespace

ProcessSpec mixed_cells_process() {
  return {"mixed_cells",
          "[mixed_cells] method = \"concentrations\": the concentration method in cells shared by materials (M10)",
          {{"mixed_cell_steps", "1", "mixed cells summed over the steps (cells where two or more materials took part)",
            Budget::None, 0, true, "mixed_cells"},
           {"mixed_cell_fallbacks", "1",
            "mixed cells summed over the steps that kept the core update (a material without stiffness, or dt |D_k| "
            "beyond run.max_volume_change)",
            Budget::None, 0, true, "mixed_cells"}},
          [](const scene::Scene& s) { return s.mixed_cells && s.mixed_cells->text("method") == "concentrations"; },
          [](Simulation& sim) -> std::unique_ptr<Process> { return std::make_unique<MixedCellsProcess>(sim); }};
}

}  // namespace inchm
