"""Unit tests of the manufactured solution (verification/exact/manufactured.py).

A manufactured solution has no published table; what makes it trustworthy is that its closed
forms satisfy the equations it claims to, checked here by finite differences of the map alone
(never of the closed-form derivatives): mass (rho J = rho0 with J from the differenced map),
momentum with the source (g = Du/Dt + grad p / rho, acceleration and pressure gradient both
differenced), energy (De/Dt = -p div u / rho, div u = (DJ/Dt) / J), the boundary conditions,
the start at rest, and the inversion of the map.
"""

import numpy as np
import pytest

from verification.exact.base import UnknownParameterError
from verification.exact.manufactured import ManufacturedWave

GEOMETRIES = ("planar", "axisymmetric")
# Labels in the bulk, near the walls and next to the axis (where y / Y is evaluated by a series).
LABELS = np.array([[0.3, 0.4], [0.52, 4e-3], [0.52, 5e-4], [0.1, 0.9], [0.77, 0.06], [0.95, 0.5]])


def _wave(geometry, amplitude=0.05):
    # A large amplitude, so that the nonlinear parts of the source are exercised.
    return ManufacturedWave(amplitude=amplitude, geometry=geometry)


def _fd_jacobian_matrix(ex, X, Y, t, d=1e-5):
    """F = dx/dX by central differences of the map, shape (..., 2, 2)."""
    xp, yp = ex.map(X + d, Y, t)
    xm, ym = ex.map(X - d, Y, t)
    xq, yq = ex.map(X, Y + d, t)
    xr, yr = ex.map(X, Y - d, t)
    return np.stack([np.stack([(xp - xm) / (2 * d), (xq - xr) / (2 * d)], -1),
                     np.stack([(yp - ym) / (2 * d), (yq - yr) / (2 * d)], -1)], -2)


def _fd_J(ex, X, Y, t):
    J = np.linalg.det(_fd_jacobian_matrix(ex, X, Y, t))
    if ex.axisymmetric:
        J = J * ex.map(X, Y, t)[1] / Y
    return J


def test_rejects_unknown_and_bad_parameters():
    with pytest.raises(UnknownParameterError, match="amplitud"):
        ManufacturedWave(amplitud=1e-3)
    with pytest.raises(ValueError, match="geometry"):
        ManufacturedWave(geometry="spherical")
    with pytest.raises(ValueError, match="gamma"):
        ManufacturedWave(gamma=1.0)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_starts_as_a_uniform_gas_at_rest(geometry):
    ex = _wave(geometry)
    X, Y = LABELS.T
    s = ex.lagrangian(X, Y, 0.0)
    assert np.all(s["jacobian"] == 1.0)
    assert np.all(s["velocity"] == 0.0)
    assert np.allclose(s["position"], LABELS, rtol=0, atol=0)
    assert np.allclose(s["pressure"], 1.0, rtol=1e-15)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_mass_rho_times_differenced_jacobian_is_rho0(geometry):
    ex = _wave(geometry)
    X, Y = LABELS.T
    for t in (0.1, 0.3, 0.5):
        s = ex.lagrangian(X, Y, t)
        assert np.allclose(s["density"] * _fd_J(ex, X, Y, t), ex.density, rtol=1e-9, atol=0)
        assert np.abs(s["jacobian"] - 1.0).max() > 1e-2  # the test is not vacuous


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_source_balances_momentum_by_finite_differences(geometry):
    ex = _wave(geometry)
    X, Y = LABELS.T
    t, dt, d = 0.3, 1e-4, 1e-5
    # Du/Dt from the positions alone (second difference in time at fixed label).
    x0, x1, x2 = (np.stack(ex.map(X, Y, tt), -1) for tt in (t - dt, t, t + dt))
    accel = (x2 - 2 * x1 + x0) / dt ** 2
    # grad_x p = F^{-T} grad_X p, both differenced.
    p = lambda XX, YY: ex.lagrangian(XX, YY, t)["pressure"]
    grad_X = np.stack([(p(X + d, Y) - p(X - d, Y)) / (2 * d), (p(X, Y + d) - p(X, Y - d)) / (2 * d)], -1)
    F = _fd_jacobian_matrix(ex, X, Y, t)
    grad_x = np.linalg.solve(np.swapaxes(F, -1, -2), grad_X[..., None])[..., 0]
    rho = ex.lagrangian(X, Y, t)["density"]
    g_fd = accel + grad_x / rho[:, None]
    g = np.stack(ex.acceleration(X, Y, t), -1)
    scale = np.abs(g).max()
    assert scale > 0.1
    # Second differences in time carry round-off ~1e-16 / dt^2 ~ 1e-8 of x ~ 1.
    assert np.allclose(g, g_fd, rtol=0, atol=1e-6 * scale), np.abs(g - g_fd).max()


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_energy_equation_holds_without_a_source(geometry):
    ex = _wave(geometry)
    X, Y = LABELS.T
    t, dt = 0.3, 1e-5
    e = lambda tt: ex.lagrangian(X, Y, tt)["specific_internal_energy"]
    de = (e(t + dt) - e(t - dt)) / (2 * dt)
    # div u = (DJ/Dt) / J from the differenced map.
    div = (_fd_J(ex, X, Y, t + dt) - _fd_J(ex, X, Y, t - dt)) / (2 * dt) / _fd_J(ex, X, Y, t)
    s = ex.lagrangian(X, Y, t)
    rhs = -s["pressure"] * div / s["density"]
    assert np.abs(rhs).max() > 0.1
    assert np.allclose(de, rhs, rtol=0, atol=1e-6), np.abs(de - rhs).max()


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_walls_and_axis_see_no_normal_displacement(geometry):
    ex = _wave(geometry)
    s = np.linspace(0, 1, 7)
    for t in (0.2, 0.4):
        assert np.allclose(ex.map(np.zeros(7), s, t)[0], 0.0, atol=1e-17)
        assert np.allclose(ex.map(np.ones(7), s, t)[0], 1.0, atol=1e-15)
        assert np.allclose(ex.map(s, np.zeros(7), t)[1], 0.0, atol=1e-17)
        assert np.allclose(ex.map(s, np.ones(7), t)[1], 1.0, atol=1e-15)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_eulerian_view_inverts_the_map(geometry):
    ex = _wave(geometry)
    X, Y = LABELS.T
    t = 0.37
    x, y = ex.map(X, Y, t)
    X2, Y2 = ex.label_of(x, y, t)
    assert np.allclose(X2, X, atol=1e-14) and np.allclose(Y2, Y, atol=1e-14)
    fields = ex.evaluate(np.stack([x, y], -1), t)
    assert np.allclose(fields["velocity"], ex.lagrangian(X, Y, t)["velocity"], atol=1e-15)


def test_integrals_match_a_brute_force_sum():
    ex = _wave("axisymmetric", amplitude=0.02)
    t = 0.3
    n = 400
    c = (np.arange(n) + 0.5) / n
    XX, YY = np.meshgrid(c, c, indexing="ij")
    s = ex.lagrangian(XX, YY, t)
    w = 2 * np.pi * YY / n ** 2
    ke = np.sum(w * 0.5 * ex.density * np.sum(s["velocity"] ** 2, -1))
    ie = np.sum(w * ex.density * s["specific_internal_energy"])
    # The midpoint sum is second order: at n = 400 it agrees to ~1e-5 relative.
    assert ex.kinetic_energy(t) == pytest.approx(ke, rel=2e-5)
    assert ex.internal_energy(t) == pytest.approx(ie, rel=2e-5)
