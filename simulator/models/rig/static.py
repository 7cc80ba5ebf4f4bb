"""Static equilibrium of the rig's rotor on its two bearings with the rollers at their kinematic positions
(docs/model.md §5.4 item 1), by a damped Newton iteration.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.diagnostics.errors import InputError
from racewave.simulator.models.rig.config import RigModel


def _kinematics(x, z, shaft_hz):
    from racewave.simulator.core import bearing as cb

    kin = np.zeros(cb.N_KIN)
    kin[cb.K_X] = x
    kin[cb.K_Z] = z
    kin[cb.K_THETADOT] = 2.0 * math.pi * shaft_hz
    return kin


def static_equilibrium(rig: RigModel) -> dict:
    """Static equilibrium of the rotor with the rollers at their kinematic positions (docs/model.md §5.4 item 1).

    Solves ``F_DE(X, Z) + F_NDE(X, Z) + P = 0`` for the relative displacement (X, Z) [m] by a damped Newton
    iteration (forward-difference Jacobian, to a residual below 1e-12 of the load). Returns ``x_m, z_m`` (relative), ``de_force_n`` (magnitude of the DE resultant
    on the rotor), ``q_max_n`` (largest DE roller load), ``n_in_n`` (all DE roller loads), ``bearing_state``
    (initialised DE state at the solution).
    """
    from racewave.simulator.core import bearing as cb
    from racewave.simulator.core import rig as kr

    fpar, ipar = rig.bearing.pack()
    gpar = rig.pack()
    nz = rig.bearing.n_rollers
    state = np.zeros(cb.state_size(nz))
    out = np.zeros(cb.N_OUT)
    lump = np.zeros(4)
    n_in = np.zeros(nz)
    load = np.array([gpar[kr.G_LOAD_X], gpar[kr.G_LOAD_Z]])
    scale = max(rig.radial_load_n, 1.0)

    def residual(u):
        kin = _kinematics(u[0] * 1e-6, u[1] * 1e-6, rig.shaft_hz)
        cb.initialize_bearing_state(kin, fpar, ipar, state)
        cb.bearing_resultants(state, kin, fpar, ipar, out, n_in)
        cb.lumped_bearing_force(kin, fpar, ipar, lump)
        return np.array([out[cb.R_FX_ROTOR] + lump[0] + load[0], out[cb.R_FZ_ROTOR] + lump[1] + load[1]]) / scale

    # start from the Stribeck estimate of the approach (µm) along the load
    stribeck = 4.37 if rig.bearing.is_ball else 4.08
    q0 = stribeck * 0.5 * max(rig.radial_load_n, 1.0) / nz
    inv_n = 2.0 / 3.0 if rig.bearing.is_ball else 0.9  # 1/n of the contact law (the start value only)
    d0 = (q0 / rig.bearing.k_equivalent) ** inv_n / rig.bearing.cos_alpha * 1e6 \
        + 0.5 * max(rig.bearing.clearance, 0.0) * 1e6
    u0 = d0 * load / max(np.hypot(*load), 1e-9) if rig.radial_load_n > 0 else np.zeros(2)
    u, norm = _newton_2d(residual, u0)
    if not np.all(np.isfinite(u)) or not norm <= 1e-8:
        raise InputError(f"no static equilibrium of the rig found (residual {norm:.3g} of the load)")
    x, z = u * 1e-6
    kin = _kinematics(x, z, rig.shaft_hz)
    cb.initialize_bearing_state(kin, fpar, ipar, state)
    cb.bearing_resultants(state, kin, fpar, ipar, out, n_in)
    return {
        "x_m": float(x), "z_m": float(z),
        "de_force_n": float(math.hypot(out[cb.R_FX_ROTOR], out[cb.R_FZ_ROTOR])),
        "q_max_n": float(n_in.max()), "n_in_n": n_in.copy(), "bearing_state": state.copy(),
    }


def _newton_2d(residual, u0, tol=1e-13, max_iter=100):
    """Damped Newton for a 2-vector ``residual(u) = 0`` (forward-difference Jacobian; each step halved until the
    max-norm decreases). Returns ``(u, max |residual(u)|)``."""
    u = np.asarray(u0, dtype=float).copy()
    r = residual(u)
    norm = float(np.max(np.abs(r)))
    for _ in range(max_iter):
        if norm < tol:
            break
        J = np.empty((2, 2))
        for j in range(2):
            h = 1e-7 * max(1.0, abs(u[j]))
            up = u.copy()
            up[j] += h
            J[:, j] = (residual(up) - r) / h
        det = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
        if det == 0.0 or not np.isfinite(det):
            step = -np.linalg.lstsq(J, r, rcond=None)[0]
        else:
            step = -np.array([J[1, 1] * r[0] - J[0, 1] * r[1], J[0, 0] * r[1] - J[1, 0] * r[0]]) / det
        lam = 1.0
        for _k in range(40):
            un = u + lam * step
            rn = residual(un)
            nn = float(np.max(np.abs(rn)))
            if nn < norm:
                break
            lam *= 0.5
        else:
            break  # no decrease along the step: the residual is at its floor
        u, r, norm = un, rn, nn
    return u, norm
