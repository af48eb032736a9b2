"""Unit tests of the exact solution (modes.py), independent of the solver: the closed forms
against finite differences of the displacement alone (strain, velocity, momentum balance),
the wall conditions, the start state, energy conservation, and the initial-state file."""

from __future__ import annotations

import math

import numpy as np
import pytest

from verification.elastic_mms import modes

EX = modes.case_modes(1e-3)
RNG = np.random.default_rng(7)
X, Y = RNG.uniform(0.0, 1.0, 40), RNG.uniform(0.0, 1.0, 40)
TIMES = (0.0, 0.37, 1.24)


def _fd_strain(ex, x, y, t, d=1e-5):
    u = lambda a, b: ex.displacement(a, b, t)
    dux = (u(x + d, y) - u(x - d, y)) / (2 * d)
    duy = (u(x, y + d) - u(x, y - d)) / (2 * d)
    return {"xx": dux[..., 0], "yy": duy[..., 1], "xy": 0.5 * (duy[..., 0] + dux[..., 1])}


def _residual(ex, x, y, t, d=1e-4):
    """rho0 u_tt - div sigma from finite differences of the displacement and of the stress."""
    dt = 1e-4
    utt = (ex.displacement(x, y, t + dt) - 2 * ex.displacement(x, y, t) + ex.displacement(x, y, t - dt)) / dt ** 2
    s = lambda a, b: ex.stress(a, b, t)
    sx1, sx0, sy1, sy0 = s(x + d, y), s(x - d, y), s(x, y + d), s(x, y - d)
    div_x = (sx1["sigma_xx"] - sx0["sigma_xx"]) / (2 * d) + (sy1["sigma_xy"] - sy0["sigma_xy"]) / (2 * d)
    div_y = (sx1["sigma_xy"] - sx0["sigma_xy"]) / (2 * d) + (sy1["sigma_yy"] - sy0["sigma_yy"]) / (2 * d)
    return ex.density * utt - np.stack([div_x, div_y], axis=-1)


def _scale(ex):
    """rho0 omega^2 |u|: the size of each term of the momentum balance."""
    return max(ex.density * ex.omega(m) * m.velocity for m in ex.modes)


@pytest.mark.parametrize("t", TIMES)
def test_strain_is_the_symmetric_displacement_gradient(t):
    fd, closed = _fd_strain(EX, X, Y, t), EX.strain(X, Y, t)
    scale = max(m.velocity / EX.omega(m) * math.hypot(m.k, m.l) for m in EX.modes)
    for c in ("xx", "yy", "xy"):
        assert np.max(np.abs(fd[c] - closed[c])) <= 1e-8 * scale, c


@pytest.mark.parametrize("t", TIMES)
def test_velocity_is_the_time_derivative(t):
    dt = 1e-6
    fd = (EX.displacement(X, Y, t + dt) - EX.displacement(X, Y, t - dt)) / (2 * dt)
    assert np.max(np.abs(fd - EX.velocity(X, Y, t))) <= 1e-8 * EX.modes[0].velocity


@pytest.mark.parametrize("t", (0.21, 0.9, 1.24))
def test_momentum_balance_holds(t):
    """rho0 u_tt = div sigma for the superposition (truncation of the differences ~1e-7)."""
    r = _residual(EX, X, Y, t)
    assert np.max(np.abs(r)) <= 1e-6 * _scale(EX), np.max(np.abs(r)) / _scale(EX)


def test_momentum_balance_fails_when_wrong():
    """The check can fail: a shear modulus 1 % off in the stress, or a P-mode shape at the S
    frequency, leave residuals far above the tolerance."""
    p, s = EX.modes
    right = modes.ElasticModes(EX.density, EX.bulk_modulus, EX.shear_modulus, [s])

    class StiffStress(modes.ElasticModes):  # the right motion, a stress from G (1 + 1 %)
        def displacement(self, x, y, t):
            return right.displacement(x, y, t)

        def strain(self, x, y, t):
            return right.strain(x, y, t)

    stiff = StiffStress(right.density, right.bulk_modulus, 1.01 * right.shear_modulus, [s])
    assert np.max(np.abs(_residual(right, X, Y, 0.9))) <= 1e-6 * _scale(EX)
    assert np.max(np.abs(_residual(stiff, X, Y, 0.9))) >= 1e-3 * _scale(EX)

    class SlowP(modes.ElasticModes):
        def omega(self, mode):
            return self.c_shear * math.hypot(mode.k, mode.l)

    slow = SlowP(EX.density, EX.bulk_modulus, EX.shear_modulus, [p])
    assert np.max(np.abs(_residual(slow, X, Y, 0.9))) >= 1e-2 * _scale(EX)
    # An S-mode shape with the P mode's wavenumbers is a solution (it is an S mode).
    swapped = modes.ElasticModes(EX.density, EX.bulk_modulus, EX.shear_modulus,
                                 [modes.Mode("S", p.k, p.l, p.velocity)])
    assert np.max(np.abs(_residual(swapped, X, Y, 0.9))) <= 1e-6 * _scale(EX)


