"""Linearly implicit ROS2 (Rosenbrock-W) sub-steps of the bearing states (docs/model.md §5.6; the default
integrator, ``bearing_scheme="semi-implicit"``), with the end-of-step resultants. SI units.
"""
from __future__ import annotations

import math

from racewave.simulator.core.bearing.layout import (
    I_N_ROLLERS, I_RACE, K_BETADOT, K_THETADOT, K_X, K_Z, N_KIN, N_OUT, P_C_RC, P_CENTRIFUGAL, P_GRAVITY,
    P_I_CAGE, P_I_ROLLER, P_M_ROLLER, P_MU_A, P_MU_B, P_MU_C, P_MU_CAGE, P_MU_D, P_R_IN, P_R_M, P_R_OU, P_R_R,
    R_FX_HOUSING, R_FX_ROTOR, R_FZ_HOUSING, R_FZ_ROTOR, R_T_HOUSING, R_T_ROTOR, RACE_INNER, STATUS_NONFINITE,
    STATUS_OK,
)
from racewave.simulator.core.bearing.layout import (
    I_RACE2, I_STIFFNESS_MODE, K_BETA, K_THETA, P_COS_ALPHA, P_R_ORB_IN, P_R_ORB_OU, RACE_NONE, STIFF_OFF,
)
from racewave.simulator.core.bearing.faults import (
    _extra_deviation_all, _has_extra_deviation,
)
from racewave.simulator.core.bearing.contact import (
    _exp_neg, _extra_waviness, _normal_load, _roller_rates, _stiffness_g_all, _stiffness_g_extra,
    _stiffness_terms_extra, _trig_direct, _trig_increment, _trig_increment2,
)
from racewave.simulator.core.bearing.equations import (
    _rhs, _stiffness_terms,
)
from racewave.simulator.core.bearing.substep import (
    CARRY_REFRESH, _fault_views, _ring, _work_views, carry_size,
)
from racewave.simulator.core.jit import njit


@njit(inline="always")
def _traction_lin(dv, a, b, c, d):
    """``(μ(ΔV), max(μ'(ΔV), 0))`` of the odd traction curve (docs/model.md §3.6); ``μ' = (b − c(a + b|ΔV|)) e^{−c|ΔV|}``
    is even in ΔV [s/m]. The slope is clipped at 0 where the curve falls (|ΔV| beyond the peak): only the
    dissipative part is treated implicitly (see :func:`advance_bearing_semi`)."""
    av = abs(dv)
    ex = _exp_neg(c * av)
    ab = a + b * av
    mu = ab * ex + d
    slope = (b - c * ab) * ex
    if slope < 0.0:
        slope = 0.0
    if dv < 0.0:
        return -mu, slope
    return mu, slope


@njit
def _rhs_lin(y, trig, u, wd, kin_x, kin_z, thetad, betad, fpar, ipar, dy, k_in, k_ou):
    """:func:`_rhs` plus the traction "damping" coefficients ``k_in = μ'(ΔV_in) N_in``, ``k_ou = μ'(ΔV_ou) N_ou``
    [N·s/m] of every roller (clipped at 0), for the linearised implicit update of the roller rates."""
    nz = ipar[I_N_ROLLERS]
    m_r = fpar[P_M_ROLLER]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    i_r = fpar[P_I_ROLLER]
    g = fpar[P_GRAVITY]
    mu_c = fpar[P_MU_CAGE]
    a = fpar[P_MU_A]
    b = fpar[P_MU_B]
    cc = fpar[P_MU_C]
    d = fpar[P_MU_D]
    r_in = fpar[P_R_IN]
    r_ou = fpar[P_R_OU]
    orb_in = fpar[P_R_ORB_IN]
    orb_ou = fpar[P_R_ORB_OU]
    cent = fpar[P_CENTRIFUGAL] * m_r * r_m
    dev = _has_extra_deviation(ipar)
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
        n_in = _normal_load(s, trig[1, j], trig[2, j], u[j], wd[j] if dev else 0.0, kin_x, kin_z, fpar, ipar)
        n_ou = n_in + cent * sigd * sigd
        if n_in > 0.0:
            mu_in, sl_in = _traction_lin(r_in * thetad - (orb_in * sigd + r_r * thrd), a, b, cc, d)
            f_in = mu_in * n_in
            k_in[j] = sl_in * n_in
        else:
            f_in = 0.0
            k_in[j] = 0.0
        mu_ou, sl_ou = _traction_lin((orb_ou * sigd - r_r * thrd) - r_ou * betad, a, b, cc, d)
        f_ou = mu_ou * n_ou
        k_ou[j] = sl_ou * n_ou
        cage_sum += _roller_rates(j, nz, y, sigd, thrd, s, f_in, f_ou, sig_c, sigd_c, pitch, mu_c, weight,
                                  inv_orbit, spin_gain, fpar, dy)
    dy[4 * nz] = sigd_c
    dy[4 * nz + 1] = r_m * cage_sum / fpar[P_I_CAGE]                    # P-Eq.(13)


