"""Per-roller force laws of the detailed bearing (docs/model.md §3.2–§3.7; P-Eqs.(1), (4)–(7), (14)–(25)):
traction curve, waviness stiffness excitation, normal contact load, roller–cage force, the roller rates, and
the sines/cosines of the orbit angles and waviness phases (direct and incremental). SI units.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.simulator.core.bearing.layout import (
    I_N_ROLLERS, I_RACE, I_STIFFNESS_MODE, I_WAVENUMBER, P_ST_COEF, P_ST_NG, P_ST_NP, P_ST_WMAX, ST_MAX_NG,
    ST_MAX_NP, P_C_RC, P_CENTRIFUGAL, P_CLEARANCE, P_COMPL_RACE,
    P_COMPL_ROLLER, P_EXPONENT, P_INV_EXPONENT, P_K_RC, P_L_C, P_LOG_K_E, P_M_ROLLER, P_MU_A, P_MU_B, P_MU_C,
    P_MU_D, P_POCKET_GAP, P_Q_FLOOR, P_R_IN, P_R_M, P_R_OU, P_R_R, P_RW_CAP, P_ST_GAIN, P_ST_U1, P_ST_U2,
    P_ST_UW, P_WAVE_AMP, P_WAVE_OFFSET, P_WAVE_PHASE, RACE_INNER, RACE_NONE, STIFF_OFF, STIFF_SIGNED,
    I_RACE2, I_TAB_IN, I_TAB_N, I_TAB_OU, P_COS_ALPHA, P_R_ORB_IN, P_R_ORB_OU, P_STI_U1, P_STI_U2, P_STI_UW,
    P_STO_U1, P_STO_U2, P_STO_UW, P_W2_AMP, P_W2_GAIN, P_W2_N, P_W2_PHASE,
)
from racewave.simulator.core.bearing.faults import (
    _table_curvature,
)
from racewave.simulator.core.jit import njit


@njit(inline="always")
def _exp_neg(x):
    """``exp(−x)`` (libm; a short series was tried and is slower because of its divisions)."""
    return math.exp(-x)


@njit(inline="always")
def _log1p(u):
    """``ln(1 + u)`` accurate for small ``u`` (libm)."""
    return math.log1p(u)


@njit(inline="always")
def _traction(dv, a, b, c, d):
    """Traction coefficient μ(ΔV), odd extension of P-Eq.(5) (docs/model.md §3.6); ΔV [m/s]."""
    av = abs(dv)
    mu = (a + b * av) * _exp_neg(c * av) + d
    if dv < 0.0:
        return -mu
    return mu


@njit
def _log_compliance_sum(c1, c2, r_roller, r_race, r_eq, q, l_c):
    """``Σ_k C_k [ln(2R_k/b) − 0.093]`` of the tangent stiffness P-Eq.(22) (docs/model.md §3.5 item 3) [1/Pa].

    ``b = √(4 Q R_eq (C_1 + C_2)/(π L_c))`` is the contact half-width (P-Eq.(21)).
    """
    lnb = 0.5 * math.log(4.0 * q * r_eq * (c1 + c2) / (math.pi * l_c))
    return c1 * (math.log(2.0 * r_roller) - lnb - 0.093) + c2 * (math.log(2.0 * r_race) - lnb - 0.093)


@njit
def wavy_stiffness_ratio(phase, q, inner, fpar, mode, n_w):
    """Contact-stiffness ratio ``K_rw(wavy)/K_rw(smooth)`` of one roller–race contact (docs/model.md §3.5).

    Reference implementation (tests, plots; the integrator uses the algebraically identical compliance form
    of :func:`_compliance_factor`). ``phase`` = ``N_w σ_r + σ_0`` [rad]; ``q`` contact load [N] (floored at
    ``P_Q_FLOOR``); ``inner`` True for the convex inner race, False for the concave outer race; ``mode``
    STIFF_SIGNED or STIFF_LITERAL (STIFF_OFF gives 1).
    """
    if mode == STIFF_OFF or n_w == 0:
        return 1.0
    amp = fpar[P_WAVE_AMP]
    r_r = fpar[P_R_R]
    c1 = fpar[P_COMPL_ROLLER]
    c2 = fpar[P_COMPL_RACE]
    l_c = fpar[P_L_C]
    qq = q if q > fpar[P_Q_FLOOR] else fpar[P_Q_FLOOR]
    if inner:
        r0 = fpar[P_R_IN]
        req0 = 1.0 / (1.0 / r_r + 1.0 / r0)
    else:
        r0 = fpar[P_R_OU]
        req0 = 1.0 / (1.0 / r_r - 1.0 / r0)
    s0 = _log_compliance_sum(c1, c2, r_r, r0, req0, qq, l_c)
    k = n_w / r0  # wavenumber along the arc [1/m]
    if mode == STIFF_SIGNED:
        # signed total curvature to first order in Δ_w (docs/model.md §3.5 item 1)
        if inner:
            kappa = 1.0 / r0 + amp * k * k * math.sin(phase)
            req = 1.0 / (1.0 / r_r + kappa)
        else:
            kappa = 1.0 / r0 - amp * k * k * math.sin(phase)
            req = 1.0 / (1.0 / r_r - kappa)
        r_race = 1.0 / kappa
    else:
        # literal P-Eqs.(18)-(19): curvature of the wave alone, absolute value, radius capped
        cs = math.cos(phase)
        rho = abs(amp * k * k * math.sin(phase)) / (1.0 + amp * amp * k * k * cs * cs) ** 1.5
        cap = fpar[P_RW_CAP]
        r_race = cap if rho * cap <= 1.0 else 1.0 / rho
        req = r_r * r_race / (r_r + r_race)  # P-Eq.(21) as printed
    s = _log_compliance_sum(c1, c2, r_r, r_race, req, qq, l_c)
    return s0 / s


@njit
def _load_term(q, fpar):
    """``A = ½ ln(4 Q (C_1 + C_2)/(π L_c))`` [ln m] with the lagged load ``Q`` floored (docs/model.md §3.5 item 4)."""
    qq = q if q > fpar[P_Q_FLOOR] else fpar[P_Q_FLOOR]
    return 0.5 * math.log(4.0 * qq * (fpar[P_COMPL_ROLLER] + fpar[P_COMPL_RACE]) / (math.pi * fpar[P_L_C]))


@njit(inline="always")
def _log_sum(lnr_race, lnr_eq, a_term, fpar):
    """``Σ_k C_k [ln(2R_k/b) − 0.093]`` from ``ln R_race``, ``ln R_eq`` and ``A`` (``ln b = A + ½ ln R_eq``)."""
    lnb = a_term + 0.5 * lnr_eq
    return (fpar[P_COMPL_ROLLER] * (math.log(2.0 * fpar[P_R_R]) - lnb - 0.093)
            + fpar[P_COMPL_RACE] * (math.log(2.0) + lnr_race - lnb - 0.093))


@njit
def _smooth_log_sum(a_term, inner, fpar):
    """Log-compliance sum of the smooth race at the same load (denominator of the ratio)."""
    r_r = fpar[P_R_R]
    if inner:
        r0 = fpar[P_R_IN]
        req0 = 1.0 / (1.0 / r_r + 1.0 / r0)
    else:
        r0 = fpar[P_R_OU]
        req0 = 1.0 / (1.0 / r_r - 1.0 / r0)
    return _log_sum(math.log(r0), math.log(req0), a_term, fpar)


@njit(inline="always")
def _compliance_factor(sphi, cphi, a_term, s_smooth, inner, mode, n_w, fpar):
    """Factor ``(K_rw(smooth)/K_rw(wavy))^{1/n}`` on the wavy contact's compliance ``K^{−1/n}`` (docs/model.md §3.5).

    Same physics as :func:`wavy_stiffness_ratio` (``ratio = s_smooth/s``), with ``sin φ``, ``cos φ`` given.
    """
    amp = fpar[P_WAVE_AMP]
    r_r = fpar[P_R_R]
    if inner:
        r0 = fpar[P_R_IN]
    else:
        r0 = fpar[P_R_OU]
    k = n_w / r0
    if mode == STIFF_SIGNED:
        # s − s_smooth = ½(C_1 + C_2) ln(1 + u_1) − C_2 ln(1 + u_2) with the curvature change e sin φ:
        # inner κ = 1/R + e sin φ: u_1 = e sin φ/(1/R_r + 1/R), u_2 = e sin φ R; outer κ = 1/R − e sin φ:
        # u_1 = e sin φ/(1/R_r − 1/R), u_2 = −e sin φ R (same algebra as wavy_stiffness_ratio; the
        # constants P_ST_* are packed for the model's wavy race)
        e = fpar[P_ST_GAIN] * sphi
        c1 = fpar[P_COMPL_ROLLER]
        c2 = fpar[P_COMPL_RACE]
        w = (0.5 * (c1 + c2) * _log1p(e * fpar[P_ST_U1]) - c2 * _log1p(e * fpar[P_ST_U2])) / s_smooth
        return math.exp(_log1p(w) * fpar[P_INV_EXPONENT])
    else:
        rho = abs(amp * k * k * sphi) / (1.0 + amp * amp * k * k * cphi * cphi) ** 1.5
        cap = fpar[P_RW_CAP]
        r_race = cap if rho * cap <= 1.0 else 1.0 / rho
        lnrace = math.log(r_race)
        lnreq = math.log(r_r * r_race / (r_r + r_race))
    s = _log_sum(lnrace, lnreq, a_term, fpar)
    return math.exp(math.log(s / s_smooth) / fpar[P_EXPONENT])


@njit(inline="always")
def _factor_signed(e, s_smooth, u1, u2, fpar):
    """Compliance factor ``(K_rw(smooth)/K_rw(wavy))^{1/n}`` for a signed curvature change ``e`` [1/m] of a race
    with the constants ``u1``, ``u2`` [m] (as :func:`_compliance_factor`; docs/model.md §3.5 items 1–3)."""
    c1 = fpar[P_COMPL_ROLLER]
    c2 = fpar[P_COMPL_RACE]
    w = (0.5 * (c1 + c2) * _log1p(e * u1) - c2 * _log1p(e * u2)) / s_smooth
    return math.exp(_log1p(w) * fpar[P_INV_EXPONENT])


@njit(inline="always")
def _factor_literal(rho, a_term, s_smooth, fpar):
    """Compliance factor in the literal mode from the wave-only curvature ``ρ`` [1/m] (P-Eqs.(18)–(21))."""
    r_r = fpar[P_R_R]
    cap = fpar[P_RW_CAP]
    r_race = cap if rho * cap <= 1.0 else 1.0 / rho
    s = _log_sum(math.log(r_race), math.log(r_r * r_race / (r_r + r_race)), a_term, fpar)
    return math.exp(math.log(s / s_smooth) / fpar[P_EXPONENT])


@njit
def _stiffness_terms_extra(state, fpar, ipar, a_term, s_in, s_ou):
    """Load term ``A_j`` and the smooth-race log sums of both races from the lagged loads, for the waviness
    beyond the single order of ``I_RACE`` (a second single order, tables; docs/faults.md §1)."""
    nz = ipar[I_N_ROLLERS]
    s00_in = _smooth_log_sum(0.0, True, fpar)
    s00_ou = _smooth_log_sum(0.0, False, fpar)
    csum = fpar[P_COMPL_ROLLER] + fpar[P_COMPL_RACE]
    for j in range(nz):
        a_term[j] = _load_term(state[4 * nz + 2 + j], fpar)
        s_in[j] = s00_in - csum * a_term[j]
        s_ou[j] = s00_ou - csum * a_term[j]


@njit(inline="always")
def _extra_waviness(ipar):
    """Waviness beyond the single order of ``I_RACE``: a second single-order race or a table."""
    return ipar[I_RACE2] != RACE_NONE or ipar[I_TAB_IN] != 0 or ipar[I_TAB_OU] != 0


@njit
def _stiffness_g_extra(y, trig, theta, beta, a_term, s_in, s_ou, fpar, ipar, g):
    """Add the stiffness excitation of the waviness beyond the single order of ``I_RACE`` to the log factors
    ``g`` (docs/faults.md §1): with ``u_o = Σ a_race (f_race − 1)/(a_in + a_ou)`` over those races (compliance
    factor ``f`` of the second single order or of the table at the roller's race angle) and ``1 + u = e^{−g/n}``
    of the single order, ``g ← −n ln(1 + u + u_o) = g − n ln(1 + u_o e^{g/n})``."""
    nz = ipar[I_N_ROLLERS]
    mode = ipar[I_STIFFNESS_MODE]
    if mode == STIFF_OFF or not _extra_waviness(ipar):
        return
    n_exp = fpar[P_EXPONENT]
    r2 = ipar[I_RACE2]
    n_tab = ipar[I_TAB_N]
    for j in range(nz):
        uo = 0.0
        if r2 != RACE_NONE:
            inner = r2 == RACE_INNER
            r0 = fpar[P_R_IN] if inner else fpar[P_R_OU]
            s0 = s_in[j] if inner else s_ou[j]
            if mode == STIFF_SIGNED:
                f = _factor_signed(fpar[P_W2_GAIN] * trig[4, j], s0, fpar[P_STI_U1] if inner else fpar[P_STO_U1],
                                   fpar[P_STI_U2] if inner else fpar[P_STO_U2], fpar)
            else:
                k = fpar[P_W2_N] / r0
                amp = fpar[P_W2_AMP]
                rho = abs(amp * k * k * trig[4, j]) / (1.0 + amp * amp * k * k * trig[5, j] * trig[5, j]) ** 1.5
                f = _factor_literal(rho, a_term[j], s0, fpar)
            uo += (fpar[P_STI_UW] if inner else fpar[P_STO_UW]) * (f - 1.0)
        for race in range(2):
            off = ipar[I_TAB_IN] if race == 0 else ipar[I_TAB_OU]
            if off == 0:
                continue
            r0 = fpar[P_R_IN] if race == 0 else fpar[P_R_OU]
            s0 = s_in[j] if race == 0 else s_ou[j]
            e, sl = _table_curvature(fpar, off, n_tab, y[j] - (theta if race == 0 else beta))
            if mode == STIFF_SIGNED:
                f = _factor_signed(e, s0, fpar[P_STI_U1] if race == 0 else fpar[P_STO_U1],
                                   fpar[P_STI_U2] if race == 0 else fpar[P_STO_U2], fpar)
            else:
                slope = sl / r0
                f = _factor_literal(abs(e) / (1.0 + slope * slope) ** 1.5, a_term[j], s0, fpar)
            uo += (fpar[P_STI_UW] if race == 0 else fpar[P_STO_UW]) * (f - 1.0)
        g[j] -= n_exp * _log1p(uo * math.exp(g[j] / n_exp))


def stiffness_series(gain, u1, u2, c1, c2, exponent, uw, tol=1e-18):
    """Coefficients of the two power series that evaluate the signed stiffness excitation (docs/model.md §3.5).

    The log factor of the wavy contact's coefficient, ``g = ln(K_ew/K_e) = −n ln(1 + u)`` (see
    :func:`_stiffness_g`), is ``g = G(w)``, ``w = P(sin φ)/s_0(Q)`` with

    ``P(s) = ½(C_1 + C_2) ln(1 + e U_1 s) − C_2 ln(1 + e U_2 s)`` (``e`` = ``gain``, the curvature change per
    unit ``sin φ`` [1/m]; ``U_1``, ``U_2`` [m] as ``P_ST_U1``, ``P_ST_U2``; ``C_1``, ``C_2`` [1/Pa]) and
    ``G(w) = −n ln(1 + u_w((1 + w)^{1/n} − 1))`` (``n`` = ``exponent``, ``u_w`` = ``uw``).

    ``P`` has the Taylor coefficients ``p_k = (−1)^{k+1}/k [½(C_1 + C_2)(eU_1)^k − C_2 (eU_2)^k]`` and converges
    on ``|s| ≤ 1`` when ``r = max |eU_i| < 1``; as many are kept as make the next term smaller than ``tol``
    times the first (none when ``r > 0.35``: the kernel then evaluates the two logarithms). ``G``'s
    coefficients (:func:`log_factor_series`) depend on ``n`` and ``u_w`` only. Returns ``(p, g, w_max)``.
    Plain numpy, once per configuration.
    """
    alpha = 0.5 * (c1 + c2)
    r = max(abs(gain * u1), abs(gain * u2))
    p = []
    if 0.0 < r <= 0.35:
        for k in range(1, ST_MAX_NP + 1):
            p.append((-1.0) ** (k + 1) / k * (alpha * (gain * u1) ** k - c2 * (gain * u2) ** k))
            if r ** k / k < tol * r:
                break
        else:
            p = []
    g, w_max = log_factor_series(float(exponent), float(uw))
    return np.array(p, dtype=float), g.copy(), w_max


_LOG_FACTOR_SERIES: dict = {}


def log_factor_series(exponent, uw):
    """Taylor coefficients ``g_1 .. g_K`` (``K`` = :data:`ST_MAX_NG`) of ``G(w) = −n ln(1 + u_w((1 + w)^{1/n} − 1))``
    and the ``|w|`` up to which their sum agrees with ``G`` to 3e-16 relative (checked against ``G`` in
    extended precision on a grid of both signs; the kernel uses the direct formula beyond). Composed from the
    binomial series of ``(1 + w)^{1/n} − 1`` and the series of ``ln(1 + z)``; kept per ``(n, u_w)``.
    """
    key = (exponent, uw)
    if key in _LOG_FACTOR_SERIES:
        return _LOG_FACTOR_SERIES[key]
    kmax = ST_MAX_NG
    q = 1.0 / exponent
    y = np.zeros(kmax + 1)
    b = 1.0
    for k in range(1, kmax + 1):
        b *= (q - k + 1) / k
        y[k] = b
    z = uw * y
    zm = z.copy()
    g = np.zeros(kmax + 1)
    for m in range(1, kmax + 1):
        g += (-1.0) ** (m + 1) / m * zm
        zm = np.convolve(zm, z)[:kmax + 1]
    g = -exponent * g[1:]
    w = np.geomspace(1e-6, 0.5, 300)
    w = np.concatenate([w, -w])
    ser = np.zeros_like(w)
    for k in range(kmax - 1, -1, -1):
        ser = ser * w + g[k]
    ser *= w
    wl = w.astype(np.longdouble)
    nl = np.longdouble(exponent)
    ex = -nl * np.log1p(np.longdouble(uw) * np.expm1(np.log1p(wl) / nl))
    bad = np.abs(ser.astype(np.longdouble) - ex) > 3e-16 * np.abs(ex)
    w_max = float(np.min(np.abs(w[bad]))) if bad.any() else 0.5
    w_max = float(np.max(np.abs(w[(np.abs(w) < w_max)]), initial=0.0))
    _LOG_FACTOR_SERIES[key] = (g, w_max)
    return g, w_max


@njit(inline="always")
def _series(x, fpar, o, k):
    """``Σ_{i=1..k} fpar[o+i−1] x^i`` (Horner)."""
    acc = 0.0
    for i in range(o + k - 1, o - 1, -1):
        acc = acc * x + fpar[i]
    return acc * x


@njit(inline="always")
def _stiffness_g(sphi, cphi, a_term, s_smooth, fpar, ipar):
    """Log stiffness factor ``g = ln(K_ew/K_e) = −n ln(1 + u)`` of one roller's wavy contact (0 when inactive).

    ``u = a_w (f − 1)/(a_in + a_ou)`` with the compliance factor ``f`` of :func:`_compliance_factor` (``a =
    K^{−1/n}``), so that the corrected P-Eq.(24) reads ``K_ew = K_e (1 + u)^{−n} = K_e e^g``. In the signed
    mode ``g = G(P(sin φ)/s_0)`` is evaluated by the power series of :func:`stiffness_series` (packed in
    ``fpar``; exact to rounding, a few multiply–adds instead of four logarithms and an exponential), with the
    direct formula outside their range.
    """
    race = ipar[I_RACE]
    mode = ipar[I_STIFFNESS_MODE]
    if race == RACE_NONE or mode == STIFF_OFF:
        return 0.0
    if mode == STIFF_SIGNED:
        n_p = int(fpar[P_ST_NP])
        if n_p > 0:
            w = _series(sphi, fpar, P_ST_COEF, n_p) / s_smooth
        else:
            e = fpar[P_ST_GAIN] * sphi
            c1 = fpar[P_COMPL_ROLLER]
            c2 = fpar[P_COMPL_RACE]
            w = (0.5 * (c1 + c2) * _log1p(e * fpar[P_ST_U1]) - c2 * _log1p(e * fpar[P_ST_U2])) / s_smooth
        if abs(w) < fpar[P_ST_WMAX]:
            return _series(w, fpar, P_ST_COEF + ST_MAX_NP, int(fpar[P_ST_NG]))
        factor = math.exp(_log1p(w) * fpar[P_INV_EXPONENT])
    else:
        factor = _compliance_factor(sphi, cphi, a_term, s_smooth, race == RACE_INNER, mode, ipar[I_WAVENUMBER],
                                    fpar)
    return -fpar[P_EXPONENT] * _log1p(fpar[P_ST_UW] * (factor - 1.0))


#: bound on the relative size of the dropped tail of ``G``'s series (:func:`_series_terms`), 2^-60
SERIES_TAIL = 2.0 ** -60


@njit(inline="always")
def _series_terms(wabs, fpar, o, k):
    """Number of terms of ``G(w) = Σ_{i=1..k} g_i w^i`` (coefficients at ``fpar[o:o+k]``) that represent it to
    :data:`SERIES_TAIL` relative for every ``|w| ≤ wabs`` (``wabs < 1``; docs/model.md §3.5).

    The dropped terms ``i > K`` sum to at most ``g_max wabs^{K+1}/(1 − wabs)`` with ``g_max = max_{i≥2} |g_i|``,
    against the leading term ``|g_1 w|``; the smallest ``K`` with ``(g_max/|g_1|) wabs^K/(1 − wabs)`` below the
    bound is kept. The terms beyond it are far below rounding (2^-53), so the sum is that of all ``k`` terms to
    rounding; the waviness of a few µm gives ``|w| ~ 1e-3`` and 6–8 of the ``k`` terms.
    """
    g1 = abs(fpar[o])
    if not (wabs < 1.0) or g1 == 0.0:
        return k
    gmax = 0.0
    for i in range(1, k):
        if abs(fpar[o + i]) > gmax:
            gmax = abs(fpar[o + i])
    lim = SERIES_TAIL * g1 * (1.0 - wabs)
    bound = gmax * wabs
    n = 1
    while n < k and bound > lim:
        bound *= wabs
        n += 1
    return n


@njit
def _stiffness_g_all(trig, a_term, s_smooth, fpar, ipar, g, w):
    """:func:`_stiffness_g` for every roller into ``g`` (``w``: scratch of ≥ Z entries). In the signed mode with
    its series packed, both series are evaluated across the rollers (Horner over the coefficients, the rollers
    innermost: the loops vectorise); a roller outside the series' range gets the direct formula."""
    nz = ipar[I_N_ROLLERS]
    if ipar[I_RACE] == RACE_NONE or ipar[I_STIFFNESS_MODE] == STIFF_OFF:
        for j in range(nz):
            g[j] = 0.0
        return
    n_p = int(fpar[P_ST_NP])
    if ipar[I_STIFFNESS_MODE] != STIFF_SIGNED or n_p == 0:
        for j in range(nz):
            g[j] = _stiffness_g(trig[2, j], trig[3, j], a_term[j], s_smooth[j], fpar, ipar)
        return
    sphi = trig[2]
    c = fpar[P_ST_COEF + n_p - 1]
    for j in range(nz):
        w[j] = c
    for k in range(n_p - 2, -1, -1):
        c = fpar[P_ST_COEF + k]
        for j in range(nz):
            w[j] = w[j] * sphi[j] + c
    wabs = 0.0
    for j in range(nz):
        w[j] = w[j] * sphi[j] / s_smooth[j]
        if abs(w[j]) > wabs:  # a NaN is never larger: such a roller gets the direct formula below
            wabs = abs(w[j])
    o = P_ST_COEF + ST_MAX_NP
    n_g = _series_terms(wabs, fpar, o, int(fpar[P_ST_NG]))
    c = fpar[o + n_g - 1]
    for j in range(nz):
        g[j] = c
    for k in range(n_g - 2, -1, -1):
        c = fpar[o + k]
        for j in range(nz):
            g[j] = g[j] * w[j] + c
    for j in range(nz):
        g[j] *= w[j]
    wmax = fpar[P_ST_WMAX]
    for j in range(nz):
        if not abs(w[j]) < wmax:  # beyond the series' range (or NaN): the direct formula
            g[j] = -fpar[P_EXPONENT] * _log1p(fpar[P_ST_UW] * (math.exp(_log1p(w[j]) * fpar[P_INV_EXPONENT]) - 1.0))


