// The body-force models (uniform gravity, the manufactured wave) and the factory that builds
// one from the scene's [body_force] block, checking what it needs from the rest of the scene.
#include "sources/body_force.hpp"

#include <cmath>
#include <sstream>

#include "scene/scene.hpp"
#include "sources/manufactured_wave.hpp"

namespace inchm {
namespace {

/// Uniform gravity: g_p = g for every particle (spec: rho g in the momentum equation).
class Gravity final : public BodyForce {
 public:
  Gravity(double gx, double gy) : gx_(gx), gy_(gy) {}
  std::string name() const override { return "gravity"; }
  bool needs_labels() const override { return false; }
  void acceleration(const ParticleStore&, double, std::vector<double>& gx, std::vector<double>& gy) const override {
    std::fill(gx.begin(), gx.end(), gx_);
    std::fill(gy.begin(), gy.end(), gy_);
  }

 private:
  double gx_, gy_;
};

/// The manufactured wave's source, evaluated at each particle's label. The label terms (sines
/// and cosines of kX, kY) are computed once per particle: labels never change, and the scene
/// check rules out outflow, so particles are never removed and their order is fixed; the
/// cache is rebuilt if the particle count changes all the same.
class ManufacturedWaveForce final : public BodyForce {
 public:
  ManufacturedWaveForce(const ManufacturedWaveParameters& p, GeometryKind g) : wave_(p, g) {}
  std::string name() const override { return "manufactured_wave"; }
  bool needs_labels() const override { return true; }
  void acceleration(const ParticleStore& ps, double t, std::vector<double>& gx,
                    std::vector<double>& gy) const override {
    const std::size_t n = ps.size();
    if (terms_.size() != n) {
      terms_.resize(n);
#pragma omp parallel for schedule(static)
      for (std::size_t p = 0; p < n; ++p) terms_[p] = wave_.label_terms(ps.label_x[p], ps.label_y[p]);
    }
#pragma omp parallel for schedule(static)
    for (std::size_t p = 0; p < n; ++p) wave_.acceleration(terms_[p], t, gx[p], gy[p]);
  }

 private:
  ManufacturedWave wave_;
  mutable std::vector<ManufacturedLabelTerms> terms_;  ///< per particle, from its label
};

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

std::string str(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}

/// The manufactured solution is exact only for the scene it was built for: a uniform ideal gas
/// at rest (rho0, p0, gamma of the block) in a box whose sides are walls on lines where the
/// normal displacement vanishes (multiples of pi / k). Anything else would make the comparison
/// meaningless, so it is an input error, not a silent mismatch.
void check_manufactured_scene(const scene::Scene& s, const ManufacturedWaveParameters& p) {
  const scene::Block& b = s.body_force;  // the keys' own ranges are declared in scene_specs.cpp
  for (std::size_t m = 0; m < s.eos_blocks.size(); ++m) {
    const auto& eos = s.eos_blocks[m];
    if (eos.text("type") != "ideal_gas" || !same(eos.real("gamma"), p.gamma))
      b.fail("gamma", "the manufactured wave needs every material to be an ideal gas with gamma = " + str(p.gamma) +
                          " (material '" + s.material_names[m] + "' differs)");
  }
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const auto& body = s.bodies[k];
    const std::string name = "bodies." + std::to_string(k);
    if (!same(body.density, p.density))
      b.fail("density", name + ".density = " + str(body.density) + " but body_force.density = " + str(p.density));
    if (body.energy_given != scene::BodySetting::EnergyGiven::Pressure || !same(body.energy_value, p.pressure))
      b.fail("pressure", name + " must be given pressure = " + str(p.pressure) + " (the body_force.pressure)");
    if (body.velocity_x != 0 || body.velocity_y != 0 || body.radial_velocity != 0)
      b.fail("type", name + " must start at rest: the manufactured wave starts from rest");
  }
  const double half_wave = M_PI / p.wavenumber;
  const std::pair<const char*, double> edges[] = {
      {"x_min", s.x_min}, {"x_max", s.x_max}, {"y_min", s.y_min}, {"y_max", s.y_max}};
  for (std::size_t e = 0; e < 4; ++e) {
    const double m = edges[e].second / half_wave;
    if (std::abs(m - std::round(m)) > 1e-9 * std::max(1.0, std::abs(m)))
      b.fail("wavenumber", std::string("grid.") + edges[e].first + " = " + str(edges[e].second) +
                               " is not a multiple of pi / wavenumber = " + str(half_wave) +
                               " (the normal displacement vanishes only there)");
    const auto kind = s.sides[e].kind;
    if (kind == scene::BoundaryKind::Outflow || kind == scene::BoundaryKind::Piston)
      b.fail("type", std::string("boundaries.") + edges[e].first + " must be a wall, symmetry or axis side");
  }
}

}  // namespace

std::unique_ptr<BodyForce> make_body_force(const scene::Scene& s) {
  if (s.body_force_type.empty()) return nullptr;
  const scene::Block& b = s.body_force;
  if (s.body_force_type == "gravity") {
    const auto& g = b.reals("acceleration");
    if (g.size() != 2) b.fail("acceleration", "expected [g_x, g_y]");
    if (s.geometry.axisymmetric() && g[1] != 0.0)
      b.fail("acceleration", "axisymmetric geometry allows gravity along the axis only (g_y = 0)");
    return std::make_unique<Gravity>(g[0], g[1]);
  }
  ManufacturedWaveParameters p;
  p.amplitude = b.real("amplitude");
  p.angular_frequency = b.real("angular_frequency");
  p.wavenumber = b.real("wavenumber");
  p.gamma = b.real("gamma");
  p.density = b.real("density");
  p.pressure = b.real("pressure");
  check_manufactured_scene(s, p);
  return std::make_unique<ManufacturedWaveForce>(p, s.geometry.kind());
}

}  // namespace inchm
