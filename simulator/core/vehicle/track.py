"""The moving track window and its forces (docs/model.md §2.2, §2.3, §2.7): the active node and sleeper
ranges, the rail beam and its foundation, the irregularity lookup and the wheel–rail contacts.
:func:`track_forces` and :func:`wheel_rail_forces` compile inline (``inline="always"``) into
:func:`simulator.core.vehicle.forces.vehicle_track_forces`: no call per step.
"""
from __future__ import annotations

import math

from racewave.simulator.core.jit import njit
from racewave.simulator.core.vehicle.laws import hertz_force, creep_force, _add_point_force
from racewave.simulator.core.vehicle.layout import (
    NSLOT, SX, SZ, SRY, P_SPEED, P_RW, P_GHERTZ, P_F11, P_PREF, P_MU, P_NWHEEL, P_EI, P_H, P_KP, P_CP, P_KB, P_CB,
    P_KF, P_CF, P_KW, P_CW, P_WINDOW, P_ETA_X0, P_ETA_DX, I_NNODE, I_NSLP, I_OFF_RAIL, I_OFF_SLP, I_OFF_BAL, I_NE,
    W_BODY, W_X0, C_WR, C_CREEP, C_ETA1, C_RAIL1,
)


@njit
def rail_window(t, par, ix, whl):
    """Active node range [i_lo, i_hi] and sleeper range [k_lo, k_hi] of the moving track window."""
    v = par[P_SPEED]
    h = par[P_H]
    w = par[P_WINDOW]
    xmin = 1e300
    xmax = -1e300
    for i in range(whl.shape[0]):
        xc = whl[i, W_X0] + v * t
        if xc < xmin:
            xmin = xc
        if xc > xmax:
            xmax = xc
    nn = ix[I_NNODE]
    ne = ix[I_NE]
    i_lo = int(math.floor((xmin - w) / h))
    i_hi = int(math.ceil((xmax + w) / h))
    if i_lo < 1:
        i_lo = 1
    if i_hi > nn - 2:
        i_hi = nn - 2
    k_lo = (i_lo + ne - 1) // ne
    k_hi = i_hi // ne
    if k_hi > ix[I_NSLP] - 1:
        k_hi = ix[I_NSLP] - 1
    return i_lo, i_hi, k_lo, k_hi


@njit
def _eta_at(xq, eta, par):
    """Irregularity at ``xq`` by linear interpolation in the table (0 outside)."""
    u = (xq - par[P_ETA_X0]) / par[P_ETA_DX]
    if u <= 0.0 or eta.size < 2:
        return 0.0
    i = int(u)
    if i >= eta.size - 1:
        return eta[eta.size - 1]
    f = u - i
    return eta[i] * (1.0 - f) + eta[i + 1] * f


