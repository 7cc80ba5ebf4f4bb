"""The DE bearing station of motor 1 (docs/model.md §1.1, §2.9, §5.3): where the bearing's outer ring
is (the seat body or the housing point), the end-shield seat's spring and loss-factor ladder, and the
ring kinematics handed to the bearing kernels of :mod:`simulator.core.bearing`.
"""
from __future__ import annotations

from racewave.simulator.core.bearing import K_BETA, K_BETADOT, K_THETA, K_THETADOT, K_X, K_XDOT, K_Z, K_ZDOT
from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.laws import _point_disp, _add_point_force
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SZ, SRX, SRY, SRZ, B_HOUSING, B_ROTOR, B_SEAT, P_OMR, P_YDE, P_SEAT_ON, P_KSEAT, P_SEAT_NL, P_LAD,
    I_OFF_LAD,
)


@njit
def de_outer_ring(X, par):
    """Displacement (x, z) [m] of the DE bearing's outer ring of motor 1: the seat body when the end-shield
    seat is on, else the housing point on the rotor axis at ``y_DE`` (roll and yaw included, docs/model.md §1.1)."""
    if par[P_SEAT_ON] > 0.5:
        o = NSLOT * B_SEAT
        return X[o + SX], X[o + SZ]
    u = _point_disp(X, B_HOUSING, 0.0, par[P_YDE], 0.0)
    return u[0], u[2]


@njit
def seat_relative(X, par):
    """Seat minus housing point at ``y_DE`` (x, z) [m]: the end shield's deflection (0 when the seat is off)."""
    if par[P_SEAT_ON] < 0.5:
        return 0.0, 0.0
    o = NSLOT * B_SEAT
    u = _point_disp(X, B_HOUSING, 0.0, par[P_YDE], 0.0)
    return X[o + SX] - u[0], X[o + SZ] - u[2]


@njit
def seat_forces(X, par, ix, F):
    """End-shield forces between the DE seat and the housing point at ``y_DE``: the static spring ``k_s`` and
    the loss-factor ladder ``Σ Δk_i (d − q_i)`` (Maxwell elements whose internal displacements ``q_i`` sit in
    ``X[ix[I_OFF_LAD]:]``); ``d`` = seat − housing point. Returns the force on the seat (x, z) [N]."""
    dx, dz = seat_relative(X, par)
    fx = -par[P_KSEAT] * dx
    fz = -par[P_KSEAT] * dz
    nl = int(par[P_SEAT_NL])
    off = ix[I_OFF_LAD]
    for i in range(nl):
        dk = par[P_LAD + 3 * i]
        fx -= dk * (dx - X[off + i])
        fz -= dk * (dz - X[off + nl + i])
    o = NSLOT * B_SEAT
    F[o + SX] += fx
    F[o + SZ] += fz
    _add_point_force(F, B_HOUSING, 0.0, par[P_YDE], 0.0, -fx, 0.0, -fz)
    return fx, fz


@njit
def update_ladder(X, par, ix, dx0, dz0, dx1, dz1):
    """Advance the ladder's internal displacements over one step, exactly for a deflection linear in time
    from ``(dx0, dz0)`` to ``(dx1, dz1)``: ``q̇_i = ω_i (d − q_i)`` gives
    ``q⁺ = e q + (1 − e) d₀ + g (d₁ − d₀)``, ``e = e^{−ω_i Δt}``, ``g = 1 − (1 − e)/(ω_i Δt)``
    (unconditionally stable, second order in the deflection's curvature)."""
    nl = int(par[P_SEAT_NL])
    off = ix[I_OFF_LAD]
    for i in range(nl):
        e = par[P_LAD + 3 * i + 1]
        g = par[P_LAD + 3 * i + 2]
        X[off + i] = e * X[off + i] + (1.0 - e) * dx0 + g * (dx1 - dx0)
        X[off + nl + i] = e * X[off + nl + i] + (1.0 - e) * dz0 + g * (dz1 - dz0)


@njit
def de_kinematics(X, V, t, par, kin):
    """Ring kinematics of the DE bearing of motor 1 (layout ``K_*`` of :mod:`simulator.core.bearing`).

    ``(X, Z)``: rotor-axis point at ``y_DE`` minus the outer ring (:func:`de_outer_ring`: the seat body, or the
    housing point at ``y_DE`` with the housing's roll and yaw); ``θ`` absolute rotor angle ``Ω_r t + θ̃``;
    ``β`` housing pitch (the end shield is rigid in rotation).
    """
    orr = NSLOT * B_ROTOR
    oh = NSLOT * B_HOUSING
    y = par[P_YDE]
    ox, oz = de_outer_ring(X, par)
    vx, vz = de_outer_ring(V, par)
    kin[K_X] = X[orr + SX] - X[orr + SRZ] * y - ox
    kin[K_Z] = X[orr + SZ] + X[orr + SRX] * y - oz
    kin[K_XDOT] = V[orr + SX] - V[orr + SRZ] * y - vx
    kin[K_ZDOT] = V[orr + SZ] + V[orr + SRX] * y - vz
    kin[K_THETA] = par[P_OMR] * t + X[orr + SRY]
    kin[K_THETADOT] = par[P_OMR] + V[orr + SRY]
    kin[K_BETA] = X[oh + SRY]
    kin[K_BETADOT] = V[oh + SRY]