@njit(inline="always")
def _normal_load(s, c, sphi, g, xd, kin_x, kin_z, fpar, ipar):
    """Normal contact load ``N_in = K_ew [δ]_+^n = K_e e^g [δ]_+^n`` [N] of one roller (P-Eqs.(23)–(25),
    corrected P-Eq.(24)); ``g`` is the log stiffness factor of :func:`_stiffness_g` (0 on a smooth race),
    ``xd`` [m] the radial deviation beyond the single order of ``I_RACE`` (second order, tables, defects;
    :func:`simulator.core.bearing.faults._extra_deviation_all`); the normal approach is ``cos α`` times the
    radial one (``cos α = 1`` for rollers, docs/faults.md §4)."""
    delta = kin_x * s + kin_z * c - 0.5 * fpar[P_CLEARANCE]
    if ipar[I_RACE] != RACE_NONE:
        delta += fpar[P_WAVE_OFFSET] + fpar[P_WAVE_AMP] * sphi            # P-Eqs.(14), (25)
    delta += xd                                                         # docs/faults.md §1–§2
    delta *= fpar[P_COS_ALPHA]
    if delta <= 0.0:
        return 0.0
    return math.exp(fpar[P_LOG_K_E] + fpar[P_EXPONENT] * math.log(delta) + g)


