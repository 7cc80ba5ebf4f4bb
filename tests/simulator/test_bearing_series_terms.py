"""Shortcuts of the stiffness excitation (docs/model.md §3.5) equal the full evaluation to rounding: the
truncated series of G, the small-argument exponential of the carried first stage, the shared term of the
rollers out of contact."""
import math

import numpy as np
import pytest

from racewave.simulator.core import bearing as cb
from racewave.simulator.core.bearing.contact import _series_terms
from racewave.simulator.core.bearing.semi import _exp_small
from racewave.simulator.core.bearing.equations import _stiffness_terms
from racewave.simulator.models.bearing import BearingModel

O_G = cb.P_ST_COEF + cb.ST_MAX_NP


def _horner(w, f, k):
    acc = np.zeros_like(w)
    for i in range(k - 1, -1, -1):
        acc = acc * w + f[O_G + i]
    return acc * w


@pytest.mark.parametrize("race,n_w,amp_um", [("inner", 17, 4.0), ("outer", 34, 16.0), ("inner", 39, 16.0)])
def test_truncated_log_factor_series_equals_all_terms(race, n_w, amp_um):
    """For |w| ≤ wabs the terms kept by _series_terms sum to the sum of all packed terms within 2 ulp; at the
    |w| of a few µm of waviness (≈ 2e-3) 6–8 of the 24 terms are kept, all of them at the series' range."""
    f, _i = BearingModel(race=race, wavenumber=n_w, wave_amplitude_m=amp_um * 1e-6).pack()
    n_g = int(f[cb.P_ST_NG])
    rng = np.random.default_rng(11)
    for wabs in (0.0, 1e-5, 1e-3, 2e-3, 1e-2, 0.1, f[cb.P_ST_WMAX]):
        k = _series_terms(wabs, f, O_G, n_g)
        assert 1 <= k <= n_g
        w = rng.uniform(-wabs, wabs, 20000)
        full = _horner(w, f, n_g)
        part = _horner(w, f, k)
        assert np.all(np.abs(part - full) <= 2 * np.spacing(np.abs(full)) + 1e-300)
    assert 6 <= _series_terms(2e-3, f, O_G, n_g) <= 8
    assert _series_terms(0.999 * f[cb.P_ST_WMAX], f, O_G, n_g) == n_g
    assert _series_terms(math.nan, f, O_G, n_g) == n_g


def test_small_exponential_equals_libm():
    """_exp_small (the carried stage's rescaling e^{g − g_old}) within 1 ulp of math.exp on both sides of its
    switch at |x| = 1e-5."""
    for x in np.concatenate([np.geomspace(1e-18, 3e-5, 400), -np.geomspace(1e-18, 3e-5, 400), [0.0, 0.2, -0.7]]):
        assert abs(_exp_small(x) - math.exp(x)) <= np.spacing(math.exp(x))


def test_load_terms_of_rollers_out_of_contact_are_the_floored_ones():
    """_stiffness_terms gives every roller the load term of _load_term of its lagged load, bit for bit, with
    rollers below, at and above the load floor."""
    m = BearingModel(race="inner", wavenumber=17, wave_amplitude_m=4e-6)
    f, i = m.pack()
    nz = int(i[cb.I_N_ROLLERS])
    state = np.zeros(m.state_size)
    q = np.linspace(-10.0, 3e4, nz)
    q[3] = f[cb.P_Q_FLOOR]
    q[4] = np.nextafter(f[cb.P_Q_FLOOR], np.inf)
    state[4 * nz + 2:5 * nz + 2] = q
    a = np.empty(nz)
    s = np.empty(nz)
    _stiffness_terms(state, f, i, a, s)
    assert np.array_equal(a, np.array([cb._load_term(x, f) for x in q]))
    assert len(set(a[q <= f[cb.P_Q_FLOOR]])) == 1
