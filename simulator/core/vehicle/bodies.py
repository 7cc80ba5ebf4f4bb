"""Forces between the vehicle's bodies (docs/model.md §2.1, §2.4–§2.6, §2.9, §2.10): bushing elements,
motors (torque, gear mesh, unbalance, gyroscopic terms) and the lumped motor bearings. Each kernel adds
its generalized forces [N, N m] to ``F``. :func:`bushing_forces` and :func:`motor_forces` compile inline
(``inline="always"``) into :func:`simulator.core.vehicle.forces.vehicle_track_forces`: no call per step.
"""
from __future__ import annotations

import math

from racewave.simulator.core.bearing import lumped_contact_force
from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.laws import mesh_stiffness_cs, torque_at, _point_disp, _add_point_force
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SZ, SRX, SRY, SRZ, P_EU, P_IP, P_MROT, P_OMR, P_RBP, P_RBG, P_ZP, P_KBAR, P_CM, P_U0, P_EPS, P_STE,
    P_MESH_ON, I_NEL, E_B1, E_B2, E_L1, E_L2, E_K, E_C, L_ROT, L_HOU, L_Y, L_KE, L_HALFCLR, L_CB, L_Z, L_RIN, L_ROU,
    L_EXP, L_CD, L_SD, M_WHEEL, M_HOUSING, M_ROTOR, M_NX, M_NZ, M_YP, C_MESH,
)


@njit(inline="always")
def bushing_forces(X, V, F, ix, el):
    """Spring–dampers between body points (suspensions, traction rods, motor suspension, hanger, coupler;
    docs/model.md §2.1, §2.6): ``F = −(k Δu + c Δv)`` per axis [N] at both element ends, added to ``F``."""
    for e in range(ix[I_NEL]):
        b1 = int(el[e, E_B1])
        b2 = int(el[e, E_B2])
        g_u1 = _point_disp(X, b1, el[e, E_L1], el[e, E_L1 + 1], el[e, E_L1 + 2])
        g_u2 = _point_disp(X, b2, el[e, E_L2], el[e, E_L2 + 1], el[e, E_L2 + 2])
        g_v1 = _point_disp(V, b1, el[e, E_L1], el[e, E_L1 + 1], el[e, E_L1 + 2])
        g_v2 = _point_disp(V, b2, el[e, E_L2], el[e, E_L2 + 1], el[e, E_L2 + 2])
        fx = -(el[e, E_K] * (g_u1[0] - g_u2[0]) + el[e, E_C] * (g_v1[0] - g_v2[0]))
        fy = -(el[e, E_K + 1] * (g_u1[1] - g_u2[1]) + el[e, E_C + 1] * (g_v1[1] - g_v2[1]))
        fz = -(el[e, E_K + 2] * (g_u1[2] - g_u2[2]) + el[e, E_C + 2] * (g_v1[2] - g_v2[2]))
        _add_point_force(F, b1, el[e, E_L1], el[e, E_L1 + 1], el[e, E_L1 + 2], fx, fy, fz)
        _add_point_force(F, b2, el[e, E_L2], el[e, E_L2 + 1], el[e, E_L2 + 2], -fx, -fy, -fz)