@njit(inline="always")
def _roller(s, c, sphi, u, xd, sigd, thrd, kin_x, kin_z, thetad, betad, fpar, ipar):
    """``(N_in, N_ou, F_in, F_ou)`` [N] of one roller (P-Eqs.(1), (4), (5), (23); docs/model.md §3.2, §3.6).

    Sliding velocities ``ΔV_in = R_in θ̇ − (R_oi σ̇ + R_r θ̇_r)``, ``ΔV_ou = (R_oo σ̇ − R_r θ̇_r) − R_ou β̇`` with the
    orbit radii ``R_oi = R_in + R_r``, ``R_oo = R_ou − R_r`` (both ``R_m`` for rollers, docs/faults.md §4).
    """
    n_in = _normal_load(s, c, sphi, u, xd, kin_x, kin_z, fpar, ipar)
    n_ou = n_in + fpar[P_CENTRIFUGAL] * fpar[P_M_ROLLER] * sigd * sigd * fpar[P_R_M]
    r_m = fpar[P_R_M]
    r_r = fpar[P_R_R]
    a = fpar[P_MU_A]
    b = fpar[P_MU_B]
    cc = fpar[P_MU_C]
    d = fpar[P_MU_D]
    if n_in > 0.0:
        dv_in = fpar[P_R_IN] * thetad - (fpar[P_R_ORB_IN] * sigd + r_r * thrd)
        f_in = _traction(dv_in, a, b, cc, d) * n_in
    else:
        f_in = 0.0
    dv_ou = (fpar[P_R_ORB_OU] * sigd - r_r * thrd) - fpar[P_R_OU] * betad
    f_ou = _traction(dv_ou, a, b, cc, d) * n_ou
    return n_in, n_ou, f_in, f_ou


