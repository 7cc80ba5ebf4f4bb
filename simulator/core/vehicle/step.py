"""The time loop of the locomotive (docs/model.md §5.1, §5.3): Zhai's predictor, the DE bearing's sub-steps
and the force evaluation per macro step, and the per-step channel vector.
"""
from __future__ import annotations

import numpy as np

from racewave.simulator.core.bearing import (
    I_N_ROLLERS, K_XDOT, K_ZDOT, N_KIN, N_OUT, P_CENTRIFUGAL, P_M_ROLLER, P_R_M, R_FX_HOUSING, R_FX_ROTOR,
    R_FZ_HOUSING, R_FZ_ROTOR, STATUS_OK, SCHEME_SEMI, advance_bearing_semi_resultants, advance_bearing_work,
    bearing_resultants, rk4_substeps, work_size,
)
from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.de_station import de_kinematics, de_outer_ring, seat_relative, update_ladder
from racewave.simulator.core.vehicle.forces import accelerations
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SZ, SRX, SRY, SRZ, B_CAR, B_BOGIE, B_WHEEL, B_HOUSING, B_ROTOR, N_VEH, P_DT, P_OMR, P_YDE, P_CDE,
    P_RHO, P_SEAT_ON, P_SEAT_NL, I_OFF_RAIL, I_OFF_SLP, I_OFF_BAL, I_DE_LUMPED, I_BSCHEME, C_HOUS_AX, C_HOUS_AZ,
    C_REL_X, C_REL_Z, C_WS_AX, C_WS_AZ, C_BG_AX, C_BG_AZ, C_CB_AX, C_CB_AZF, C_CB_AZR, C_NIN1, C_NOU1, C_CAGE,
    C_ROT_SPD, C_HOUS_AX2, C_HOUS_AZ2, C_SEAT_AX, C_SEAT_AZ, N_CH,
)
from racewave.simulator.core.vehicle.track import rail_window
from racewave.simulator.core.zhai import zhai_coefficients, zhai_predict_range


@njit
def _store_channels(X, V, A, ch, out, col, par):
    o = NSLOT * B_HOUSING
    ch[C_HOUS_AX] = A[o + SX]
    ch[C_HOUS_AZ] = A[o + SZ]
    o2 = NSLOT * (B_HOUSING + 1)
    ch[C_HOUS_AX2] = A[o2 + SX]
    ch[C_HOUS_AZ2] = A[o2 + SZ]
    ow = NSLOT * B_WHEEL
    ch[C_WS_AX] = A[ow + SX]
    ch[C_WS_AZ] = A[ow + SZ]
    ob = NSLOT * B_BOGIE
    ch[C_BG_AX] = A[ob + SX]
    ch[C_BG_AZ] = A[ob + SZ]
    oc = NSLOT * B_CAR
    ch[C_CB_AX] = A[oc + SX]
    ch[C_ROT_SPD] = par[P_OMR] + V[NSLOT * B_ROTOR + SRY]
    ax, az = de_outer_ring(A, par)  # small rotations: the point acceleration is linear in A like the displacement
    ch[C_SEAT_AX] = ax
    ch[C_SEAT_AZ] = az
    for k in range(N_CH):
        out[col, k] = ch[k]