@njit(inline="always")
def motor_forces(t, X, V, A_old, F, par, mot, mesh_coef, ch):
    """Motor torque, gear mesh, rotor unbalance and gyroscopic terms of every motor (docs/model.md §2.4, §2.5,
    §2.10), added to ``F``; each mesh force [N] goes to ``ch[C_MESH + m]``. ``A_old`` (the previous step's
    accelerations) gives the rotor's angular acceleration in the unbalance force."""
    tq = torque_at(t, par)
    rbp = par[P_RBP]
    rbg = par[P_RBG]
    for m in range(mot.shape[0]):
        bw = int(mot[m, M_WHEEL])
        bh = int(mot[m, M_HOUSING])
        br = int(mot[m, M_ROTOR])
        nx = mot[m, M_NX]
        nz = mot[m, M_NZ]
        yp = mot[m, M_YP]
        orr = NSLOT * br
        ow = NSLOT * bw
        F[orr + SRY] += tq
        F[NSLOT * bh + SRY] -= tq
        # mesh deflection δ_m = r_bp θ̃ − r_bg φ̃_w + (u_p − u_g)·n − e, with φ̃_w = −X[wheel ry]
        g_u1 = _point_disp(X, br, 0.0, yp, 0.0)
        g_v1 = _point_disp(V, br, 0.0, yp, 0.0)
        dm = (rbp * X[orr + SRY] + rbg * X[ow + SRY]
              + (g_u1[0] - X[ow + SX]) * nx + (g_u1[2] - X[ow + SZ]) * nz - par[P_STE])
        dmv = (rbp * V[orr + SRY] + rbg * V[ow + SRY]
               + (g_v1[0] - V[ow + SX]) * nx + (g_v1[2] - V[ow + SZ]) * nz)
        theta = par[P_OMR] * t + X[orr + SRY]
        if par[P_MESH_ON] > 0.5:
            u = par[P_ZP] * theta / (2.0 * math.pi) + par[P_U0]
            u -= math.floor(u)
            km = mesh_stiffness_cs(u, par[P_KBAR], par[P_EPS], mesh_coef[0], mesh_coef[1])
        else:
            km = par[P_KBAR]
        fm = 0.0
        if dm > 0.0:
            fm = km * dm + par[P_CM] * dmv
            if fm < 0.0:
                fm = 0.0
        # on gear (wheelset centre) +F n and forward-rolling torque +r_bg F (= −r_bg F about +y)
        F[ow + SX] += fm * nx
        F[ow + SZ] += fm * nz
        F[ow + SRY] -= rbg * fm
        # on pinion: −F n at station y_p, torque −r_bp F
        _add_point_force(F, br, 0.0, yp, 0.0, -fm * nx, 0.0, -fm * nz)
        F[orr + SRY] -= rbp * fm
        ch[C_MESH + m] = fm
        # unbalance F = m e [θ̇² e_r(θ) − θ̈ e_t(θ)], e_r = (sin, cos), e_t = (cos, −sin)
        om = par[P_OMR] + V[orr + SRY]
        al = A_old[orr + SRY]
        me = par[P_MROT] * par[P_EU]
        sn = math.sin(theta)
        cs = math.cos(theta)
        F[orr + SX] += me * (om * om * sn - al * cs)
        F[orr + SZ] += me * (om * om * cs + al * sn)
        # gyroscopic: I_d ä − I_p Ω ċ = M_x ; I_d c̈ + I_p Ω ȧ = M_z (a = rx, c = rz), §2.10
        F[orr + SRX] += par[P_IP] * om * V[orr + SRZ]
        F[orr + SRZ] -= par[P_IP] * om * V[orr + SRX]


@njit
def lumped_bearing_force(X, V, row, t, par, F, sc):
    """Lumped kinematic bearing (docs/model.md §2.9) between a rotor station and its housing.

    The contact law :func:`simulator.core.bearing.lumped_contact_force` at the station's relative
    displacement with the row's geometry, ``K_e`` and pitch cos/sin, minus ``c_b (Ẋ, Ż)`` on the rotor;
    the opposite on the housing.
    ``sc`` is unused scratch (kept for a stable signature).  Returns (fx, fz) on the housing.
    """
    br = int(row[L_ROT])
    bh = int(row[L_HOU])
    ys = row[L_Y]
    ur = _point_disp(X, br, 0.0, ys, 0.0)
    uh = _point_disp(X, bh, 0.0, ys, 0.0)
    vr = _point_disp(V, br, 0.0, ys, 0.0)
    vh = _point_disp(V, bh, 0.0, ys, 0.0)
    dx = ur[0] - uh[0]
    dz = ur[2] - uh[2]
    dvx = vr[0] - vh[0]
    dvz = vr[2] - vh[2]
    theta = par[P_OMR] * t + X[NSLOT * br + SRY]
    beta = X[NSLOT * bh + SRY]
    rin = row[L_RIN]
    rou = row[L_ROU]
    s0 = (rin * theta + rou * beta) / (rin + rou)
    fx, fz = lumped_contact_force(dx, dz, s0, int(row[L_Z]), row[L_KE], row[L_HALFCLR], row[L_EXP], row[L_CD],
                                  row[L_SD])
    fx -= row[L_CB] * dvx
    fz -= row[L_CB] * dvz
    _add_point_force(F, br, 0.0, ys, 0.0, fx, 0.0, fz)
    _add_point_force(F, bh, 0.0, ys, 0.0, -fx, 0.0, -fz)
    return -fx, -fz
