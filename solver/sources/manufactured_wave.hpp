#pragma once
/// @file manufactured_wave.hpp
/// @brief The manufactured solution of the MMS case (verification/mms) and the body
/// acceleration that makes it an exact solution of the gas-dynamic equations.
///
/// Scene keys ([body_force], type = "manufactured_wave"): amplitude A [cm], angular_frequency
/// omega [1/us], wavenumber k [1/cm], gamma, density rho0 [g/cm^3], pressure p0 [100 GPa].
///
/// The solution is a Lagrangian map from the label X (the particle's position at t = 0):
///
///     x = X + s(t) phi(X),   s(t) = A (1 - cos omega t),
///     phi(X) = (sin kX cos kY, cos kX sin kY).
///
/// Why this form:
/// - mass needs no source: every particle keeps its mass and rho = rho0 / J exactly, with
///   J = det(dx/dX) (times y / Y in axisymmetric geometry, the torus radius ratio);
/// - the gas is isentropic, p = K rho^gamma with K = p0 / rho0^gamma, so the energy equation
///   dE/dt = -p div u / rho holds without a source;
/// - the normal displacement phi.n vanishes on every line X = m pi / k and Y = m pi / k, so
///   walls there (and the axis Y = 0) see exactly the solution's boundary condition; the
///   solution is the mirror image of itself across each of them (phi_x odd, phi_y even in X),
///   so the wall treatment's reflection argument holds, and near the axis w ~ Y, u even in Y;
/// - s(0) = s'(0) = 0: the start is a uniform gas at rest, which a scene seeds directly
///   (rho0, p0, quarter-point layout), and the labels are the seeded positions.
/// Only the momentum equation needs a source: the body acceleration
///
///     g = Du/Dt + grad p / rho = s''(t) phi(X) - c^2 F^{-T} grad_X ln J,
///
/// with F = dx/dX (symmetric here), c^2 = gamma p / rho, because grad p / rho = grad h and
/// h = c^2 / (gamma - 1) depends on X only through ln J. Everything is closed form; the
/// formulas are checked against finite differences of the map (tests/sources/) and the Python
/// twin verification/exact/manufactured.py.

#include "grid/geometry.hpp"

namespace inchm {

/// Parameters of the manufactured wave, in internal units.
struct ManufacturedWaveParameters {
  double amplitude = 1e-4;                       ///< A [cm]
  double angular_frequency = 6.283185307179586;  ///< omega [1/us]
  double wavenumber = 3.141592653589793;         ///< k [1/cm]
  double gamma = 1.4;
  double density = 1.0;   ///< rho0 [g/cm^3]
  double pressure = 1.0;  ///< p0 [100 GPa]
};

/// The exact state of the particle with label (X, Y) at time t.
struct ManufacturedState {
  double x = 0, y = 0;  ///< position [cm]
  double u = 0, w = 0;  ///< velocity [cm/us]
  double density = 0;   ///< [g/cm^3]
  double pressure = 0;  ///< [100 GPa]
  double energy = 0;    ///< specific internal energy [cm^2/us^2]
  double jacobian = 1;  ///< J = rho0 / rho
};

/// What the source needs of a label: it does not change in time, so a run computes it once
/// per particle (the trigonometric functions dominate the cost of the source).
struct ManufacturedLabelTerms {
  double sa = 0, ca = 1, sb = 0, cb = 1;  ///< sin/cos of kX and kY
  double sigma = 1, dsigma = 0;           ///< sin(kY)/(kY) and its derivative (axisymmetric)
};

class ManufacturedWave {
 public:
  ManufacturedWave(const ManufacturedWaveParameters& p, GeometryKind geometry);

  /// The exact state of label (X, Y) at time t.
  ManufacturedState state(double X, double Y, double t) const;
  /// The body acceleration g(X, Y, t) = Du/Dt + grad p / rho [cm/us^2].
  void acceleration(double X, double Y, double t, double& gx, double& gy) const;
  /// The same from the label's precomputed terms.
  ManufacturedLabelTerms label_terms(double X, double Y) const;
  void acceleration(const ManufacturedLabelTerms& q, double t, double& gx, double& gy) const;

  const ManufacturedWaveParameters& parameters() const { return p_; }

 private:
  ManufacturedWaveParameters p_;
  bool axisymmetric_;
  double entropy_;  ///< K = p0 / rho0^gamma
};

}  // namespace inchm