@njit(inline="always")
def _cage_force(j, pitch, sig, sigd, sig_c, sigd_c, fpar):
    """Roller–cage force ``N_c`` [N] of roller ``j`` (P-Eq.(6), docs/model.md §3.7); ``pitch`` = 2π/Z."""
    rel = sig - sig_c - pitch * j
    gap = fpar[P_POCKET_GAP]
    if gap > 0.0:
        half = 0.5 * gap / fpar[P_R_M]
        if rel > half:
            rel -= half
        elif rel < -half:
            rel += half
        else:
            return 0.0
    return fpar[P_K_RC] * rel + fpar[P_C_RC] * (sigd - sigd_c)


@njit(inline="always")
def _roller_rates(j, nz, y, sigd, thrd, s, f_in, f_ou, sig_c, sigd_c, pitch, mu_c, weight, inv_orbit, spin_gain,
                  fpar, dy):
    """Write the state rates of roller ``j`` into ``dy`` and return its cage force ``N_c`` [N].

    ``f_in``, ``f_ou`` [N] are the race traction forces, ``s`` = sin σ_j; roller orbit P-Eq.(10) and spin
    P-Eq.(11) (docs/model.md §3.8) with the cage friction of P-Eq.(7) opposing the spin relative to the cage (§3.7).
    """
    n_c = _cage_force(j, pitch, y[j], sigd, sig_c, sigd_c, fpar)
    f_c = mu_c * abs(n_c)                                        # P-Eq.(7), docs/model.md §3.7
    if thrd + sigd_c < 0.0:
        f_c = -f_c
    dy[j] = sigd
    dy[nz + j] = (f_in - f_ou - n_c - weight * s) * inv_orbit      # P-Eq.(10)
    dy[2 * nz + j] = thrd
    dy[3 * nz + j] = spin_gain * (f_in + f_ou - f_c)               # P-Eq.(11)
    return n_c