@njit
def run_chunk(n_steps, step0, X, V, A, A_old, F, invm, gvec, par, ix, el, lb, mot, whl, mesh_coef,
              eta, car_half_base, bstate, bfpar, bipar, n_sub_min, out, stats):
    """Advance ``n_steps`` macro steps from step index ``step0`` (coupling of docs/model.md §5.3).

    Per step: (1) ring kinematics of the DE bearing at ``t_n``; (2) Zhai predictor of all vehicle DOFs
    and the track window; (3) ring kinematics at ``t_{n+1}``; (4) the bearing sub-steps: with
    ``ix[I_BSCHEME] == SCHEME_SEMI`` (default) ``n_sub_min`` linearly implicit ROS2 sub-steps that also
    return the ring resultants (:func:`simulator.core.bearing.advance_bearing_semi_resultants`), else
    ``max(n_sub_min, ceil(Δt λ/ρ))`` RK4 sub-steps, λ from :func:`bearing_stiff_rate`, then the resultants;
    (5) all other forces at ``t_{n+1}``, ``A_{n+1} = M⁻¹F``.  With ``ix[I_DE_LUMPED] == 1`` steps 1, 3, 4 are skipped.
    ``out[j, :]`` receives the channel vector after step ``j``; ``stats[0]`` accumulates the sub-steps,
    ``stats[1]`` the time of a failure.  Returns ``(status, step)``: 0 ok, 1 non-finite vehicle state,
    2 bearing failure.
    """
    dt = par[P_DT]
    ch = np.zeros(N_CH)
    sc = np.zeros(32)
    kin0 = np.zeros(N_KIN)
    kin1 = np.zeros(N_KIN)
    de = np.zeros(N_OUT)
    detailed = ix[I_DE_LUMPED] == 0
    nz = bipar[I_N_ROLLERS]
    n_in = np.zeros(nz)
    bwork = np.zeros(work_size(nz))  # zeros: the semi-implicit step carries data between steps in it
    semi = ix[I_BSCHEME] == SCHEME_SEMI
    cde = par[P_CDE]
    rho = par[P_RHO]
    orl = ix[I_OFF_RAIL]
    ladder = par[P_SEAT_ON] > 0.5 and par[P_SEAT_NL] > 0.5
    for j in range(n_steps):
        n = step0 + j
        t_n = n * dt
        t_next = (n + 1) * dt
        psi = 0.0 if n == 0 else 0.5
        if detailed:
            de_kinematics(X, V, t_n, par, kin0)
        if ladder:
            sdx0, sdz0 = seat_relative(X, par)
        i_lo, i_hi, k_lo, k_hi = rail_window(t_n, par, ix, whl)
        i_lo2, i_hi2, k_lo2, k_hi2 = rail_window(t_next, par, ix, whl)
        c1, c2, d1, d2 = zhai_coefficients(dt, psi, psi)
        zhai_predict_range(X, V, A, A_old, 0, N_VEH, dt, c1, c2, d1, d2)
        zhai_predict_range(X, V, A, A_old, orl + 2 * i_lo, orl + 2 * i_hi2 + 2, dt, c1, c2, d1, d2)
        zhai_predict_range(X, V, A, A_old, ix[I_OFF_SLP] + k_lo, ix[I_OFF_SLP] + k_hi2 + 1, dt, c1, c2, d1, d2)
        zhai_predict_range(X, V, A, A_old, ix[I_OFF_BAL] + k_lo, ix[I_OFF_BAL] + k_hi2 + 1, dt, c1, c2, d1, d2)
        if ladder:
            sdx1, sdz1 = seat_relative(X, par)
            update_ladder(X, par, ix, sdx0, sdz0, sdx1, sdz1)
        if detailed:
            de_kinematics(X, V, t_next, par, kin1)
            if semi:  # resultants at t_n+1 come with the step (docs/model.md §5.3 item 4)
                nsub = n_sub_min
                status = advance_bearing_semi_resultants(bstate, kin0, kin1, dt, nsub, bfpar, bipar, bwork, de,
                                                         n_in)
            else:
                nsub = rk4_substeps(bstate, dt, rho, n_sub_min, bfpar, bipar)
                status = advance_bearing_work(bstate, kin0, kin1, dt, nsub, bfpar, bipar, bwork)
                if status == STATUS_OK:
                    bearing_resultants(bstate, kin1, bfpar, bipar, de, n_in)
            stats[0] += nsub
            if status != STATUS_OK:
                stats[1] = t_next
                return 2, n
            de[R_FX_ROTOR] -= cde * kin1[K_XDOT]
            de[R_FZ_ROTOR] -= cde * kin1[K_ZDOT]
            de[R_FX_HOUSING] += cde * kin1[K_XDOT]
            de[R_FZ_HOUSING] += cde * kin1[K_ZDOT]
            ch[C_NIN1] = n_in[0]
            ch[C_NOU1] = n_in[0] + bfpar[P_CENTRIFUGAL] * bfpar[P_M_ROLLER] * bstate[nz] ** 2 * bfpar[P_R_M]
            ch[C_CAGE] = bstate[4 * nz + 1]
        accelerations(t_next, X, V, A, A_old, F, invm, gvec, par, ix, el, lb, mot, whl, mesh_coef,
                      eta, ch, sc, de)
        # car body vertical acceleration above the bogie centres: z̈ ∓ L_c β̈
        oc = NSLOT * B_CAR
        ch[C_CB_AZF] = A[oc + SZ] - car_half_base * A[oc + SRY]
        ch[C_CB_AZR] = A[oc + SZ] + car_half_base * A[oc + SRY]
        orr = NSLOT * B_ROTOR
        y = par[P_YDE]
        ox, oz = de_outer_ring(X, par)
        ch[C_REL_X] = X[orr + SX] - X[orr + SRZ] * y - ox
        ch[C_REL_Z] = X[orr + SZ] + X[orr + SRX] * y - oz
        _store_channels(X, V, A, ch, out, j, par)
        if j % 64 == 0:
            s = 0.0
            for i in range(N_VEH):
                s += abs(X[i]) + abs(V[i])
            if not (s < 1e6):
                stats[1] = t_next
                return 1, n
    return 0, step0 + n_steps
