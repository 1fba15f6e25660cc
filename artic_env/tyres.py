"""Tyre force models: pure functions of slip, normal load and road friction.

Slip is written in *theoretical* form, with the wheel's circumferential speed as denominator,
regularised at low speed (``v_low``) so that a locked wheel at standstill has finite slip:

    D = max(|omega R|, v_low),  sigma_x = (omega R - u_w) / D,  sigma_y = v_w / D

where (u_w, v_w) is the contact-point velocity in the wheel frame (x along the wheel, y left).

Reversing needs nothing special: the denominator is a magnitude, never a signed speed clamped from below,
so (u_w, v_w, omega) -> (-u_w, v_w, -omega) gives (-sigma_x, sigma_y) and the forces (-F_x, F_y): a braked
wheel rolling backwards pushes forward, the lateral force opposes the lateral sliding in either direction
of travel (tests/test_reverse.py checks this and the mirrored wheel-spin update).

``brush`` (default): the combined-slip brush model in Dugoff's form, which is Fancher's model of
seed 001 (eqs 24-27) with a single adhesion fraction taken from the resultant slip, so the force
stays on the friction circle:

    S = sqrt((C_s sigma_x)^2 + (C_a sigma_y)^2),  lambda = mu F_z / (2 S)
    f = lambda (2 - lambda) if lambda < 1 else 1
    F_x = C_s sigma_x f,  F_y = -C_a sigma_y f,  with C_s = c_s F_z, C_a = c_a F_z.

With braking slip s = 1 - omega R / u these are exactly Dugoff's lambda = mu F_z (1 - s) /
(2 sqrt((C_s s)^2 + (C_a tan a)^2)), F_x = C_s s/(1 - s) f, F_y = C_a tan(a)/(1 - s) f, and
|F| = mu F_z (1 - lambda/2) <= mu F_z. A locked wheel (sigma_x -> -inf) gives all its friction to
the longitudinal direction and loses its lateral force: the mechanism of jack-knife and trailer swing.

``linear`` (seed 000): F = -C sigma, the vector scaled back onto the friction circle |F| <= mu F_z.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

BRUSH = 0
LINEAR = 1


@njit(cache=True, inline="always", error_model="numpy")
def tyre_force(model, sx, sy, fz, mu, cs, ca):
    """Tyre forces (F_x, F_y) in the wheel frame for theoretical slips (sx, sy)."""
    if fz <= 0.0:
        return 0.0, 0.0
    fx = cs * fz * sx
    fy = -ca * fz * sy
    n = math.sqrt(fx * fx + fy * fy)
    if model == BRUSH:
        if n > 1e-12:
            lam = mu * fz / (2.0 * n)
            if lam < 1.0:
                f = lam * (2.0 - lam)
                fx *= f
                fy *= f
    else:
        lim = mu * fz
        if n > lim:
            fx *= lim / n
            fy *= lim / n
    return fx, fy


@njit(cache=True, inline="always", error_model="numpy")
def linear_limit(model, mu, fz):
    """The force magnitude up to which :func:`tyre_force` is exactly linear in the slips
    (F_x = c_s F_z sigma_x, F_y = -c_a F_z sigma_y): mu F_z / 2 for the brush model (adhesion fraction
    lambda >= 1), mu F_z for the linear model."""
    return 0.5 * mu * fz if model == BRUSH else mu * fz


@njit(cache=True, inline="always", error_model="numpy")
def wheel_slips(uw, vw, omega, radius, v_low):
    """Theoretical slips (sigma_x, sigma_y) with the low-speed regularised denominator."""
    wr = omega * radius
    d = max(abs(wr), v_low)
    return (wr - uw) / d, vw / d


def tyre_forces(model: str | int, sx, sy, fz, mu, cs, ca):
    """Vectorised convenience wrapper (numpy arrays of any shape) around :func:`tyre_force`."""
    m = {"brush": BRUSH, "fancher": BRUSH, "linear": LINEAR}.get(model, model)
    sx, sy, fz, mu, cs, ca = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (sx, sy, fz, mu, cs, ca)))
    fx = np.empty(sx.shape)
    fy = np.empty(sx.shape)
    for idx in np.ndindex(sx.shape):
        fx[idx], fy[idx] = tyre_force(m, sx[idx], sy[idx], fz[idx], mu[idx], cs[idx], ca[idx])
    return fx, fy
