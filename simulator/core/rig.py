"""Bearing test rig kernels: the rig's outer model around the detailed DE bearing (docs/model.md §5.1, §5.3).

Rotor (x, z, spin deviation) and housing (x, z, pitch; fixed or on springs) integrated by Zhai's explicit
two-step method (:mod:`simulator.core.zhai`, docs/model.md §5.1) with the bearing sub-stepped inside each macro step exactly as
in the locomotive (:mod:`simulator.core.bearing`), plus the lumped NDE bearing (docs/model.md §2.9). The
friendly API, validation and packing of ``gpar`` live in :mod:`simulator.models.rig`. SI units throughout.

The kernels here compile the bearing kernels into their own cache entries; :mod:`simulator.core.jit`
(``INLINES``) keeps them fresh when ``bearing.py`` or ``zhai.py`` changes.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.simulator.core.bearing import (
    I_N_ROLLERS, K_BETA, K_BETADOT, K_THETA, K_THETADOT, K_X, K_XDOT, K_Z, K_ZDOT, N_KIN, N_OUT, R_FX_HOUSING,
    R_FX_ROTOR, R_FZ_HOUSING, R_FZ_ROTOR, R_T_HOUSING, R_T_ROTOR, SCHEME_SEMI, STATUS_BOUND, STATUS_OK,
    advance_bearing_semi_resultants, advance_bearing_work, bearing_resultants, bearing_rhs, lumped_bearing_force,
    rk4_substeps, work_size,
)
from racewave.simulator.core.jit import njit
from racewave.simulator.core.zhai import zhai_coefficients, zhai_predict

# rig parameter layout ``gpar`` (float64, SI), packed by :meth:`simulator.models.rig.RigModel.pack`
G_M_ROTOR = 0        # rotor mass [kg]
G_I_ROTOR = 1        # rotor polar inertia I_p [kg m^2]
G_M_HOUSING = 2      # housing mass [kg]
G_J_HOUSING = 3      # housing pitch inertia [kg m^2]
G_K_HX = 4           # housing mount stiffness x [N/m]
G_K_HZ = 5           # housing mount stiffness z [N/m]
G_C_HX = 6           # housing mount damping x [N s/m]
G_C_HZ = 7           # housing mount damping z [N s/m]
G_K_HB = 8           # housing pitch stiffness [N m/rad]
G_C_HB = 9           # housing pitch damping [N m s/rad]
G_HOUSING_FIXED = 10  # 1.0: housing fixed (no DOFs), 0.0: on springs
G_LOAD_X = 11        # constant force on the rotor, x [N]
G_LOAD_Z = 12        # constant force on the rotor, z [N]
G_UNBALANCE = 13     # rotor unbalance m_u e_u [kg m] (rotating force m_u e_u Ω² e_r(θ_rot))
G_K_DRIVE = 14       # speed coupling stiffness [N m/rad] (constant-speed drive through a coupling)
G_C_DRIVE = 15       # speed coupling damping [N m s/rad]
G_OMEGA = 16         # nominal shaft speed Ω [rad/s]
G_C_DE = 17          # viscous support damper rotor–housing in parallel with the bearings [N s/m] (rig choice)
G_RHO = 18           # target h·λ of the automatic sub-step count (< RK4_STABILITY)
G_X_LIMIT = 19       # |relative displacement| beyond which the run is declared diverged [m]
G_DT = 20            # macro step [s]
G_SCHEME = 21        # bearing integrator: SCHEME_RK4 (0.0) or SCHEME_SEMI (1.0)
G_MISALIGN = 22      # 2x coupling reaction of a misaligned shaft F_m [N] (force F_m e_r(2 θ_rot))
N_GPAR = 24

# rig outer DOFs: rotor x, z, spin deviation θ̃ = θ − Ω t; housing x, z, pitch β
Q_XR = 0
Q_ZR = 1
Q_TH = 2
Q_XH = 3
Q_ZH = 4
Q_BH = 5
N_Q = 6

# rig recorded channels (per macro step)
C_X = 0              # inner-minus-outer displacement x [m]
C_Z = 1              # inner-minus-outer displacement z [m]
C_AXH = 2            # housing acceleration x [m/s^2]
C_AZH = 3            # housing acceleration z [m/s^2]
C_FXH = 4            # DE bearing force on housing x [N]
C_FZH = 5            # DE bearing force on housing z [N]
C_CAGE = 6           # cage speed σ̇_c [rad/s]
C_SPIN = 7           # rotor spin rate [rad/s]
C_NSUB = 8           # bearing sub-steps used in this macro step [-]
C_SPIN1 = 9          # spin rate of element 1 relative to the cage θ̇_r1 + σ̇_c [rad/s]
N_CH_FIXED = 10      # followed by Z roller loads N_in,j [N]


@njit
def _rig_kin(q, v, t, omega, kin):
    kin[K_X] = q[Q_XR] - q[Q_XH]
    kin[K_Z] = q[Q_ZR] - q[Q_ZH]
    kin[K_XDOT] = v[Q_XR] - v[Q_XH]
    kin[K_ZDOT] = v[Q_ZR] - v[Q_ZH]
    kin[K_THETA] = omega * t + q[Q_TH]
    kin[K_THETADOT] = omega + v[Q_TH]
    kin[K_BETA] = q[Q_BH]
    kin[K_BETADOT] = v[Q_BH]


@njit
def _rig_accel(q, v, t, kin, fpar, ipar, gpar, res, lump, acc):
    """Outer accelerations of the rig at ``(q, v, t)`` with the DE bearing resultants ``res`` of its end state
    (docs/model.md §5.3 step 4)."""
    lumped_bearing_force(kin, fpar, ipar, lump)
    c_de = gpar[G_C_DE]
    th = kin[K_THETA]
    thd = kin[K_THETADOT]
    unb = gpar[G_UNBALANCE] * thd * thd
    mis = gpar[G_MISALIGN]
    s1 = math.sin(th)
    c1 = math.cos(th)
    # e_r(2θ) from e_r(θ) by the double-angle identities: two libm calls per evaluation instead of four
    fx_r = res[R_FX_ROTOR] + lump[0] - c_de * kin[K_XDOT] + gpar[G_LOAD_X] + unb * s1 + mis * (2.0 * s1 * c1)
    fz_r = res[R_FZ_ROTOR] + lump[1] - c_de * kin[K_ZDOT] + gpar[G_LOAD_Z] + unb * c1 + mis * (c1 * c1 - s1 * s1)
    t_r = res[R_T_ROTOR] - gpar[G_K_DRIVE] * q[Q_TH] - gpar[G_C_DRIVE] * v[Q_TH]
    acc[Q_XR] = fx_r / gpar[G_M_ROTOR]
    acc[Q_ZR] = fz_r / gpar[G_M_ROTOR]
    acc[Q_TH] = t_r / gpar[G_I_ROTOR]
    if gpar[G_HOUSING_FIXED] > 0.5:
        acc[Q_XH] = 0.0
        acc[Q_ZH] = 0.0
        acc[Q_BH] = 0.0
    else:
        fx_h = res[R_FX_HOUSING] + lump[2] + c_de * kin[K_XDOT] - gpar[G_K_HX] * q[Q_XH] - gpar[G_C_HX] * v[Q_XH]
        fz_h = res[R_FZ_HOUSING] + lump[3] + c_de * kin[K_ZDOT] - gpar[G_K_HZ] * q[Q_ZH] - gpar[G_C_HZ] * v[Q_ZH]
        t_h = res[R_T_HOUSING] - gpar[G_K_HB] * q[Q_BH] - gpar[G_C_HB] * v[Q_BH]
        acc[Q_XH] = fx_h / gpar[G_M_HOUSING]
        acc[Q_ZH] = fz_h / gpar[G_M_HOUSING]
        acc[Q_BH] = t_h / gpar[G_J_HOUSING]


@njit
def _rig_record(rec, row, kin, acc, res, bstate, n_in, nz, nsub):
    rec[row, C_X] = kin[K_X]
    rec[row, C_Z] = kin[K_Z]
    rec[row, C_AXH] = acc[Q_XH]
    rec[row, C_AZH] = acc[Q_ZH]
    rec[row, C_FXH] = res[R_FX_HOUSING]
    rec[row, C_FZH] = res[R_FZ_HOUSING]
    rec[row, C_CAGE] = bstate[4 * nz + 1]
    rec[row, C_SPIN] = kin[K_THETADOT]
    rec[row, C_NSUB] = nsub
    rec[row, C_SPIN1] = bstate[3 * nz] + bstate[4 * nz + 1]
    for j in range(nz):
        rec[row, N_CH_FIXED + j] = n_in[j]


@njit
def run_rig(bstate, q, v, n_steps, n_sub_min, fpar, ipar, gpar, rec, fail):
    """Integrate the rig for ``n_steps`` macro steps (Zhai outer DOFs + bearing sub-steps, docs/model.md §5.1, §5.3).

    ``bstate`` bearing state, ``q``/``v`` outer DOFs and rates (``Q_*``; spin as deviation from ``Ω t``), all
    updated in place; ``rec`` (``n_steps + 1`` × ``N_CH_FIXED + Z``) receives the channels ``C_*`` at
    ``t = 0, dt, …``; bearing per ``gpar[G_SCHEME]``: ``n_sub_min`` ROS2 sub-steps (SCHEME_SEMI) or
    ``max(n_sub_min, ceil(dt λ/ρ))`` RK4 sub-steps with λ from :func:`bearing_stiff_rate`. Returns the
    number of completed steps; on failure ``fail[0]`` gets the status (``STATUS_NONFINITE`` or
    ``STATUS_BOUND``) and ``fail[1]`` the time [s].
    """
    nz = ipar[I_N_ROLLERS]
    dt = gpar[G_DT]
    omega = gpar[G_OMEGA]
    rho = gpar[G_RHO]
    xlim = gpar[G_X_LIMIT]
    fixed = gpar[G_HOUSING_FIXED] > 0.5
    kin0 = np.empty(N_KIN)
    kin1 = np.empty(N_KIN)
    res = np.zeros(N_OUT)
    lump = np.zeros(4)
    n_in = np.zeros(nz)
    acc = np.zeros(N_Q)
    acc_prev = np.zeros(N_Q)
    q1 = np.empty(N_Q)
    v1 = np.empty(N_Q)
    work = np.zeros(work_size(nz))  # zeros: the semi-implicit step carries data between steps in it
    semi = int(gpar[G_SCHEME]) == SCHEME_SEMI
    _rig_kin(q, v, 0.0, omega, kin0)
    bearing_resultants(bstate, kin0, fpar, ipar, res, n_in)
    _rig_accel(q, v, 0.0, kin0, fpar, ipar, gpar, res, lump, acc)
    _rig_record(rec, 0, kin0, acc, res, bstate, n_in, nz, 0)
    fail[0] = 0.0
    fail[1] = 0.0
    for n in range(n_steps):
        t1 = (n + 1) * dt
        # Zhai predictor (docs/model.md §5.1): start-up step ψ = φ = 0, then 1/2
        psi = 0.0 if n == 0 else 0.5
        c1, c2, d1, d2 = zhai_coefficients(dt, psi, psi)
        for i in range(N_Q):
            q1[i], v1[i] = zhai_predict(q[i], v[i], acc[i], acc_prev[i], dt, c1, c2, d1, d2)
        if fixed:
            q1[Q_XH] = 0.0
            q1[Q_ZH] = 0.0
            q1[Q_BH] = 0.0
            v1[Q_XH] = 0.0
            v1[Q_ZH] = 0.0
            v1[Q_BH] = 0.0
        _rig_kin(q, v, n * dt, omega, kin0)
        _rig_kin(q1, v1, t1, omega, kin1)
        if semi:  # the resultants at t_n+1 come with the step, as in the locomotive (docs/model.md §5.3 item 4)
            nsub = n_sub_min
            status = advance_bearing_semi_resultants(bstate, kin0, kin1, dt, nsub, fpar, ipar, work, res, n_in)
        else:
            nsub = rk4_substeps(bstate, dt, rho, n_sub_min, fpar, ipar)
            status = advance_bearing_work(bstate, kin0, kin1, dt, nsub, fpar, ipar, work)
            if status == STATUS_OK:
                bearing_resultants(bstate, kin1, fpar, ipar, res, n_in)
        if status == STATUS_OK and not (abs(kin1[K_X]) < xlim and abs(kin1[K_Z]) < xlim):
            status = STATUS_BOUND
        if status != STATUS_OK:
            fail[0] = status
            fail[1] = t1
            return n
        for i in range(N_Q):
            acc_prev[i] = acc[i]
            q[i] = q1[i]
            v[i] = v1[i]
        _rig_accel(q, v, t1, kin1, fpar, ipar, gpar, res, lump, acc)
        _rig_record(rec, n + 1, kin1, acc, res, bstate, n_in, nz, nsub)
    return n_steps


@njit
def rig_rhs(t, y, fpar, ipar, gpar, dy):
    """First-order right-hand side of the whole rig (bearing states, then ``q``, then ``v``) for oracles.

    Same forces as :func:`run_rig` but with instantaneous ring kinematics and the lagged loads held at the
    values stored in ``y`` (use ``STIFF_OFF`` for an exact comparison). Layout: ``y[0:5Z+2]`` bearing state,
    ``y[5Z+2 : 5Z+2+N_Q]`` outer positions, then outer rates; ``dy`` same length (lagged-load slots get 0).
    """
    nz = ipar[I_N_ROLLERS]
    nb = 5 * nz + 2
    q = y[nb:nb + N_Q]
    v = y[nb + N_Q:nb + 2 * N_Q]
    kin = np.empty(N_KIN)
    _rig_kin(q, v, t, gpar[G_OMEGA], kin)
    bearing_rhs(y, kin, fpar, ipar, dy)
    for j in range(nz):
        dy[4 * nz + 2 + j] = 0.0
    res = np.zeros(N_OUT)
    lump = np.zeros(4)
    n_in = np.zeros(nz)
    acc = np.zeros(N_Q)
    bearing_resultants(y, kin, fpar, ipar, res, n_in)
    _rig_accel(q, v, t, kin, fpar, ipar, gpar, res, lump, acc)
    for i in range(N_Q):
        dy[nb + i] = v[i]
        dy[nb + N_Q + i] = acc[i]
    if gpar[G_HOUSING_FIXED] > 0.5:
        dy[nb + Q_XH] = 0.0
        dy[nb + Q_ZH] = 0.0
        dy[nb + Q_BH] = 0.0