@njit
def _trig_direct(y, theta, beta, fpar, ipar, trig):
    """``trig[0..3, j]`` = sin σ_j, cos σ_j, sin φ_j, cos φ_j with the waviness phase φ (P-Eq.(17))."""
    nz = ipar[I_N_ROLLERS]
    race = ipar[I_RACE]
    n_w = ipar[I_WAVENUMBER]
    ref = theta if race == RACE_INNER else beta
    for j in range(nz):
        trig[0, j] = math.sin(y[j])
        trig[1, j] = math.cos(y[j])
        if race != RACE_NONE:
            phase = n_w * (y[j] - ref) + fpar[P_WAVE_PHASE]
            trig[2, j] = math.sin(phase)
            trig[3, j] = math.cos(phase)
        else:
            trig[2, j] = 0.0
            trig[3, j] = 1.0
    race2 = ipar[I_RACE2]
    if race2 != RACE_NONE:  # a second single-order race: rows 4–5 (docs/faults.md §1)
        ref2 = theta if race2 == RACE_INNER else beta
        for j in range(nz):
            phase = fpar[P_W2_N] * (y[j] - ref2) + fpar[P_W2_PHASE]
            trig[4, j] = math.sin(phase)
            trig[5, j] = math.cos(phase)


@njit(inline="always")
def _rotate(s0, c0, d):
    """``(sin(a + d), cos(a + d))`` from ``sin a``, ``cos a``; Taylor series for small ``d`` (error < 1e-17)."""
    if abs(d) < 0.05:
        d2 = d * d
        # multiplications by the reciprocal factorial ratios (no divisions in the hot path)
        sd = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))))
        cd = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))))
    else:
        sd = math.sin(d)
        cd = math.cos(d)
    return s0 * cd + c0 * sd, c0 * cd - s0 * sd


@njit
def _trig_increment(y, y0, trig0, dref, ipar, trig):
    """Stage trig values from the sub-step start ``y0``/``trig0``; ``dref`` = change of the race angle."""
    nz = ipar[I_N_ROLLERS]
    race = ipar[I_RACE]
    n_w = ipar[I_WAVENUMBER]
    for j in range(nz):
        d = y[j] - y0[j]
        trig[0, j], trig[1, j] = _rotate(trig0[0, j], trig0[1, j], d)
        if race != RACE_NONE:
            trig[2, j], trig[3, j] = _rotate(trig0[2, j], trig0[3, j], n_w * (d - dref))


@njit
def _trig_increment2(y, y0, trig0, dref2, fpar, ipar, trig):
    """Rows 4–5 (second single-order race, docs/faults.md §1) of :func:`_trig_increment`; ``dref2`` = change of
    that race's angle."""
    nz = ipar[I_N_ROLLERS]
    n_w = fpar[P_W2_N]
    for j in range(nz):
        trig[4, j], trig[5, j] = _rotate(trig0[4, j], trig0[5, j], n_w * (y[j] - y0[j] - dref2))