@njit
def _rate_matrices(k_in, k_ou, gh, fpar, ipar, minv):
    """:func:`_rate_matrices_plain`, or for orbit radii ``R_oi``, ``R_oo`` other than ``R_m`` (balls at a
    contact angle, docs/faults.md §4) the Jacobian with ``∂ΔV_in/∂σ̇ = −R_oi``, ``∂ΔV_ou/∂σ̇ = R_oo``:
    ``J_11 = −(k_in R_oi + k_ou R_oo)/(M_r R_m) − C_rc/(M_r R_m)``, ``J_21 = R_r(k_ou R_oo − k_in R_oi)/I_ry``."""
    r_m = fpar[P_R_M]
    if fpar[P_R_ORB_IN] == r_m and fpar[P_R_ORB_OU] == r_m:
        _rate_matrices_plain(k_in, k_ou, gh, fpar, ipar, minv)
        return
    nz = ipar[I_N_ROLLERS]
    m_r = fpar[P_M_ROLLER]
    r_r = fpar[P_R_R]
    i_r = fpar[P_I_ROLLER]
    orb_in = fpar[P_R_ORB_IN]
    orb_ou = fpar[P_R_ORB_OU]
    c_orb = fpar[P_C_RC] / (m_r * r_m)
    for j in range(nz):
        ks = k_in[j] + k_ou[j]
        kd = k_ou[j] - k_in[j]
        b11 = 1.0 + gh * ((k_in[j] * orb_in + k_ou[j] * orb_ou) / (m_r * r_m) + c_orb)
        b12 = -gh * r_r * kd / (m_r * r_m)
        b21 = -gh * r_r * (k_ou[j] * orb_ou - k_in[j] * orb_in) / i_r
        b22 = 1.0 + gh * r_r * r_r * ks / i_r
        inv = 1.0 / (b11 * b22 - b12 * b21)
        minv[0, j] = b22 * inv
        minv[1, j] = -b12 * inv
        minv[2, j] = -b21 * inv
        minv[3, j] = b11 * inv


@njit
def _rate_matrices_plain(k_in, k_ou, gh, fpar, ipar, minv):
    """Inverses of ``I − γh J_j`` per roller for the rates ``(σ̇_j, θ̇_j)``; ``minv[0..3, j]`` = m11, m12, m21, m22.

    ``J_j`` is the Jacobian of P-Eqs.(10)–(11) with respect to ``(σ̇_j, θ̇_j)`` through the traction
    (``∂ΔV_in/∂(σ̇, θ̇) = −(R_m, R_r)``, ``∂ΔV_ou/∂(σ̇, θ̇) = (R_m, −R_r)``) and the pocket damping ``C_rc``:
    ``J = [[−(k_in + k_ou)/M_r − C_rc/(M_r R_m), R_r(k_ou − k_in)/(M_r R_m)],
    [R_r R_m (k_ou − k_in)/I_ry, −R_r²(k_in + k_ou)/I_ry]]``. With ``k ≥ 0`` the determinant of
    ``I − γhJ`` is ≥ 1 (|k_ou − k_in| ≤ k_in + k_ou), so the solve never fails.
    """
    nz = ipar[I_N_ROLLERS]
    m_r = fpar[P_M_ROLLER]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    i_r = fpar[P_I_ROLLER]
    c11 = gh / m_r
    c12 = gh * r_r / (m_r * r_m)
    c21 = gh * r_r * r_m / i_r
    c22 = gh * r_r * r_r / i_r
    b11_0 = 1.0 + gh * fpar[P_C_RC] / (m_r * r_m)
    for j in range(nz):
        ks = k_in[j] + k_ou[j]
        kd = k_ou[j] - k_in[j]
        b11 = b11_0 + c11 * ks
        b12 = -c12 * kd
        b21 = -c21 * kd
        b22 = 1.0 + c22 * ks
        inv = 1.0 / (b11 * b22 - b12 * b21)
        minv[0, j] = b22 * inv
        minv[1, j] = -b12 * inv
        minv[2, j] = -b21 * inv
        minv[3, j] = b11 * inv


