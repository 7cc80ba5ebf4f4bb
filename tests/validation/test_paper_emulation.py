"""The paper-emulation configuration: P-Eqs.(18)–(21) read literally (docs/model.md §3.5, docs/locomotive.md
"Two stiffness-excitation modes").

Closed form. Read literally, P-Eq.(18) takes the curvature of the wave alone, ``ρ_w = |Δ_w k² sin φ|`` (to
first order, ``k = N_w/R``), so ``ln R_w = −ln(Δ_w k²) − ln|sin φ|``, and P-Eq.(20) puts ``ln R_w`` into the
race term of the contact compliance: ``s(φ) = const + C_2 ln R_w`` (``C_2 = (1 − ν²)/E`` of the race; the
``R_eq`` term changes by ``R_r/R_w`` ≤ 0.4 %). With ``−ln|sin φ| = ln 2 + Σ_{k≥1} cos(2kφ)/k`` the compliance
of the wavy contact is a train of sharp peaks (stiffness dips) whose Fourier coefficients at the even orders
``2k`` of the wave phase are exactly ``C_2/k`` — falling off only as 1/k, which is what puts the 8th–12th
WPF harmonics into the housing response. The cap on ``R_w`` truncates the logarithm where
``|sin φ| < 1/(cap Δ_w k²)``: at 1 m (the old default) that is every angle for N_w = 17, 4 µm (a constant),
at 1000 m only ±0.0025 rad (inner) around each zero, which leaves the high-band orders within 2.1 % (inner,
8–12 × WPF) and 4.6 % (outer, 12–16 × RPFO) of the uncapped series.

The slow test checks the step-size convergence of the emulated high band (sharp stiffness dips are what an
explicit scheme resolves worst) and that the high-band claim of P §3.1–3.2 holds in the emulation on the
same runs on which the default fails it (tests/validation/test_paper_trends.py, strict xfail).
"""
import math

import numpy as np
import pytest

from racewave.simulator.core import bearing as cb
from racewave.simulator.models.bearing import BearingModel

LOAD_N = 18e3  # about the most loaded roller at the locomotive's 75 kN DE load (docs/model.md §7.5 T4)


def _compliance_series(race, cap_m, n_w=17, amp_m=4e-6, n=2**15):
    """``s(φ)/C_2`` over one wave period and its cosine Fourier coefficients (index = order of φ)."""
    m = BearingModel(race=race, wavenumber=n_w, wave_amplitude_m=amp_m, stiffness_excitation="literal",
                     wave_radius_cap_m=min(cap_m, 1e3))
    f, _ = m.pack()
    f[cb.P_RW_CAP] = cap_m  # the model accepts caps up to 1e3 m; the kernel takes any value
    inner = race == "inner"
    a = cb._load_term(LOAD_N, f)
    s0 = cb._smooth_log_sum(a, inner, f)
    phi = np.arange(n) * 2 * math.pi / n
    ratio = np.array([cb.wavy_stiffness_ratio(p, LOAD_N, inner, f, cb.STIFF_LITERAL, n_w) for p in phi])
    s = s0 / ratio / f[cb.P_COMPL_RACE]
    coef = np.fft.rfft(s).real * 2 / n
    return s, coef


@pytest.mark.parametrize("race", ["inner", "outer"])
def test_literal_compliance_is_a_log_sine_train_with_1_over_k_harmonics(race):
    _s, c = _compliance_series(race, 1e6)  # effectively uncapped: truncation only within 2e-6 rad of a zero
    for k in range(1, 9):  # orders 2..16 of the wave phase (N_w = 17: 2..16 x WPF inner, x RPFO outer)
        assert c[2 * k] * k == pytest.approx(1.0, rel=5e-3), (k, c[2 * k])
    assert np.max(np.abs(c[1:34:2])) < 1e-9  # |sin| has no odd orders: the modulation repeats twice per wave


def test_one_metre_cap_makes_the_literal_mode_a_constant():
    s, _c = _compliance_series("inner", 1.0)
    assert np.ptp(s) < 1e-9 * np.mean(s)


