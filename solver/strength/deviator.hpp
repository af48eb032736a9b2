#pragma once
/// @file deviator.hpp
/// @brief Pointwise Wilkins update of the stress deviator (M13): Jaumann rotation, Hooke's law
/// in rate form, von Mises radial return. Inline: called per particle inside the stages'
/// loops (solver/stages/strength.cpp) and by the unit tests directly.
///
/// Components in the (x, y) plane plus the out-of-plane one "tt" (the hoop direction in
/// axisymmetric geometry, z in planar plane strain). The deviator is traceless and every step
/// below keeps it so (the Hooke increment is a deviator, the in-plane rotation keeps
/// S_xx + S_yy, the return scales), so S_tt = -(S_xx + S_yy) is derived, not stored.

#include <algorithm>
#include <cmath>

namespace inchm {

/// Stress deviator S [100 GPa]; tension positive.
struct Deviator {
  double xx = 0, yy = 0, xy = 0;
  double tt() const { return -(xx + yy); }
};

/// Velocity gradient at a particle: xx = du/dx, xy = du/dy, yx = dw/dx, yy = dw/dy, and the
/// out-of-plane rate tt (w / y in axisymmetric geometry, 0 in planar) [1/us].
struct VelocityGradient {
  double xx = 0, xy = 0, yx = 0, yy = 0, tt = 0;
  double divergence() const { return xx + yy + tt; }
};

/// S : S = S_xx^2 + S_yy^2 + S_tt^2 + 2 S_xy^2.
inline double squared_norm(const Deviator& s) {
  const double tt = s.tt();
  return s.xx * s.xx + s.yy * s.yy + tt * tt + 2.0 * s.xy * s.xy;
}

/// Stress power S : D (D the symmetric part of the gradient); S is traceless, so S : D =
/// S : dev D.
inline double deviatoric_power(const Deviator& s, const VelocityGradient& l) {
  return s.xx * l.xx + s.yy * l.yy + s.xy * (l.xy + l.yx) + s.tt() * l.tt;
}

/// dev D, the deviatoric strain rate.
inline Deviator deviatoric_rate(const VelocityGradient& l) {
  const double third = l.divergence() / 3.0;
  return {l.xx - third, l.yy - third, 0.5 * (l.xy + l.yx)};
}

/// Rotation of S by the spin Omega_xy = (du/dy - dw/dx) / 2 over dt: S <- R S R^T with the
/// Hughes–Winget rotation R = (I - dt Omega / 2)^-1 (I + dt Omega / 2). R is exactly
/// orthogonal, so the invariants of S are kept to round-off however large the step; it is the
/// Jaumann rate dS/dt = Omega S - S Omega to second order in dt.
inline Deviator rotate(const Deviator& s, const VelocityGradient& l, double dt) {
  const double b = 0.25 * dt * (l.xy - l.yx);  // dt Omega_xy / 2
  const double inv = 1.0 / (1.0 + b * b);
  const double c = (1.0 - b * b) * inv, sn = 2.0 * b * inv;  // cos and sin of the rotation
  const double cc = c * c, ss = sn * sn, cs = c * sn;
  return {cc * s.xx + 2.0 * cs * s.xy + ss * s.yy, ss * s.xx - 2.0 * cs * s.xy + cc * s.yy,
          cs * (s.yy - s.xx) + (cc - ss) * s.xy};
}

/// Radial return onto the von Mises surface S : S <= 2/3 Y^2. Returns the equivalent plastic
/// strain increment (|S_trial| - |S|) / (sqrt(6) G), i.e. (sigma_eq,trial - Y) / (3 G).
inline double radial_return(Deviator& s, double yield, double shear) {
  const double j = squared_norm(s);
  const double y = std::max(yield, 0.0);
  if (j <= (2.0 / 3.0) * y * y) return 0.0;
  const double norm = std::sqrt(j), target = std::sqrt(2.0 / 3.0) * y;
  const double k = target / norm;
  s.xx *= k;
  s.yy *= k;
  s.xy *= k;
  return shear > 0.0 ? (norm - target) / (std::sqrt(6.0) * shear) : 0.0;
}

/// One Wilkins step of length dt: rotate by half the step, add 2 G dt dev D, rotate by the
/// other half, return to the yield surface. The symmetric split makes the step second order
/// in dt for a rotating, straining body (one full rotation before or after the increment is
/// first order: measured on simple shear against S_xy = G sin(gamma), tests/strength/).
/// Returns the equivalent plastic strain increment.
inline double advance_deviator(Deviator& s, const VelocityGradient& l, double dt, double shear, double yield) {
  const double half = 0.5 * dt;
  s = rotate(s, l, half);
  const Deviator d = deviatoric_rate(l);
  const double g2 = 2.0 * shear * dt;
  s.xx += g2 * d.xx;
  s.yy += g2 * d.yy;
  s.xy += g2 * d.xy;
  s = rotate(s, l, half);
  return radial_return(s, yield, shear);
}

}  // namespace inchm