@njit(inline="always")
def _apply_rate_matrices(k, minv, nz):
    """``k ← (I − γhJ)^{-1} k`` on the rate rows (σ̇_j at ``nz + j``, θ̇_j at ``3nz + j``); other rows unchanged."""
    for j in range(nz):
        p = k[nz + j]
        q = k[3 * nz + j]
        k[nz + j] = minv[0, j] * p + minv[1, j] * q
        k[3 * nz + j] = minv[2, j] * p + minv[3, j] * q


#: γ of the two-stage Rosenbrock-W method ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999), 1 + 1/√2
ROS2_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


@njit
def advance_bearing_semi(state, kin0, kin1, dt, n_sub, fpar, ipar, work):
    """Advance the bearing over ``dt`` [s] with ``n_sub`` linearly implicit (Rosenbrock-W) sub-steps.

    Same arguments and return as :func:`advance_bearing_work`; the method is described at
    :func:`advance_bearing_semi_resultants`, which also returns the end-of-step ring resultants.
    """
    nz = ipar[I_N_ROLLERS]
    o = work.size - N_OUT - nz
    return advance_bearing_semi_resultants(state, kin0, kin1, dt, n_sub, fpar, ipar, work,
                                           work[o:o + N_OUT], work[o + N_OUT:o + N_OUT + nz])


@njit(inline="always")
def _carry_views(carry, nz):
    """Carried data of :func:`advance_bearing_semi_resultants` (``carry[0]`` = steps since the last direct
    evaluation): ring kinematics and integrated state at the end of the last step, and per roller the
    traction coefficients and slopes, the inner load and the log stiffness factor of its end-of-step pass."""
    ns = 4 * nz + 2
    kin = carry[1:1 + N_KIN]
    st = carry[1 + N_KIN:1 + N_KIN + ns]
    o = 1 + N_KIN + ns
    return (kin, st, carry[o:o + nz], carry[o + nz:o + 2 * nz], carry[o + 2 * nz:o + 3 * nz],
            carry[o + 3 * nz:o + 4 * nz], carry[o + 4 * nz:o + 5 * nz], carry[o + 5 * nz:o + 6 * nz])


@njit
def _carry_valid(carry, state, kin0, nz):
    """True when ``carry`` holds the end of the previous step for exactly this ``state`` and ring ``kin0``
    and fewer than :data:`CARRY_REFRESH` steps were carried (a fresh or foreign work buffer is never valid)."""
    c = carry[0]
    if not (c >= 1.0 and c < CARRY_REFRESH):
        return False
    kin, st, _a, _b, _c, _d, _e, _f = _carry_views(carry, nz)
    for i in range(N_KIN):
        if kin[i] != kin0[i]:
            return False
    for i in range(4 * nz + 2):
        if st[i] != state[i]:
            return False
    return True


@njit(inline="always")
def _exp_small(x):
    """``e^x`` [-]: for ``|x| < 1e-5`` (the change of the log stiffness factor ``g`` of docs/model.md §3.5 between
    two lagged loads) the cubic Taylor polynomial, whose truncation ``x⁴/24 < 5e-22`` is far below rounding;
    libm otherwise."""
    if abs(x) < 1e-5:
        return 1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6.0)))
    return math.exp(x)


