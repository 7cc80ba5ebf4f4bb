"""Small force laws and point kinematics of the vehicle (docs/model.md §1.1, §2.2–§2.5), each testable on
its own: Hertz normal force, Kalker/Shen–Hedrick–Elkins creep, the TVMS Fourier series, the torque ramp,
the small-rotation displacement of a body point and the generalized forces of a point force.
"""
from __future__ import annotations

import math

from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SY, SZ, SRX, SRY, SRZ, P_TORQUE, P_RAMP, P_T0, P_TORQUE0,
)


@njit
def hertz_force(compression, g_hertz):
    """Hertz wheel–rail normal force per wheel ``P = (δ/G)^{3/2}`` [N], 0 if ``δ ≤ 0`` (docs/model.md §2.2)."""
    if compression <= 0.0:
        return 0.0
    return (compression / g_hertz) ** 1.5


@njit
def creep_force(creepage, normal_force, f11_ref, p_ref, mu):
    """Longitudinal creep force per wheel [N] (docs/model.md §2.3).

    Kalker linear ``F = −f11 ξ`` with ``f11 ∝ a b ∝ P^{2/3}`` scaled from ``f11_ref`` at ``p_ref``,
    saturated by Shen–Hedrick–Elkins: ``β = |F|/(μN)``, ``F' = μN(β − β²/3 + β³/27)`` for ``β ≤ 3``,
    else ``μN``.
    """
    if normal_force <= 0.0:
        return 0.0
    f11 = f11_ref * (normal_force / p_ref) ** (2.0 / 3.0)
    f_lin = -f11 * creepage
    lim = mu * normal_force
    mag = abs(f_lin)
    if mag <= 0.0:
        return 0.0
    beta = mag / lim
    if beta <= 3.0:
        f_sat = lim * (beta - beta * beta / 3.0 + beta * beta * beta / 27.0)
    else:
        f_sat = lim
    return f_lin * f_sat / mag


@njit
def mesh_stiffness(u, k_bar, eps, coef):
    """TVMS Fourier series ``k(u) = k̄ + Σ_h c_h cos(2πh(u − (ε−1)/2))`` [N/m] (docs/model.md §2.4).

    ``coef[h−1] = 2(k_d − k_s) sin(πh(ε−1))/(πh)``; ``u`` is the mesh phase in cycles.
    """
    k = k_bar
    arg = 2.0 * math.pi * (u - 0.5 * (eps - 1.0))
    c1 = math.cos(arg)
    s1 = math.sin(arg)
    ch = c1
    sh = s1
    for h in range(coef.size):
        k += coef[h] * ch
        ch, sh = ch * c1 - sh * s1, sh * c1 + ch * s1
    return k


@njit
def mesh_stiffness_cs(u, k_bar, eps, ca, cb):
    """TVMS ``k(u) = k̄ + Σ_h a_h cos(2πhv) + b_h sin(2πhv)``, ``v = u − (ε−1)/2`` [N/m] (docs/model.md §2.4).

    ``ca``, ``cb`` the cosine and sine coefficients of :func:`simulator.models.locomotive.gear.tvms_coefficients`
    (``cb = 0``: the rectangular wave of :func:`mesh_stiffness`, to the last bit); ``u`` the mesh phase in cycles.
    """
    k = k_bar
    arg = 2.0 * math.pi * (u - 0.5 * (eps - 1.0))
    c1 = math.cos(arg)
    s1 = math.sin(arg)
    ch = c1
    sh = s1
    for h in range(ca.size):
        k += ca[h] * ch + cb[h] * sh
        ch, sh = ch * c1 - sh * s1, sh * c1 + ch * s1
    return k


@njit
def torque_at(t, par):
    """Motor torque [N m] with a linear ramp from ``P_TORQUE0`` at ``P_T0`` over ``P_RAMP`` s (docs/model.md §2.5)."""
    t_full = par[P_TORQUE]
    t_start = par[P_TORQUE0]
    ramp = par[P_RAMP]
    if ramp <= 0.0:
        return t_full
    r = (t - par[P_T0]) / ramp
    if r <= 0.0:
        return t_start
    if r >= 1.0:
        return t_full
    return t_start + (t_full - t_start) * r


@njit
def _point_disp(X, b, lx, ly, lz):
    """Small-rotation displacement ``(ux, uy, uz)`` of a point at body offset (lx, ly, lz):
    δr = r_b + θ × ℓ (docs/model.md §1.1); the reference body ``b < 0`` does not move."""
    if b < 0:
        return 0.0, 0.0, 0.0
    o = NSLOT * b
    rx = X[o + SRX]
    ry = X[o + SRY]
    rz = X[o + SRZ]
    return (X[o + SX] + ry * lz - rz * ly, X[o + SY] + rz * lx - rx * lz, X[o + SZ] + rx * ly - ry * lx)


@njit
def _add_point_force(F, b, lx, ly, lz, fx, fy, fz):
    """Generalized forces of a point force: F and M = ℓ × F (docs/model.md §1.1)."""
    if b < 0:
        return
    o = NSLOT * b
    F[o + SX] += fx
    F[o + SY] += fy
    F[o + SZ] += fz
    F[o + SRX] += ly * fz - lz * fy
    F[o + SRY] += lz * fx - lx * fz
    F[o + SRZ] += lx * fy - ly * fx
