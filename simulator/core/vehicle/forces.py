"""All generalized forces of the vehicle–track system at one instant and the accelerations
``A = M⁻¹(F + gravity)`` (docs/model.md §1, §2): the bodies, the track window, the wheel–rail contacts,
the seat and the detailed DE bearing's resultants.
"""
from __future__ import annotations

from racewave.simulator.core.bearing import (
    R_FX_HOUSING, R_FX_ROTOR, R_FZ_HOUSING, R_FZ_ROTOR, R_T_HOUSING, R_T_ROTOR,
)
from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.bodies import bushing_forces, motor_forces, lumped_bearing_force
from racewave.simulator.core.vehicle.de_station import seat_forces
from racewave.simulator.core.vehicle.laws import _add_point_force
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SZ, SRY, B_HOUSING, B_ROTOR, B_SEAT, N_VEH, P_YDE, P_SEAT_ON, I_OFF_RAIL, I_OFF_SLP, I_OFF_BAL,
    I_NLB, I_DE_LUMPED, C_DE_FX, C_DE_FZ,
)
from racewave.simulator.core.vehicle.track import rail_window, track_forces, wheel_rail_forces


@njit
def vehicle_track_forces(t, X, V, A_old, F, par, ix, el, lb, mot, whl, mesh_coef, eta, ch, sc):
    """All generalized forces (not yet divided by mass) at time ``t``; fills ``F`` and channels ``ch``.

    Gravity is added by the caller through ``gvec``.  Track DOFs outside the window are left untouched.
    ``sc`` is scratch of length ≥ 24.
    """
    bushing_forces(X, V, F, ix, el)
    motor_forces(t, X, V, A_old, F, par, mot, mesh_coef, ch)

    # --- lumped bearings (§2.9)
    for k in range(ix[I_NLB]):
        fxh, fzh = lumped_bearing_force(X, V, lb[k], t, par, F, sc)
        if k == 0 and ix[I_DE_LUMPED] == 1:
            ch[C_DE_FX] = fxh
            ch[C_DE_FZ] = fzh

    i_lo, i_hi, k_lo, k_hi = rail_window(t, par, ix, whl)
    track_forces(X, V, F, par, ix, i_lo, i_hi, k_lo, k_hi)
    wheel_rail_forces(t, X, V, F, par, ix, whl, eta, ch)
    return i_lo, i_hi, k_lo, k_hi


@njit
def accelerations(t, X, V, A, A_old, F, invm, gvec, par, ix, el, lb, mot, whl, mesh_coef, eta, ch, sc,
                  de):
    """``A = M⁻¹(F(t, X, V) + gravity)`` for the vehicle and the track window; returns the window.

    ``de`` (length ``N_OUT``, layout of :mod:`simulator.core.bearing` resultants) is the detailed DE bearing
    of motor 1, added when ``ix[I_DE_LUMPED] == 0`` at the DE station ``par[P_YDE]``.
    """
    F[:N_VEH] = gvec[:N_VEH]
    i_lo, i_hi, k_lo, k_hi = vehicle_track_forces(t, X, V, A_old, F, par, ix, el, lb, mot, whl,
                                                  mesh_coef, eta, ch, sc)
    if par[P_SEAT_ON] > 0.5:
        seat_forces(X, par, ix, F)
    if ix[I_DE_LUMPED] == 0:
        y = par[P_YDE]
        _add_point_force(F, B_ROTOR, 0.0, y, 0.0, de[R_FX_ROTOR], 0.0, de[R_FZ_ROTOR])
        F[NSLOT * B_ROTOR + SRY] += de[R_T_ROTOR]
        if par[P_SEAT_ON] > 0.5:  # the outer ring's force on the seat; its friction torque on the housing
            F[NSLOT * B_SEAT + SX] += de[R_FX_HOUSING]
            F[NSLOT * B_SEAT + SZ] += de[R_FZ_HOUSING]
        else:
            _add_point_force(F, B_HOUSING, 0.0, y, 0.0, de[R_FX_HOUSING], 0.0, de[R_FZ_HOUSING])
        F[NSLOT * B_HOUSING + SRY] += de[R_T_HOUSING]
        ch[C_DE_FX] = de[R_FX_HOUSING]
        ch[C_DE_FZ] = de[R_FZ_HOUSING]
    _scale(A, F, invm, 0, N_VEH)
    orl = ix[I_OFF_RAIL]
    _scale(A, F, invm, orl + 2 * i_lo, orl + 2 * i_hi + 2)
    _scale(A, F, invm, ix[I_OFF_SLP] + k_lo, ix[I_OFF_SLP] + k_hi + 1)
    _scale(A, F, invm, ix[I_OFF_BAL] + k_lo, ix[I_OFF_BAL] + k_hi + 1)
    return i_lo, i_hi, k_lo, k_hi


@njit
def _scale(A, F, invm, lo, hi):
    """``A = F M⁻¹`` on ``[lo, hi)`` (views indexed from 0: vectorised, see zhai_predict_range)."""
    a = A[lo:hi]
    f = F[lo:hi]
    im = invm[lo:hi]
    for i in range(a.size):
        a[i] = f[i] * im[i]
