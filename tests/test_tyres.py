"""Tyre models: linear range, friction circle, locked-wheel behaviour, equivalence with Dugoff's form."""
import numpy as np
import pytest

from artic_env.tyres import tyre_forces


def test_linear_range_gives_cornering_stiffness():
    fz, ca, cs = 30000.0, 6.0, 8.0
    fx, fy = tyre_forces("brush", 0.0, 0.002, fz, 0.8, cs, ca)
    assert fy == pytest.approx(-ca * fz * 0.002, rel=1e-12)
    fx, fy = tyre_forces("brush", -0.003, 0.0, fz, 0.8, cs, ca)
    assert fx == pytest.approx(-cs * fz * 0.003, rel=1e-12)


@pytest.mark.parametrize("model", ["brush", "linear"])
def test_friction_circle_is_never_exceeded(model, rng):
    n = 20000
    sx = rng.normal(0, 2, n) * rng.choice([1e-3, 1e-1, 10.0], n)
    sy = rng.normal(0, 2, n) * rng.choice([1e-3, 1e-1, 10.0], n)
    fz = rng.uniform(0, 60000, n)
    mu = rng.uniform(0.1, 0.9, n)
    fx, fy = tyre_forces(model, sx, sy, fz, mu, 8.0, 6.0)
    assert (np.hypot(fx, fy) <= mu * fz * (1 + 1e-12)).all()
    big = np.hypot(sx, sy) > 50
    assert np.hypot(fx, fy)[big] == pytest.approx(mu[big] * fz[big], rel=0.02)


def test_locked_wheel_loses_lateral_force():
    fz, mu = 30000.0, 0.8
    _, fy_rolling = tyre_forces("brush", 0.0, np.tan(np.radians(4)), fz, mu, 8.0, 6.0)
    # locked at 20 m/s: omega R = 0, the regularised denominator is v_low = 1 m/s
    fx, fy_locked = tyre_forces("brush", -20.0, 20.0 * np.tan(np.radians(4)), fz, mu, 8.0, 6.0)
    assert abs(fy_locked) < 0.1 * abs(fy_rolling)
    assert fx == pytest.approx(-mu * fz, rel=0.01)


def test_brush_equals_dugoff_reference_form(rng):
    """docs/references.md: lambda = mu Fz (1 - s) / (2 sqrt((Cs s)^2 + (Ca tan a)^2)), f = lambda (2 - lambda)
    below 1, Fx = Cs s/(1 - s) f, Fy = Ca tan(a)/(1 - s) f, with braking slip s = 1 - omega R / u."""
    n = 2000
    u = rng.uniform(2, 30, n)
    wr = u * rng.uniform(0.05, 1.0, n)  # braking
    alpha = rng.uniform(-0.3, 0.3, n)
    fz, mu, Cs, Ca = 25000.0, 0.7, 8.0 * 25000.0, 6.0 * 25000.0
    s = 1 - wr / u
    lam = mu * fz * (1 - s) / (2 * np.sqrt((Cs * s) ** 2 + (Ca * np.tan(alpha)) ** 2))
    f = np.where(lam < 1, lam * (2 - lam), 1.0)
    fx_ref = -Cs * s / (1 - s) * f  # braking force opposes travel
    fy_ref = -Ca * np.tan(alpha) / (1 - s) * f  # opposes the lateral slip
    v = u * np.tan(alpha)
    fx, fy = tyre_forces("brush", (wr - u) / wr, v / wr, fz, mu, 8.0, 6.0)
    np.testing.assert_allclose(fx, fx_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(fy, fy_ref, rtol=1e-9, atol=1e-6)