@njit(inline="always")
def track_forces(X, V, F, par, ix, i_lo, i_hi, k_lo, k_hi):
    """Rail beam elements, pads, sleepers and ballast blocks in the window (nodes ``i_lo..i_hi``, sleepers
    ``k_lo..k_hi`` from :func:`rail_window`; docs/model.md §2.7): the rail, sleeper and ballast forces [N] of
    the integrated DOFs are written into ``F`` (the first contribution to them in a step)."""
    orl = ix[I_OFF_RAIL]
    osl = ix[I_OFF_SLP]
    obl = ix[I_OFF_BAL]
    ne = ix[I_NE]
    h = par[P_H]
    ei = par[P_EI]
    c12 = 12.0 * ei / h**3
    c6 = 6.0 * ei / h**2
    c4 = 4.0 * ei / h
    c2 = 2.0 * ei / h
    # Hermite beam elements assembled node by node: every integrated node i_lo..i_hi takes the end forces of
    # both adjacent elements, F_w = −(12EI/h³)(2w_i − w_{i−1} − w_{i+1}) − (6EI/h²)(θ_{i+1} − θ_{i−1}),
    # F_θ = −(6EI/h²)(w_{i−1} − w_{i+1}) − (8EI/h)θ_i − (2EI/h)(θ_{i−1} + θ_{i+1}). The loops run over views
    # from the neighbour node i_lo − 1 (indices from 0 let numba vectorise, see zhai_predict_range).
    base = orl + 2 * (i_lo - 1)
    nn = i_hi - i_lo + 3
    xr = X[base:base + 2 * nn]
    vr = V[base:base + 2 * nn]
    fr = F[base:base + 2 * nn]
    c4x2 = 2.0 * c4
    for q in range(1, nn - 1):
        wl = xr[2 * q - 2]
        tl = xr[2 * q - 1]
        tr = xr[2 * q + 3]
        wr = xr[2 * q + 2]
        fr[2 * q] = -c12 * (2.0 * xr[2 * q] - wl - wr) - c6 * (tr - tl)
        fr[2 * q + 1] = -c6 * (wl - wr) - c4x2 * xr[2 * q + 1] - c2 * (tl + tr)
    kp = par[P_KP]
    cp = par[P_CP]
    kb = par[P_KB]
    cb = par[P_CB]
    kf = par[P_KF]
    cf = par[P_CF]
    kw = par[P_KW]
    cw = par[P_CW]
    nsl = ix[I_NSLP]
    # pads, sleepers, ballast blocks with shear coupling to both neighbours; views from sleeper k_lo − 1
    # (k_lo ≥ 1: the window never includes the first node); the last block of the segment has one neighbour
    k_end = k_hi if k_hi < nsl - 1 else nsl - 2
    m = k_end - k_lo + 3
    xs = X[osl + k_lo - 1:osl + k_lo - 1 + m]
    vs = V[osl + k_lo - 1:osl + k_lo - 1 + m]
    fs = F[osl + k_lo - 1:osl + k_lo - 1 + m]
    xb = X[obl + k_lo - 1:obl + k_lo - 1 + m]
    vb = V[obl + k_lo - 1:obl + k_lo - 1 + m]
    fb_ = F[obl + k_lo - 1:obl + k_lo - 1 + m]
    r0 = 2 * (k_lo * ne - (i_lo - 1))  # view index of sleeper k_lo's rail node
    for q in range(1, m - 1):
        rq = r0 + 2 * ne * (q - 1)
        fp = kp * (xr[rq] - xs[q]) + cp * (vr[rq] - vs[q])
        fb = kb * (xs[q] - xb[q]) + cb * (vs[q] - vb[q])
        ff = kf * xb[q] + cf * vb[q]
        fw = kw * (2.0 * xb[q] - xb[q - 1] - xb[q + 1]) + cw * (2.0 * vb[q] - vb[q - 1] - vb[q + 1])
        fr[rq] -= fp
        fs[q] = fp - fb
        fb_[q] = fb - ff - fw
    if k_hi == nsl - 1:
        k = k_hi
        node = k * ne
        fp = kp * (X[orl + 2 * node] - X[osl + k]) + cp * (V[orl + 2 * node] - V[osl + k])
        fb = kb * (X[osl + k] - X[obl + k]) + cb * (V[osl + k] - V[obl + k])
        ff = kf * X[obl + k] + cf * V[obl + k]
        fw = kw * (2.0 * X[obl + k] - X[obl + k - 1]) + cw * (2.0 * V[obl + k] - V[obl + k - 1])
        F[orl + 2 * node] -= fp
        F[osl + k] = fp - fb
        F[obl + k] = fb - ff - fw


@njit(inline="always")
def wheel_rail_forces(t, X, V, F, par, ix, whl, eta, ch):
    """Hertz normal force and creep force of every wheel (docs/model.md §2.2, §2.3), on its wheelset and,
    through the Hermite shape functions, on the rail element under it; axle loads and creep forces [N], the
    irregularity and the rail deflection under wheel 1 [m] go to ``ch``."""
    orl = ix[I_OFF_RAIL]
    h = par[P_H]
    vel = par[P_SPEED]
    rw = par[P_RW]
    nwh = par[P_NWHEEL]
    for i in range(whl.shape[0]):
        bw = int(whl[i, W_BODY])
        ow = NSLOT * bw
        xc = whl[i, W_X0] + vel * t
        e = int(math.floor(xc / h))
        xi = xc / h - e
        n1 = 1.0 - 3.0 * xi * xi + 2.0 * xi**3
        n2 = h * (xi - 2.0 * xi * xi + xi**3)
        n3 = 3.0 * xi * xi - 2.0 * xi**3
        n4 = h * (xi**3 - xi * xi)
        zr = (n1 * X[orl + 2 * e] + n2 * X[orl + 2 * e + 1]
              + n3 * X[orl + 2 * e + 2] + n4 * X[orl + 2 * e + 3])
        et = _eta_at(xc, eta, par)
        comp = X[ow + SZ] - zr - et
        p_wheel = hertz_force(comp, par[P_GHERTZ])
        p_axle = nwh * p_wheel
        # contact point (0, 0, +R_w) below the axle: slip velocity ẋ + R_w·ṙy = ξ V
        xi_cr = (V[ow + SX] + rw * V[ow + SRY]) / vel
        f_cr = nwh * creep_force(xi_cr, p_wheel, par[P_F11], par[P_PREF], par[P_MU])
        _add_point_force(F, bw, 0.0, 0.0, rw, f_cr, 0.0, -p_axle)
        F[orl + 2 * e] += n1 * p_axle
        F[orl + 2 * e + 1] += n2 * p_axle
        F[orl + 2 * e + 2] += n3 * p_axle
        F[orl + 2 * e + 3] += n4 * p_axle
        ch[C_WR + i] = p_axle
        ch[C_CREEP + i] = f_cr
        if i == 0:
            ch[C_ETA1] = et
            ch[C_RAIL1] = zr