@pytest.mark.parametrize("race, orders, tol", [("inner", (8, 10, 12), 0.025), ("outer", (12, 14, 16), 0.05)])
def test_thousand_metre_cap_is_near_the_uncapped_limit_in_the_high_band(race, orders, tol):
    """The emulation's 1000 m cap trims the high-band orders of the compliance by ≤ 2.1 % (inner, 8–12 x WPF)
    and ≤ 4.6 % (outer, 12–16 x RPFO: the outer race's wave is longer, ``1/(Δ_w k²)`` larger); a 100 m cap would
    cut them by 8–17 %."""
    orders = np.array(orders)
    _s, c3 = _compliance_series(race, 1e3)
    _s, c6 = _compliance_series(race, 1e6)
    _s, c2 = _compliance_series(race, 1e2)
    assert np.all(np.abs(c3[orders] / c6[orders] - 1) < tol)
    assert np.all(c2[orders] / c6[orders] < 0.93)


def _line(x, fs, f0, tol=0.005):
    """Single-sided Hann amplitude of the strongest bin within ±max(tol·f0, 2 bins) of f0."""
    x = np.asarray(x) - np.mean(x)
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
    f = np.fft.rfftfreq(x.size, 1 / fs)
    return float(np.max(spec[np.abs(f - f0) <= max(tol * f0, 2 * (f[1] - f[0]))]))


@pytest.mark.slow
def test_emulated_high_band_converges_when_both_steps_are_halved():
    """Halving the Zhai step and the bearing sub-step (and the RK4 rule's ρ, as T9 does) changes the 8th–12th
    WPF lines of the DE housing acceleration by < 5 % (inner 17, 4 µm, emulation). Measured: ≤ 3.2 % (the
    weak odd 9th line), ≤ 1.9 % on the even 8/10/12 lines; a third run at 2.5 µs lands within 0.5 % of 5 µs."""
    from racewave.simulator.models import locomotive as L

    common = dict(duration_s=1.0, transient_s=0.25, seed=0, race="inner", wavenumber=17, amplitude_um=4.0)
    lines = []
    for dt in (1e-5, 5e-6):
        cfg = L.LocomotiveConfig.from_dict({"numerics": {"stiff_rho": 1.5 * dt / 1e-5}},
                                           base=L.get_preset("hx-paper-emulation"))
        r = L.simulate_locomotive(cfg, dt_s=dt, dt_bearing_s=dt, **common)
        wpf = r.scalars["bpfi_hz"]
        lines.append({ch: np.array([_line(r.signals[ch], r.fs_hz, k * wpf) for k in range(8, 13)])
                      for ch in ("de_housing_acc_z", "de_housing_acc_x")})
    for ch in lines[0]:
        rel = np.abs(lines[0][ch] / lines[1][ch] - 1)
        print(f"\n{ch}: 8-12 x WPF {np.round(lines[1][ch], 4)} m/s^2, change on halving {np.round(rel * 100, 2)} %")
        assert np.all(rel < 0.05), (ch, rel)


@pytest.mark.slow
@pytest.mark.parametrize("race, n", [("inner", 17), ("inner", 34), ("outer", 17), ("outer", 34)])
def test_emulation_reproduces_the_high_band_claim(race, n):
    """P §3.1–3.2 (docs/model.md §7.4 items 3–4) on the runs of tests/validation/test_paper_trends.py, where the default
    fails it (strict xfail there): in the emulation the 8th–12th WPF (11th–16th RPFO) harmonics — the even ones for
    N_w = 34 — carry more of the 2–3.6 kHz power of the DE housing acceleration than GMF 3–5. Measured (z): 0.66–0.74
    against 0.02–0.14 (default: 0.002–0.15 against 0.19–0.83)."""
    from racewave.simulator.models import locomotive as L

    from _paper import RUN, band_power, freqs

    r = L.simulate_locomotive(L.get_preset("hx-paper-emulation"), race=race, wavenumber=n, amplitude_um=4.0, **RUN)
    _fs, _fc, wpf, rpfo, gmf = freqs(r)
    base = wpf if race == "inner" else rpfo
    ks = [k for k in range(1, 20) if 2000 < k * base < 3600 and (n == 17 or k % 2 == 0)]
    for ch in ("de_housing_acc_z", "de_housing_acc_x"):
        x = r.signals[ch]
        wav = band_power(x, r.fs_hz, [k * base for k in ks])
        mesh = band_power(x, r.fs_hz, [k * gmf for k in (3, 4, 5)])
        print(f"\nemulation {race} {n} {ch}: 2-3.6 kHz power share waviness {wav:.3f}, GMF {mesh:.3f}")
        assert wav > 2 * mesh, (ch, wav, mesh)