@njit
def _rhs_lin_carried(y, trig, g, carry, fpar, ipar, dy, k_in, k_ou):
    """:func:`_rhs_lin` at the state and ring of the previous step's end-of-step pass, from its carried
    traction coefficients and inner loads; only the stiffness factor changed (new lagged loads): ``N_in =
    N_in,old e^{g − g_old}``. Identical to :func:`_rhs_lin` up to rounding."""
    nz = ipar[I_N_ROLLERS]
    m_r = fpar[P_M_ROLLER]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    cent = fpar[P_CENTRIFUGAL] * m_r * r_m
    sig_c = y[4 * nz]
    sigd_c = y[4 * nz + 1]
    cage_sum = 0.0
    pitch = 2.0 * math.pi / nz
    inv_orbit = 1.0 / (m_r * r_m)
    spin_gain = r_r / fpar[P_I_ROLLER]
    weight = m_r * fpar[P_GRAVITY]
    mu_c = fpar[P_MU_CAGE]
    _kin, _st, mu_in, sl_in, mu_ou, sl_ou, n_old, g_old = _carry_views(carry, nz)
    for j in range(nz):
        sigd = y[nz + j]
        thrd = y[3 * nz + j]
        n_in = n_old[j]
        if n_in > 0.0 and g[j] != g_old[j]:
            n_in *= _exp_small(g[j] - g_old[j])
        n_ou = n_in + cent * sigd * sigd
        f_in = mu_in[j] * n_in
        k_in[j] = sl_in[j] * n_in
        f_ou = mu_ou[j] * n_ou
        k_ou[j] = sl_ou[j] * n_ou
        cage_sum += _roller_rates(j, nz, y, sigd, thrd, trig[0, j], f_in, f_ou, sig_c, sigd_c, pitch, mu_c, weight,
                                  inv_orbit, spin_gain, fpar, dy)
    dy[4 * nz] = sigd_c
    dy[4 * nz + 1] = r_m * cage_sum / fpar[P_I_CAGE]                    # P-Eq.(13)


@njit
def _end_of_step(state, kin, fpar, ipar, trig, a_term, s_smooth, out, n_in, carry, scratch, s_in, s_ou, wd):
    """Ring resultants (P-Eq.(9), as :func:`bearing_resultants`) and the new lagged loads in one pass.

    The stiffness-excitation factor is evaluated with the lagged loads of the step just finished (``a_term``,
    ``s_smooth``), i.e. with the previous step's ``N_in`` as docs/model.md §3.5 item 4 states; ``trig`` belongs
    to ``state`` (incremental). The lagged loads are then set to the inner loads ``N_in`` of this pass. The
    pass also stores in ``carry`` what the next step's first stage needs (:func:`_rhs_lin_carried`): the
    traction coefficients with their slopes, the inner loads and stiffness factors, the state and the ring
    kinematics. ``scratch``: ≥ Z entries; ``s_in``, ``s_ou``, ``wd``: the fault slots (docs/faults.md), the
    first two filled by the step for the waviness beyond the single order.
    """
    nz = ipar[I_N_ROLLERS]
    kin_c, st_c, mu_in, sl_in, mu_ou, sl_ou, n_old, g_old = _carry_views(carry, nz)
    _stiffness_g_all(trig, a_term, s_smooth, fpar, ipar, g_old, scratch)
    if _extra_waviness(ipar) and ipar[I_STIFFNESS_MODE] != STIFF_OFF:
        _stiffness_g_extra(state, trig, kin[K_THETA], kin[K_BETA], a_term, s_in, s_ou, fpar, ipar, g_old)
    _extra_deviation_all(state, trig, kin[K_THETA], kin[K_BETA], fpar, ipar, wd)
    dev = _has_extra_deviation(ipar)
    ca = fpar[P_COS_ALPHA]
    orb_in = fpar[P_R_ORB_IN]
    orb_ou = fpar[P_R_ORB_OU]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    a = fpar[P_MU_A]
    b = fpar[P_MU_B]
    cc = fpar[P_MU_C]
    d = fpar[P_MU_D]
    r_in = fpar[P_R_IN]
    r_ou = fpar[P_R_OU]
    cent = fpar[P_CENTRIFUGAL] * fpar[P_M_ROLLER] * r_m
    thetad = kin[K_THETADOT]
    betad = kin[K_BETADOT]
    fxr = 0.0
    fzr = 0.0
    tr = 0.0
    fxh = 0.0
    fzh = 0.0
    th = 0.0
    for j in range(nz):
        s = trig[0, j]
        c = trig[1, j]
        sigd = state[nz + j]
        thrd = state[3 * nz + j]
        ni = _normal_load(s, c, trig[2, j], g_old[j], wd[j] if dev else 0.0, kin[K_X], kin[K_Z], fpar, ipar)
        no = ni + cent * sigd * sigd
        if ni > 0.0:
            mu_i, sl_i = _traction_lin(r_in * thetad - (orb_in * sigd + r_r * thrd), a, b, cc, d)
        else:
            mu_i = 0.0
            sl_i = 0.0
        mu_o, sl_o = _traction_lin((orb_ou * sigd - r_r * thrd) - r_ou * betad, a, b, cc, d)
        fi = mu_i * ni
        fo = mu_o * no
        nr = ni * ca   # radial part of a ball's normal load (cos α = 1 for rollers)
        nro = no * ca
        fxr -= nr * s + fi * c
        fzr -= nr * c - fi * s
        tr -= fi
        fxh += nro * s + fo * c
        fzh += nro * c - fo * s
        th += fo
        n_in[j] = ni
        state[4 * nz + 2 + j] = ni
        mu_in[j] = mu_i
        sl_in[j] = sl_i
        mu_ou[j] = mu_o
        sl_ou[j] = sl_o
        n_old[j] = ni
    out[R_FX_ROTOR] = fxr
    out[R_FZ_ROTOR] = fzr
    out[R_T_ROTOR] = fpar[P_R_IN] * tr
    out[R_FX_HOUSING] = fxh
    out[R_FZ_HOUSING] = fzh
    out[R_T_HOUSING] = fpar[P_R_OU] * th
    for i in range(N_KIN):
        kin_c[i] = kin[i]
    for i in range(4 * nz + 2):
        st_c[i] = state[i]


