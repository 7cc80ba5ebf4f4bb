"""Right-hand side, ring resultants and initial state of the bearing (docs/model.md §3.8, §3.9, §5.4;
P-Eqs.(9)–(11), (13)), built from the per-roller laws of :mod:`.contact`. SI units.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.simulator.core.bearing.layout import (
    I_N_ROLLERS, I_RACE, I_STIFFNESS_MODE, K_BETA, K_BETADOT, K_THETA, K_THETADOT, K_X, K_Z, P_COMPL_RACE,
    P_COMPL_ROLLER, P_Q_FLOOR, P_GRAVITY, P_I_CAGE, P_I_ROLLER, P_M_ROLLER, P_MU_CAGE, P_R_IN, P_R_M, P_R_OU, P_R_R,
    R_FX_HOUSING, R_FX_ROTOR, R_FZ_HOUSING, R_FZ_ROTOR, R_T_HOUSING, R_T_ROTOR, RACE_INNER, RACE_NONE, STIFF_OFF,
)
from racewave.simulator.core.bearing.layout import (
    P_COS_ALPHA, P_R_ORB_OU,
)
from racewave.simulator.core.bearing.faults import (
    _extra_deviation_all, _has_extra_deviation,
)
from racewave.simulator.core.bearing.contact import (
    _extra_waviness, _load_term, _normal_load, _roller, _roller_rates, _smooth_log_sum, _stiffness_g,
    _stiffness_g_all, _stiffness_g_extra, _stiffness_terms_extra, _trig_direct,
)
from racewave.simulator.core.jit import njit


@njit
def _rhs(y, trig, u, wd, kin_x, kin_z, thetad, betad, fpar, ipar, dy):
    """Time derivative of the integrated bearing states ``y[0:4Z+2]`` into ``dy`` (P-Eqs.(10), (11), (13));
    ``wd``: the extra radial deviations of :func:`simulator.core.bearing.faults._extra_deviation_all` at this
    stage (read only when there are any)."""
    nz = ipar[I_N_ROLLERS]
    dev = _has_extra_deviation(ipar)
    m_r = fpar[P_M_ROLLER]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    i_r = fpar[P_I_ROLLER]
    g = fpar[P_GRAVITY]
    mu_c = fpar[P_MU_CAGE]
    sig_c = y[4 * nz]
    sigd_c = y[4 * nz + 1]
    cage_sum = 0.0
    pitch = 2.0 * math.pi / nz
    inv_orbit = 1.0 / (m_r * r_m)
    spin_gain = r_r / i_r
    weight = m_r * g
    for j in range(nz):
        sigd = y[nz + j]
        thrd = y[3 * nz + j]
        s = trig[0, j]
        n_in, n_ou, f_in, f_ou = _roller(s, trig[1, j], trig[2, j], u[j], wd[j] if dev else 0.0, sigd, thrd,
                                         kin_x, kin_z, thetad, betad, fpar, ipar)
        cage_sum += _roller_rates(j, nz, y, sigd, thrd, s, f_in, f_ou, sig_c, sigd_c, pitch, mu_c, weight,
                                  inv_orbit, spin_gain, fpar, dy)
    dy[4 * nz] = sigd_c
    dy[4 * nz + 1] = r_m * cage_sum / fpar[P_I_CAGE]                    # P-Eq.(13)


@njit
def _stiffness_terms(state, fpar, ipar, a_term, s_smooth):
    """Per-roller ``A_j`` and smooth-race log sums from the lagged loads (constant over a macro step)."""
    nz = ipar[I_N_ROLLERS]
    race = ipar[I_RACE]
    active = race != RACE_NONE and ipar[I_STIFFNESS_MODE] != STIFF_OFF
    if not active:
        for j in range(nz):
            a_term[j] = 0.0
            s_smooth[j] = 1.0
        return
    # smooth-race log sum is affine in A: s_0(A) = s_0(0) − (C_1 + C_2) A
    s00 = _smooth_log_sum(0.0, race == RACE_INNER, fpar)
    csum = fpar[P_COMPL_ROLLER] + fpar[P_COMPL_RACE]
    q_floor = fpar[P_Q_FLOOR]
    a_floor = _load_term(q_floor, fpar)  # the rollers out of contact share the floored load's term
    for j in range(nz):
        q = state[4 * nz + 2 + j]
        a_term[j] = _load_term(q, fpar) if q > q_floor else a_floor
        s_smooth[j] = s00 - csum * a_term[j]


@njit
def bearing_rhs(state, kin, fpar, ipar, dydt):
    """Right-hand side of the bearing states at one instant (module docstring); fills ``dydt[0:4Z+2]``."""
    nz = ipar[I_N_ROLLERS]
    trig = np.empty((6, nz))
    a_term = np.empty(nz)
    s_smooth = np.empty(nz)
    u = np.empty(nz)
    ext = np.empty((3, nz))
    _stiffness_terms(state, fpar, ipar, a_term, s_smooth)
    _trig_direct(state, kin[K_THETA], kin[K_BETA], fpar, ipar, trig)
    _stiffness_g_all(trig, a_term, s_smooth, fpar, ipar, u, np.empty(nz))
    _faults_at(state, trig, kin[K_THETA], kin[K_BETA], a_term, u, ext[0], ext[1], ext[2], fpar, ipar)
    _rhs(state, trig, u, ext[2], kin[K_X], kin[K_Z], kin[K_THETADOT], kin[K_BETADOT], fpar, ipar, dydt)


@njit
def _faults_at(state, trig, theta, beta, a_term, g, s_in, s_ou, wd, fpar, ipar):
    """The faults beyond the single order of ``I_RACE`` at ``state`` and the ring angles θ, β [rad]: the extra
    stiffness excitation added to the log factors ``g`` (from the lagged loads of ``state``) and the extra radial
    deviation into ``wd`` (docs/faults.md §1–§2); ``a_term``, ``s_in``, ``s_ou`` are filled on the way."""
    if _extra_waviness(ipar) and ipar[I_STIFFNESS_MODE] != STIFF_OFF:
        _stiffness_terms_extra(state, fpar, ipar, a_term, s_in, s_ou)
        _stiffness_g_extra(state, trig, theta, beta, a_term, s_in, s_ou, fpar, ipar, g)
    _extra_deviation_all(state, trig, theta, beta, fpar, ipar, wd)


@njit
def bearing_resultants(state, kin, fpar, ipar, out, n_in):
    """Ring resultants (P-Eq.(9), docs/model.md §3.9) into ``out[N_OUT]`` and inner loads into ``n_in[Z]``."""
    nz = ipar[I_N_ROLLERS]
    trig = np.empty((6, nz))
    a_term = np.empty(nz)
    s_smooth = np.empty(nz)
    u = np.empty(nz)
    ext = np.empty((3, nz))
    _stiffness_terms(state, fpar, ipar, a_term, s_smooth)
    _trig_direct(state, kin[K_THETA], kin[K_BETA], fpar, ipar, trig)
    _stiffness_g_all(trig, a_term, s_smooth, fpar, ipar, u, np.empty(nz))
    _faults_at(state, trig, kin[K_THETA], kin[K_BETA], a_term, u, ext[0], ext[1], ext[2], fpar, ipar)
    dev = _has_extra_deviation(ipar)
    ca = fpar[P_COS_ALPHA]
    fxr = 0.0
    fzr = 0.0
    tr = 0.0
    fxh = 0.0
    fzh = 0.0
    th = 0.0
    for j in range(nz):
        s = trig[0, j]
        c = trig[1, j]
        ni, no, fi, fo = _roller(s, c, trig[2, j], u[j], ext[2, j] if dev else 0.0, state[nz + j], state[3 * nz + j],
                                 kin[K_X], kin[K_Z], kin[K_THETADOT], kin[K_BETADOT], fpar, ipar)
        # e_r = (sin σ, cos σ), e_t = (cos σ, −sin σ); the radial part of a ball's normal load is cos α of it
        nr = ni * ca
        nro = no * ca
        fxr -= nr * s + fi * c
        fzr -= nr * c - fi * s
        tr -= fi
        fxh += nro * s + fo * c
        fzh += nro * c - fo * s
        th += fo
        n_in[j] = ni
    out[R_FX_ROTOR] = fxr
    out[R_FZ_ROTOR] = fzr
    out[R_T_ROTOR] = fpar[P_R_IN] * tr
    out[R_FX_HOUSING] = fxh
    out[R_FZ_HOUSING] = fzh
    out[R_T_HOUSING] = fpar[P_R_OU] * th


@njit
def _update_lagged_loads(state, kin, fpar, ipar, trig, a_term, s_smooth, ext):
    """Set the lagged loads to the inner loads at ``state``/``kin`` (``trig`` must belong to ``state``); ``ext``:
    scratch of ``(4, Z)`` for the faults beyond the single order (:func:`_faults_at`)."""
    nz = ipar[I_N_ROLLERS]
    active = ipar[I_RACE] != RACE_NONE and ipar[I_STIFFNESS_MODE] != STIFF_OFF
    g = ext[3]
    for j in range(nz):
        g[j] = _stiffness_g(trig[2, j], trig[3, j], a_term[j], s_smooth[j], fpar, ipar) if active else 0.0
    _faults_at(state, trig, kin[K_THETA], kin[K_BETA], a_term, g, ext[0], ext[1], ext[2], fpar, ipar)
    dev = _has_extra_deviation(ipar)
    for j in range(nz):
        state[4 * nz + 2 + j] = _normal_load(trig[0, j], trig[1, j], trig[2, j], g[j], ext[2, j] if dev else 0.0,
                                             kin[K_X], kin[K_Z], fpar, ipar)


@njit
def initialize_bearing_state(kin, fpar, ipar, state):
    """Kinematic start (docs/model.md §5.4 item 2): ``σ_j = 2π(j−1)/Z``, ``σ̇_j = σ̇_c = ω_c``, pure-rolling spins.

    ``ω_c = (R_in θ̇_rot + R_ou β̇_m)/(R_in + R_ou)``; ``θ̇_r = (R_oo ω_c − R_ou β̇_m)/R_r`` (``R_oo = R_ou − R_r``,
    ``= R_m`` for rollers, docs/faults.md §4) makes both sliding velocities of docs/model.md §3.6 zero. The lagged loads are the contact loads at ``kin`` (three passes, so
    that the stiffness excitation sees its own load).
    """
    nz = ipar[I_N_ROLLERS]
    r_in = fpar[P_R_IN]
    r_ou = fpar[P_R_OU]
    omega_c = (r_in * kin[K_THETADOT] + r_ou * kin[K_BETADOT]) / (r_in + r_ou)
    spin = (fpar[P_R_ORB_OU] * omega_c - r_ou * kin[K_BETADOT]) / fpar[P_R_R]
    for j in range(nz):
        state[j] = 2.0 * math.pi * j / nz
        state[nz + j] = omega_c
        state[2 * nz + j] = 0.0
        state[3 * nz + j] = spin
        state[4 * nz + 2 + j] = 0.0
    state[4 * nz] = 0.0
    state[4 * nz + 1] = omega_c
    trig = np.empty((6, nz))
    a_term = np.empty(nz)
    s_smooth = np.empty(nz)
    ext = np.empty((4, nz))
    _trig_direct(state, kin[K_THETA], kin[K_BETA], fpar, ipar, trig)
    for _ in range(3):
        _stiffness_terms(state, fpar, ipar, a_term, s_smooth)
        _update_lagged_loads(state, kin, fpar, ipar, trig, a_term, s_smooth, ext)
