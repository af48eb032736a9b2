"""Verney's collapse of a rigid-plastic, incompressible cylindrical shell (plane strain).

A shell r_i < r < r_o of an incompressible von Mises material (yield stress Y, density rho)
moves inwards with the irrotational, volume-preserving field u_r = A(t) / r. Its kinetic
energy per unit length is

    K = pi rho A^2 ln(r_o / r_i) = (pi rho A^2 / 2) ln(1 + C / q),   q = r_i^2, C = r_o^2 - r_i^2,

(C is constant: incompressibility) and the plastic power is Y times the equivalent strain
rate (2 / sqrt 3) |A| / r^2 integrated over the shell, (4 pi / sqrt 3) Y |A| ln(r_o / r_i).
With |A| dt = |dq| / 2 the plastic work done while the inner radius goes from q0 to q is

    W(q) = (pi / sqrt 3) Y [F(q0) - F(q)],   F(q) = q ln(1 + C / q) + C ln(q + C),

so the shell stops where W(q_f) = K0: the final inner radius follows from the energy balance
alone (Verney 1968; e.g. Howell & Ball 2002 use it as a code test). The elastic energy is
neglected (Y / G << 1), so a compressible elastic-plastic code should approach it within a
few per cent.

Parameters: rho, yield_stress, inner_radius, outer_radius (initial) and either
inner_velocity (inward speed of the inner surface at t = 0, > 0) — A0 = r_i0 * inner_velocity.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from .base import ExactSolution


def _check_shell(shell) -> None:
    """The parameters as floats; a shell 0 < r_i < r_o with positive rho, Y, speed."""
    for name in shell.parameters:
        setattr(shell, name, float(getattr(shell, name)))
    if not (0 < shell.inner_radius < shell.outer_radius):
        raise ValueError("need 0 < inner_radius < outer_radius")
    if not (shell.rho > 0 and shell.yield_stress > 0 and shell.inner_velocity > 0):
        raise ValueError("rho, yield_stress and inner_velocity must be positive")


class VerneyCylinder(ExactSolution):
    parameters = {
        "rho": 7.85,
        "yield_stress": 0.007,
        "inner_radius": 2.0,
        "outer_radius": 3.0,
        "inner_velocity": 0.0332,
    }

    def _setup(self) -> None:
        _check_shell(self)
        self.q0 = self.inner_radius ** 2
        self.c = self.outer_radius ** 2 - self.q0
        self.a0 = self.inner_radius * self.inner_velocity

    def _f(self, q: float) -> float:
        return q * math.log1p(self.c / q) + self.c * math.log(q + self.c)

    def kinetic_energy(self) -> float:
        """Initial kinetic energy per unit length (full circle)."""
        return 0.5 * math.pi * self.rho * self.a0 ** 2 * math.log1p(self.c / self.q0)

    def plastic_work(self, inner_radius: float) -> float:
        """Plastic work per unit length done until the inner radius is ``inner_radius``."""
        q = inner_radius ** 2
        return math.pi / math.sqrt(3.0) * self.yield_stress * (self._f(self.q0) - self._f(q))

    def final_inner_radius(self) -> float:
        """Where the plastic work has used up the initial kinetic energy (0 if it never does)."""
        k0 = self.kinetic_energy()
        if self.plastic_work(1e-12) < k0:
            return 0.0
        return brentq(lambda r: self.plastic_work(r) - k0, 1e-9, self.inner_radius,
                      xtol=1e-14, rtol=1e-14)

    def evaluate(self, x, t):  # the final state is what is compared; no profile in time
        raise NotImplementedError("VerneyCylinder gives the final inner radius only")


class VerneySphere(ExactSolution):
    """Verney's collapse of a rigid-plastic, incompressible spherical shell.

    The field u_r = A(t) / r^2 keeps the volume: s = r_i^3 moves with ds/dt = -3 |A| and
    C = r_o^3 - r_i^3 is constant. The kinetic energy is 2 pi rho A^2 (1 / r_i - 1 / r_o); the
    equivalent strain rate is 2 |A| / r^3 (rates -2A/r^3, A/r^3, A/r^3), so the plastic power
    is 8 pi Y |A| ln(r_o / r_i) and, with |A| dt = |ds| / 3, the plastic work until s is

        W(s) = (8 pi Y / 9) [F(s0) - F(s)],   F(s) = s ln(1 + C / s) + C ln(s + C),

    the cylinder's F with s = r_i^3 for q = r_i^2. The shell stops where W(s_f) = K0.
    Parameters as VerneyCylinder's (inner_velocity: inward speed of the inner surface at
    t = 0; A0 = r_i0^2 * inner_velocity).
    """

    parameters = dict(VerneyCylinder.parameters)

    def _setup(self) -> None:
        _check_shell(self)
        self.s0 = self.inner_radius ** 3
        self.c = self.outer_radius ** 3 - self.s0
        self.a0 = self.inner_radius ** 2 * self.inner_velocity

    def _f(self, s: float) -> float:
        return s * math.log1p(self.c / s) + self.c * math.log(s + self.c)

    def kinetic_energy(self) -> float:
        """Initial kinetic energy of the whole shell."""
        return 2.0 * math.pi * self.rho * self.a0 ** 2 * (1.0 / self.inner_radius - 1.0 / self.outer_radius)

    def plastic_work(self, inner_radius: float) -> float:
        """Plastic work done until the inner radius is ``inner_radius``."""
        s = inner_radius ** 3
        return 8.0 * math.pi / 9.0 * self.yield_stress * (self._f(self.s0) - self._f(s))

    def final_inner_radius(self) -> float:
        """Where the plastic work has used up the initial kinetic energy (0 if it never does)."""
        k0 = self.kinetic_energy()
        if self.plastic_work(1e-12) < k0:
            return 0.0
        return brentq(lambda r: self.plastic_work(r) - k0, 1e-9, self.inner_radius, xtol=1e-14, rtol=1e-14)

    def evaluate(self, x, t):
        raise NotImplementedError("VerneySphere gives the final inner radius only")