@njit
def advance_bearing_semi_resultants(state, kin0, kin1, dt, n_sub, fpar, ipar, work, out, n_in):
    """Advance the bearing over ``dt`` [s] with ``n_sub`` linearly implicit (Rosenbrock-W) sub-steps and
    return the ring resultants at the end state and ``kin1`` in ``out`` (layout ``R_*``) and the inner loads
    in ``n_in`` (:func:`_end_of_step`: one pass for the resultants and the lagged loads, with the end-of-step
    sines and cosines carried over incrementally instead of a fresh :func:`bearing_resultants`).

    The stiff part of the roller equations is the traction relaxation of the rates (docs/model.md §5.2, §5.6:
    ``λ ≈ 1e5 1/s``, which limits RK4 to ``h λ < 2.785``). Each sub-step linearises μ(ΔV) about the
    current state and treats that term implicitly with the two-stage, second-order ROS2 method
    (Verwer et al. 1999, SIAM J. Sci. Comput. 20:1456) with γ = 1 + 1/√2:

    ``(I − γhJ) k₁ = f(t_m, y_m)``, ``(I − γhJ) k₂ = f(t_m + h, y_m + h k₁) − 2k₁``,
    ``y_{m+1} = y_m + (3/2) h k₁ + (1/2) h k₂``,

    where ``J`` is block-diagonal: per roller the exact 2×2 Jacobian of ``(σ̈_j, θ̈_j)`` with respect to
    ``(σ̇_j, θ̇_j)`` through the traction and the pocket damping (:func:`_rate_matrices`), zero elsewhere
    (positions, cage, the weak load dependence of the traction on ``σ̇`` through the centrifugal term).
    ROS2 is second order for *any* ``J`` (a W-method, so the approximate Jacobian costs no order) and
    L-stable with the exact one, so the traction relaxation no longer limits the step; the remaining
    explicit part (pocket stiffness ≈ 1e4 rad/s, cage ≈ 1.5e4 rad/s, damped) is the stage-2 Heun update,
    accurate at ``h ω ≈ 0.15`` (10 µs). A falling traction slope (beyond the peak of μ) is left explicit
    (``μ'`` clipped at 0), which keeps ``det(I − γhJ) ≥ 1``. Stiffness-excitation factor, lagged loads,
    Hermite ring kinematics and incremental trig as in :func:`advance_bearing_work`; same ``work`` buffer
    (:func:`work_size`). Returns ``STATUS_OK`` or ``STATUS_NONFINITE``.

    Carried from one macro step to the next in ``work`` (:func:`_carry_views`): the end-of-step sines and
    cosines (rotated incrementally, evaluated afresh every :data:`CARRY_REFRESH` steps), and the end-of-step
    pass itself, which is the first stage of the next step (same state, same ring kinematics: the outer
    models evaluate ``kin0`` of a step exactly as ``kin1`` of the one before). Only the stiffness factor
    changes with the new lagged loads, so the first stage rescales the carried inner loads by
    ``e^{g − g_old}`` (:func:`_rhs_lin_carried`). A step whose ``state`` or ``kin0`` differ from the carried
    ones (a fresh or foreign buffer, a changed state) evaluates everything directly; the results agree to
    rounding either way.
    """
    nz = ipar[I_N_ROLLERS]
    ns = 4 * nz + 2
    ntot = ns + nz
    inner = ipar[I_RACE] == RACE_INNER
    race2 = ipar[I_RACE2]
    inner2 = race2 == RACE_INNER
    k1, k2, _k3, _k4, tmp, trig0, trig, a_term, s_smooth, g, r0, _rh, r1, o = _work_views(work, nz)
    s_in, s_ou, wd = _fault_views(work, nz)
    k_in = work[o:o + nz]
    k_ou = work[o + nz:o + 2 * nz]
    o += 2 * nz
    minv = work[o:o + 4 * nz].reshape((4, nz))
    o += 4 * nz
    carry = work[o:o + carry_size(nz)]
    for i in range(ns, ntot):
        tmp[i] = state[i]
    _stiffness_terms(state, fpar, ipar, a_term, s_smooth)
    extra_st = _extra_waviness(ipar) and ipar[I_STIFFNESS_MODE] != STIFF_OFF
    if extra_st:
        _stiffness_terms_extra(state, fpar, ipar, a_term, s_in, s_ou)
    reuse = _carry_valid(carry, state, kin0, nz)
    h = dt / n_sub
    gh = ROS2_GAMMA * h
    _ring(kin0, kin1, dt, 0.0, r1)
    for m in range(n_sub):
        for i in range(6):
            r0[i] = r1[i]
        _ring(kin0, kin1, dt, (m + 1.0) / n_sub, r1)
        ref0 = r0[2] if inner else r0[4]
        ref1 = (r1[2] if inner else r1[4]) - ref0
        ref21 = (r1[2] if inner2 else r1[4]) - (r0[2] if inner2 else r0[4])
        if m == 0 and not reuse:
            _trig_direct(state, r0[2], r0[4], fpar, ipar, trig0)
        elif m > 0:
            trig0[:, :] = trig
        _stiffness_g_all(trig0, a_term, s_smooth, fpar, ipar, g, _k4)
        if extra_st:
            _stiffness_g_extra(state, trig0, r0[2], r0[4], a_term, s_in, s_ou, fpar, ipar, g)
        if m == 0 and reuse:  # the first stage is the end-of-step pass of the previous step (same state and ring)
            _rhs_lin_carried(state, trig0, g, carry, fpar, ipar, k1, k_in, k_ou)
        else:
            _extra_deviation_all(state, trig0, r0[2], r0[4], fpar, ipar, wd)
            _rhs_lin(state, trig0, g, wd, r0[0], r0[1], r0[3], r0[5], fpar, ipar, k1, k_in, k_ou)
        _rate_matrices(k_in, k_ou, gh, fpar, ipar, minv)
        _apply_rate_matrices(k1, minv, nz)
        for i in range(ns):
            tmp[i] = state[i] + h * k1[i]
        _trig_increment(tmp, state, trig0, ref1, ipar, trig)
        if race2 != RACE_NONE:
            _trig_increment2(tmp, state, trig0, ref21, fpar, ipar, trig)
        _extra_deviation_all(tmp, trig, r1[2], r1[4], fpar, ipar, wd)
        _rhs(tmp, trig, g, wd, r1[0], r1[1], r1[3], r1[5], fpar, ipar, k2)
        for i in range(ns):
            k2[i] -= 2.0 * k1[i]
        _apply_rate_matrices(k2, minv, nz)
        ok = True
        for i in range(ns):
            tmp[i] = state[i]
            v = state[i] + h * (1.5 * k1[i] + 0.5 * k2[i])
            if not math.isfinite(v):
                ok = False
            state[i] = v
        if not ok:
            carry[0] = -1.0
            return STATUS_NONFINITE
        _trig_increment(state, tmp, trig0, ref1, ipar, trig)
        if race2 != RACE_NONE:
            _trig_increment2(state, tmp, trig0, ref21, fpar, ipar, trig)
    _end_of_step(state, kin1, fpar, ipar, trig, a_term, s_smooth, out, n_in, carry, k2, s_in, s_ou, wd)
    trig0[:, :] = trig  # carried to the next macro step with the state it belongs to
    carry[0] = carry[0] + 1.0 if reuse else 1.0
    return STATUS_OK