def test_mode_kinds():
    """P mode curl-free, S mode divergence-free (from the finite-difference strain)."""
    d = 1e-5
    for m in EX.modes:
        one = modes.ElasticModes(EX.density, EX.bulk_modulus, EX.shear_modulus, [m])
        u = lambda a, b: one.displacement(a, b, 0.5)
        dux = (u(X + d, Y) - u(X - d, Y)) / (2 * d)
        duy = (u(X, Y + d) - u(X, Y - d)) / (2 * d)
        curl, div = dux[:, 1] - duy[:, 0], dux[:, 0] + duy[:, 1]
        size = np.max(np.abs(dux)) + np.max(np.abs(duy))
        if m.kind == "P":
            assert np.max(np.abs(curl)) <= 1e-8 * size and np.max(np.abs(div)) >= 0.1 * size
        else:
            assert np.max(np.abs(div)) <= 1e-8 * size and np.max(np.abs(curl)) >= 0.1 * size


def test_free_slip_walls():
    """Zero normal displacement and zero shear traction on the four sides, at any time."""
    s = np.linspace(0.0, 1.0, 33)
    zero, one = np.zeros_like(s), np.ones_like(s)
    for t in TIMES[1:]:
        amp = EX.modes[0].velocity
        for x, y, axis in ((zero, s, 0), (one, s, 0), (s, zero, 1), (s, one, 1)):
            assert np.max(np.abs(EX.displacement(x, y, t)[:, axis])) <= 1e-15
            assert np.max(np.abs(EX.velocity(x, y, t)[:, axis])) <= 1e-15
            assert np.max(np.abs(EX.stress(x, y, t)["sigma_xy"])) <= 1e-14 * amp


def test_start_state_and_energy():
    """t = 0: no displacement or stress; kinetic + elastic energy constant in time."""
    assert np.max(np.abs(EX.displacement(X, Y, 0.0))) == 0.0
    st = EX.stress(X, Y, 0.0)
    assert max(np.max(np.abs(v)) for v in st.values()) == 0.0
    e0 = EX.kinetic_energy(0.0) + EX.elastic_energy(0.0)
    assert EX.elastic_energy(0.0) == 0.0 and e0 > 0.0
    for t in (0.2, 0.7, 1.24, 3.0):
        e = EX.kinetic_energy(t) + EX.elastic_energy(t)
        assert abs(e / e0 - 1.0) <= 1e-12, (t, e / e0 - 1.0)
    # Plane strain: sigma_tt = lambda tr(eps), S traceless in 3D.
    st = EX.stress(X, Y, 0.9)
    e = EX.strain(X, Y, 0.9)
    lam = EX.bulk_modulus - 2.0 * EX.shear_modulus / 3.0
    sigma_tt = st["s_tt"] - st["pressure"]
    assert np.max(np.abs(sigma_tt - lam * (e["xx"] + e["yy"]))) <= 1e-14


def test_initial_state_file(tmp_path):
    import h5py
    n = 8
    path = tmp_path / "state.h5"
    count = modes.write_initial_state(path, EX, n)
    assert count == 4 * n * n
    with h5py.File(path, "r") as f:
        pos, vel, ids = f["position"][()], f["velocity"][()], f["id"][()]
        assert abs(f["mass"][()].sum() - EX.density) <= 1e-14
        assert np.allclose(f["volume"][()], (0.5 / n) ** 2, rtol=0, atol=0)
        assert np.all(f["domain_half_width"][()] == 0.25 / n)
        assert np.all(f["stress_deviator"][()] == 0.0)
        assert float(f.attrs["time"]) == 0.0
    assert np.array_equal(modes.labels(n, ids), pos)
    assert np.array_equal(vel, EX.velocity(pos[:, 0], pos[:, 1], 0.0))
