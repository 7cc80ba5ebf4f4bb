"""Feature tables for race-waviness classifiers: windows (or a scored record) → pandas DataFrame.

The extractor is a scikit-learn transformer (:class:`WavinessFeatures`) so that extraction, scaling
and the model sit in one :class:`sklearn.pipeline.Pipeline` (DESIGN.md, scikit-learn house style).
It learns nothing from the data: ``fit`` only records the feature names and the training domain
(sampling rates, shaft speeds, window length), so extracting features once before a cross-validation
is exactly equivalent to extracting them inside every fold (no leakage is possible through it).

Input ``X`` is a *window table* (:func:`window_table`): a DataFrame with one row per window and the
columns ``signal`` (1-D float64 array, acceleration [m/s²]), ``fs_hz`` [Hz] and ``shaft_hz`` [Hz].

Why orders. Every line of interest scales with the shaft frequency ``f_s`` (P-Table 1; docs/model.md §7.2):
the wave passage frequency of inner-race waviness ``WPF = Z(f_s − f_c)``, the roller pass frequency of
the outer race ``RPFO = Z f_c`` (``f_c = (f_s/2)(1 − γ)``, Harris & Kotzalas 2007 ch. 8), the gear mesh
frequency ``GMF = z_p f_s`` and the shaft sidebands ``q·WPF ± f_s`` of inner-race waviness of order
``qZ ± 1`` (docs/model.md §7.3). Expressed in orders of ``f_s`` (WPF/f_s = (Z/2)(1 + γ), RPFO/f_s = (Z/2)(1 − γ))
and in dB relative to the window's own RMS or local noise floor, the features carry across speeds
and sensor gains, so a model trained at some speeds applies at others.

Feature groups (all dimensionless):

* time domain — log10 RMS [log10(m/s²)], crest factor, kurtosis (Pearson, 3 for a Gaussian),
  skewness, peak-to-peak over RMS;
* harmonic lines — for ``k = 1..n_harmonics`` of WPF and RPFO, ``1..n_gmf_harmonics`` of GMF and
  ``1..3`` of the shaft: the peak amplitude within ``±tolerance`` of the expected order, as a
  *level* (dB re window RMS) and a *prominence* (dB over the median of the surrounding spectrum);
  for WPF and GMF also the stronger shaft sideband ``k·f ± f_s`` (prominence);
* family aggregates — max and mean prominence, energy of the family re window variance [dB], even
  minus odd harmonic prominence (the paper's observation that ``N_w = 2Z`` shows the even
  harmonics, docs/model.md §7.4 item 3);
* squared envelope spectrum (SES) of the band ``ses_band`` (fractions of ``fs``): prominence of
  shaft, FTF, RPFO and WPF orders 1..3 (localized faults show there; waviness mostly does not);
* band energies — fraction of the variance in octave bands of shaft order and in fixed bands in Hz
  (structural resonances sit at fixed Hz), in dB.

A line above ``max_line_fraction·fs`` (anti-alias region) yields NaN, never a number; ``fit`` keeps
only the features computable over the whole training domain (lowest sampling rate, highest speed), and
a record that gives NaN in one of them is outside the model's domain
(:func:`diagnostics.classify.apply_model`).

Several channels per window (``signal`` of shape ``[channel, sample]``) give every feature per channel
(prefix ``c0_``, ``c1_``, …) plus the level differences of the first WPF/RPFO harmonics between
channels: a load-line force (``N_w = qZ``) and a rotating one (``qZ ± 1``) differ in direction only
(docs/model.md §7.3).

Signal processing comes from the diagnostics modules: :func:`diagnostics.indicators.time_indicators`,
:func:`diagnostics.spectra.amplitude_spectrum`, :func:`diagnostics.envelope.squared_envelope_spectrum`
and :func:`diagnostics.harmonics.line_prominence`; windows are batched per (length, rate, shaft speed).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, TransformerMixin

from .errors import InputError
from .kinematics import TRACTION_MOTOR_PINION_TEETH, get_bearing
from .envelope import squared_envelope_spectrum
from .harmonics import line_prominence
from .indicators import time_indicators
from .spectra import amplitude_spectrum, check_fs, check_signal

__all__ = ["WavinessFeatures", "window_table", "record_window_table", "characteristic_orders"]

#: octave band edges in shaft orders for the band-energy features
ORDER_BAND_EDGES = (0.5, 1.5, 3.0, 6.0, 12.0, 24.0, 48.0, 96.0, 192.0)
#: band edges in Hz for the fixed-frequency band energies
HZ_BAND_EDGES = (10.0, 100.0, 300.0, 1000.0, 2000.0, 4000.0, 8000.0)
_EPS = 1e-300


def characteristic_orders(bearing, pinion_teeth=None) -> dict:
    """Characteristic frequencies of ``bearing`` in orders of the shaft frequency [-].

    Returns ``{"shaft": 1, "ftf": (1−γ)/2, "rpfo": Z(1−γ)/2, "wpf": Z(1+γ)/2[, "gmf": z_p]}``
    (module docstring; the same formulas as :func:`diagnostics.kinematics.bearing_frequencies`
    evaluated at ``f_s = 1 Hz``).
    """
    f = get_bearing(bearing).frequencies(1.0)
    out = {"shaft": 1.0, "ftf": f.ftf_hz, "rpfo": f.bpfo_hz, "wpf": f.bpfi_hz}
    if pinion_teeth is not None:
        out["gmf"] = float(pinion_teeth)
    return out


def window_table(windows, fs_hz, shaft_hz) -> pd.DataFrame:
    """Build the transformer's input from windows of one or more channels.

    Parameters
    ----------
    windows : array_like, shape (n_windows, n_samples) or (n_windows, n_channels, n_samples)
        Acceleration windows [m/s²]; with several channels (e.g. the housing's vertical and
        horizontal accelerations) the features are computed per channel plus the level differences
        between channels that tell a load-line force from a rotating one (docs/model.md §7.3).
    fs_hz : float or array_like (n_windows,)
        Sampling rate [Hz].
    shaft_hz : float or array_like (n_windows,)
        Shaft (inner-ring) rotation frequency of each window [Hz].
    """
    w = check_signal(windows, -1, name="windows", min_samples=64)
    if w.ndim not in (2, 3):
        raise InputError(f"windows must be (n_windows, n_samples) or (n_windows, n_channels, n_samples), "
                         f"got shape {w.shape}")
    n = w.shape[0]
    fs = np.broadcast_to(np.asarray(fs_hz, dtype=float), (n,)).copy()
    sh = np.broadcast_to(np.asarray(shaft_hz, dtype=float), (n,)).copy()
    for v in np.unique(fs):
        check_fs(v)
    if not np.all(np.isfinite(sh)) or np.any(sh <= 0) or np.any(sh > 1e4):
        raise InputError(f"shaft_hz must be in (0, 10000] Hz, got values in [{sh.min():g}, {sh.max():g}]")
    sig = pd.Series(list(w), dtype=object)
    return pd.DataFrame({"signal": sig, "fs_hz": fs, "shaft_hz": sh})


def record_window_table(record, shaft_hz, *, channel=0, window_samples=None, overlap=0.0) -> pd.DataFrame:
    """Cut one channel of a :class:`diagnostics.record.Record` into windows for the extractor.

    Parameters
    ----------
    record : Record
        The record; ``units`` "g" is converted to m/s² (×9.80665), "m/s^2" kept; other units refused.
    shaft_hz : float
        Shaft frequency [Hz].
    channel : int or str
        Channel index or name.
    window_samples : int, optional
        Window length [samples]; default the whole record as one window.
    overlap : float
        Fractional overlap of consecutive windows in [0, 0.9].
    """
    units = str(record.units).replace("²", "^2")
    if units in ("g",):
        scale = 9.80665
    elif units in ("m/s^2", "m/s2", "m s-2"):
        scale = 1.0
    else:
        raise InputError(f"record units must be acceleration ('g' or 'm/s^2'), got {record.units!r}")
    chans = list(channel) if isinstance(channel, (list, tuple)) else [channel]
    try:
        x = np.stack([np.asarray(record.channel(c), dtype=float) for c in chans]) * scale
    except (IndexError, ValueError):
        raise InputError(f"channel {channel!r} not in record (channels: {list(record.channels)})") from None
    if len(chans) == 1:
        x = x[0]
    n = x.shape[-1]
    if window_samples is None:
        window_samples = n
    window_samples = int(window_samples)
    if window_samples > n:
        raise InputError(
            f"record has {n} samples ({n / record.fs_hz:g} s); the model needs windows of {window_samples} "
            f"samples ({window_samples / record.fs_hz:g} s)"
        )
    if not 0.0 <= overlap <= 0.9:
        raise InputError(f"overlap must be in [0, 0.9], got {overlap!r}")
    hop = max(1, int(round(window_samples * (1.0 - overlap))))
    starts = range(0, n - window_samples + 1, hop)
    windows = np.stack([x[..., s:s + window_samples] for s in starts])
    return window_table(windows, record.fs_hz, shaft_hz)


class WavinessFeatures(TransformerMixin, BaseEstimator):
    """Turn a window table (:func:`window_table`) into a feature DataFrame (module docstring).

    Parameters
    ----------
    bearing : str
        Catalogue name (or TOML path) of the monitored bearing; fixes ``Z`` and ``γ``.
    pinion_teeth : int or None
        Teeth of the pinion on the monitored shaft for the GMF lines (23 for the paper's
        locomotive, P-Table 1); ``None`` when there is no gear.
    n_harmonics : int
        Harmonics of WPF and RPFO used, 1..``n_harmonics`` (the paper reads up to 12×WPF).
    n_gmf_harmonics : int
        Harmonics of GMF used.
    tolerance : float
        Relative search half-width around each expected line (cage slip moves RPFO/WPF by up to
        ~2 %, docs/model.md §7.5 T5).
    floor_factor : float
        The noise floor is the median amplitude in ``tolerance < |f/f_line − 1| < floor_factor·tolerance``.
    ses_band : tuple of float
        Band of the squared envelope spectrum as fractions of ``fs``.
    max_line_fraction : float
        Lines above ``max_line_fraction·fs`` give NaN (anti-alias filter region).
    chunk_size : int
        Windows processed per FFT batch (memory bound).
    feature_set : {"all", "path-invariant", "envelope"}
        ``"path-invariant"`` keeps only the features that do not depend on the spectral shape of the
        excitation and of the transfer path to the sensor: the time-domain shape indicators (crest factor,
        kurtosis, skewness, peak over RMS), the line *prominences* over their local floor (and their family
        aggregates) and the squared-envelope prominences; it drops the absolute level, the line levels re the
        window RMS, the family energies and the band energies, which a simulation reproduces only as well as
        it knows the machine's structure (a model trained for one machine, ``racewave train-for``).
        ``"envelope"`` keeps of these only the time-domain shape indicators and the squared-envelope features:
        the raw-spectrum line prominences depend on what the path passes at the fault orders themselves (tens
        to hundreds of Hz, where an accelerometer on a structure sees the bearing's quasi-static load variation
        weakly and other sources strongly), while the envelope of the resonance band demodulates the impacts
        whatever the path (the standard bearing diagnosis, Randall & Antoni 2011, MSSP 25(2) 485–520).
    """

    def __init__(self, bearing="hx-traction-motor-de", pinion_teeth=TRACTION_MOTOR_PINION_TEETH, n_harmonics=12, n_gmf_harmonics=5,
                 tolerance=0.02, floor_factor=4.0, ses_band=(0.15, 0.45), max_line_fraction=0.4,
                 chunk_size=64, feature_set="all"):
        self.bearing = bearing
        self.pinion_teeth = pinion_teeth
        self.n_harmonics = n_harmonics
        self.n_gmf_harmonics = n_gmf_harmonics
        self.tolerance = tolerance
        self.floor_factor = floor_factor
        self.ses_band = ses_band
        self.max_line_fraction = max_line_fraction
        self.chunk_size = chunk_size
        self.feature_set = feature_set

    # ------------------------------------------------------------------ sklearn API
    def fit(self, X, y=None):
        """Check the parameters and the input; record ``feature_names_out_`` and the domain."""
        self._check_params()
        table = self._check_table(X)
        self.orders_ = characteristic_orders(self.bearing, self.pinion_teeth)
        fs_min = float(table["fs_hz"].min())
        shaft_max = float(table["shaft_hz"].max())
        # keep only the features computable everywhere in the training domain (lowest fs, highest
        # speed), so the model never learns from NaN; a record outside gives NaN there and is refused
        n_ch = {1 if np.ndim(v) == 1 else int(np.shape(v)[0]) for v in table["signal"]}
        if len(n_ch) != 1:
            raise InputError(f"all windows must have the same number of channels, got {sorted(n_ch)}")
        self.n_channels_ = n_ch.pop()
        ok = self._computable(fs_min, shaft_max)
        keep = self._in_feature_set
        self.feature_names_out_ = np.array([n for n in self._feature_names() if ok[n] and keep(n)], dtype=object)
        if len(self.feature_names_out_) == 0:
            raise InputError("no feature is computable at this sampling rate and shaft speed")
        self.n_features_in_ = 3
        self.feature_names_in_ = np.array(["signal", "fs_hz", "shaft_hz"], dtype=object)
        lengths = table["signal"].map(lambda v: np.shape(v)[-1]).to_numpy()
        self.domain_ = {
            "n_channels": int(self.n_channels_),
            "bearing": str(get_bearing(self.bearing).name),
            "fs_hz_min": float(table["fs_hz"].min()),
            "fs_hz_max": float(table["fs_hz"].max()),
            "shaft_hz_min": float(table["shaft_hz"].min()),
            "shaft_hz_max": float(table["shaft_hz"].max()),
            "window_samples": int(np.median(lengths)),
            "window_s": float(np.median(lengths / table["fs_hz"].to_numpy())),
        }
        return self

    def transform(self, X) -> pd.DataFrame:
        """Feature DataFrame, one row per window, columns ``feature_names_out_`` (index kept)."""
        if not hasattr(self, "feature_names_out_"):
            from sklearn.exceptions import NotFittedError

            raise NotFittedError("WavinessFeatures is not fitted; call fit first")
        table = self._check_table(X)
        out = np.full((len(table), len(self.feature_names_out_)), np.nan)
        lengths = table["signal"].map(lambda v: np.shape(v)[-1]).to_numpy()
        chans = table["signal"].map(lambda v: 1 if np.ndim(v) == 1 else np.shape(v)[0]).to_numpy()
        if np.any(chans != self.n_channels_):
            raise InputError(f"the extractor was fitted on windows of {self.n_channels_} channel(s), got "
                             f"{sorted(set(chans.tolist()))}")
        fs_all = table["fs_hz"].to_numpy(dtype=float)
        # batch windows of equal length and sampling rate
        shaft = table["shaft_hz"].to_numpy(dtype=float)
        keys = pd.DataFrame({"n": lengths, "fs": fs_all, "shaft": shaft})
        for (_, fs, sh), idx in keys.groupby(["n", "fs", "shaft"]).indices.items():
            for start in range(0, len(idx), int(self.chunk_size)):
                rows = idx[start:start + int(self.chunk_size)]
                x = np.stack([np.asarray(table["signal"].iat[i], dtype=float) for i in rows])
                out[rows] = self._extract_channels(x, float(fs), float(sh))
        return pd.DataFrame(out, columns=list(self.feature_names_out_), index=table.index)

    def get_feature_names_out(self, input_features=None):
        return np.asarray(self.feature_names_out_, dtype=object)

    # ------------------------------------------------------------------ internals
    def _check_params(self):
        get_bearing(self.bearing)
        for name in ("n_harmonics", "n_gmf_harmonics", "chunk_size"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (0 if name == "n_gmf_harmonics" else 1):
                raise InputError(f"{name} must be a positive integer, got {v!r}")
        if self.pinion_teeth is not None and (not isinstance(self.pinion_teeth, (int, np.integer)) or self.pinion_teeth < 1):
            raise InputError(f"pinion_teeth must be a positive integer or None, got {self.pinion_teeth!r}")
        if not 0.001 <= float(self.tolerance) <= 0.1:
            raise InputError(f"tolerance must be in [0.001, 0.1], got {self.tolerance!r}")
        if not 1.5 <= float(self.floor_factor) <= 20:
            raise InputError(f"floor_factor must be in [1.5, 20], got {self.floor_factor!r}")
        lo, hi = self.ses_band
        if not 0 < lo < hi < 0.5:
            raise InputError(f"ses_band must satisfy 0 < low < high < 0.5 (fractions of fs), got {self.ses_band!r}")
        if not 0.05 <= float(self.max_line_fraction) <= 0.5:
            raise InputError(f"max_line_fraction must be in [0.05, 0.5], got {self.max_line_fraction!r}")
        if getattr(self, "feature_set", "all") not in ("all", "path-invariant", "envelope"):
            raise InputError(f"feature_set must be 'all', 'path-invariant' or 'envelope', got {self.feature_set!r}")

    #: name endings of the path-invariant features (``feature_set``)
    _INVARIANT_SUFFIXES = ("_prom_db", "_prom_max_db", "_prom_mean_db", "_even_minus_odd_db")
    _INVARIANT_NAMES = ("crest", "kurtosis", "skewness", "ppv_over_rms", "ses_kurtosis")

    def _in_feature_set(self, name) -> bool:
        """True when feature ``name`` belongs to the ``feature_set`` (module docstring, class parameters)."""
        if getattr(self, "feature_set", "all") == "all":  # models saved before the parameter existed: all
            return True
        base = name.split("_", 1)[1] if name[:1] == "c" and name.split("_", 1)[0][1:].isdigit() else name
        if base.startswith("minus_c0_"):
            return False  # cross-channel level differences depend on the path
        if self.feature_set == "envelope":
            return base in self._INVARIANT_NAMES or (base.startswith("ses_") and base.endswith("_prom_db"))
        return base in self._INVARIANT_NAMES or base.endswith(self._INVARIANT_SUFFIXES)

    @staticmethod
    def _check_table(X) -> pd.DataFrame:
        if not isinstance(X, pd.DataFrame) or not {"signal", "fs_hz", "shaft_hz"} <= set(X.columns):
            raise InputError("X must be a window table (DataFrame with columns signal, fs_hz, shaft_hz); "
                             "build it with diagnostics.features.window_table")
        if len(X) == 0:
            raise InputError("X has no windows")
        return X

    def _line_groups(self):
        """(family, harmonic numbers) of the line features; GMF only with a pinion."""
        groups = [("wpf", range(1, self.n_harmonics + 1)), ("rpfo", range(1, self.n_harmonics + 1)),
                  ("shaft", range(1, 4))]
        if self.pinion_teeth is not None and self.n_gmf_harmonics > 0:
            groups.append(("gmf", range(1, self.n_gmf_harmonics + 1)))
        return groups

    #: line levels whose channel-to-channel difference is a feature (force direction, docs/model.md §7.3)
    _CROSS = tuple((fam, k) for fam in ("wpf", "rpfo") for k in (1, 2, 3, 4))

    def _feature_names(self):
        """Every feature name (before the domain filter of :meth:`fit`)."""
        base = self._channel_feature_names()
        n_ch = getattr(self, "n_channels_", 1)
        if n_ch == 1:
            return base
        names = [f"c{c}_{b}" for c in range(n_ch) for b in base]
        for c in range(1, n_ch):
            names += [f"c{c}_minus_c0_{fam}_h{k:02d}_level_db" for fam, k in self._CROSS
                      if k <= self.n_harmonics]
            names += [f"c{c}_minus_c0_{fam}_energy_db" for fam in ("wpf", "rpfo")]
        return names

    def _channel_feature_names(self):
        names = ["rms_log10", "crest", "kurtosis", "skewness", "ppv_over_rms"]
        for fam, ks in self._line_groups():
            for k in ks:
                names += [f"{fam}_h{k:02d}_level_db", f"{fam}_h{k:02d}_prom_db"]
                if fam in ("wpf", "gmf"):
                    names.append(f"{fam}_h{k:02d}_sideband_prom_db")
        for fam in ("wpf", "rpfo"):
            names += [f"{fam}_prom_max_db", f"{fam}_prom_mean_db", f"{fam}_energy_db", f"{fam}_even_minus_odd_db"]
        names += ["wpf_sideband_prom_max_db", "wpf_minus_rpfo_energy_db"]
        for fam, ks in (("shaft", (1, 2)), ("ftf", (1,)), ("rpfo", (1, 2, 3)), ("wpf", (1, 2, 3))):
            names += [f"ses_{fam}_h{k}_prom_db" for k in ks]
        names.append("ses_kurtosis")
        e = ORDER_BAND_EDGES
        names += [f"band_order_{e[i]:g}_{e[i + 1]:g}_db" for i in range(len(e) - 1)]
        e = HZ_BAND_EDGES
        names += [f"band_hz_{e[i]:g}_{e[i + 1]:g}_db" for i in range(len(e) - 1)]
        return names

    def _computable(self, fs, shaft_hz) -> dict:
        """Which features are finite for every window at sampling rate ``fs`` [Hz] and shaft speeds
        up to ``shaft_hz`` [Hz] (the NaN rules of :meth:`_extract`)."""
        line_max = float(self.max_line_fraction) * fs
        ses_max = 0.5 * (self.ses_band[1] - self.ses_band[0]) * fs
        orders = characteristic_orders(self.bearing, self.pinion_teeth)
        ok = {}
        for full in self._feature_names():
            name = full
            if name.startswith("c") and "_" in name and name.split("_", 1)[0][1:].isdigit():
                name = name.split("_", 1)[1]
                if name.startswith("minus_c0_"):
                    name = name[len("minus_c0_"):]
            parts = name.split("_")
            need, limit = 0.0, np.inf
            if name.startswith("band_order_"):
                need, limit = float(parts[3]) * shaft_hz, 0.5 * fs
            elif name.startswith("band_hz_"):
                need, limit = float(parts[3]), 0.5 * fs
            elif name.startswith("ses_") and len(parts) > 3 and parts[2].startswith("h"):
                need, limit = orders[parts[1]] * int(parts[2][1:]) * shaft_hz, ses_max
            elif len(parts) >= 3 and parts[0] in orders and parts[1].startswith("h") and parts[1][1:].isdigit():
                k = int(parts[1][1:])
                need = (orders[parts[0]] * k + (1.0 if "sideband" in name else 0.0)) * shaft_hz
                limit = line_max
            elif name.endswith("even_minus_odd_db"):
                need, limit = orders[parts[0]] * 2 * shaft_hz, line_max
            elif name.startswith(("wpf_", "rpfo_")):  # family aggregates need the first harmonic
                need, limit = orders[parts[0]] * (1.0 + ("sideband" in name)) * shaft_hz, line_max
            ok[full] = need <= limit
        return ok

    def _lines(self, f, spec, target_hz, f_max, tolerance=None):
        """Peak amplitude, found frequency and prominence of lines ``target_hz`` (1-D, [Hz]) in the
        batch ``spec`` (n_win, n_freq), via :func:`diagnostics.harmonics.line_prominence`; lines above
        ``f_max`` [Hz] give NaN."""
        target = np.asarray(target_hz, dtype=float)
        tol = self.tolerance if tolerance is None else tolerance
        res = line_prominence(f, spec, np.where(target <= f_max, target, np.nan), tolerance=tol,
                              floor_width=float(self.floor_factor), min_bins=2)
        return res["amplitude"], res["found_hz"], res["prominence_db"]

    def _extract_channels(self, x, fs, shaft_hz):
        """Feature matrix (n_win, n_features_out) of a batch ``x`` (n_win, n) or (n_win, n_ch, n)."""
        if x.ndim == 2:
            feats = self._extract(x, fs, shaft_hz)
        else:
            per = [self._extract(x[:, c, :], fs, shaft_hz) for c in range(x.shape[1])]
            feats = {f"c{c}_{k}": v for c, d in enumerate(per) for k, v in d.items()}
            for c in range(1, x.shape[1]):
                for fam, k in self._CROSS:
                    key = f"{fam}_h{k:02d}_level_db"
                    if key in per[0]:
                        # levels are re each channel's RMS: add back the RMS ratio for absolute levels
                        feats[f"c{c}_minus_c0_{key}"] = (per[c][key] + 20 * per[c]["rms_log10"]) - (
                            per[0][key] + 20 * per[0]["rms_log10"])
                for fam in ("wpf", "rpfo"):
                    key = f"{fam}_energy_db"
                    feats[f"c{c}_minus_c0_{key}"] = (per[c][key] + 20 * per[c]["rms_log10"]) - (
                        per[0][key] + 20 * per[0]["rms_log10"])
        return np.column_stack([feats[name] for name in self.feature_names_out_])  # fitted subset

    def _extract(self, x, fs, shaft_hz):
        """Features (name → array over windows) of a batch ``x`` (n_win, n) of one channel sampled at
        ``fs`` [Hz] at one shaft speed ``shaft_hz`` [Hz]."""
        n_win, n = x.shape
        sh = float(shaft_hz)
        feats = {}
        ti = time_indicators(x, axis=-1)  # diagnostics.indicators (mean removed)
        rms = ti["rms"]
        rms_s = np.maximum(rms, _EPS)
        feats["rms_log10"] = np.log10(rms_s)
        feats["crest"] = ti["crest_factor"]
        feats["kurtosis"] = ti["kurtosis"]
        feats["skewness"] = ti["skewness"]
        feats["ppv_over_rms"] = ti["ppv"] / rms_s

        f, amp = amplitude_spectrum(x, fs, window="hann", axis=-1)
        fam_prom, fam_amp = self._line_features(feats, f, amp, rms_s, sh, fs)
        var = np.maximum(rms * rms, _EPS)
        energy = {}
        for fam in ("wpf", "rpfo"):
            prom, peak = fam_prom[fam], fam_amp[fam]
            feats[f"{fam}_prom_max_db"] = _nan_reduce(np.nanmax, prom)
            feats[f"{fam}_prom_mean_db"] = _nan_reduce(np.nanmean, prom)
            # a line of peak amplitude a carries a²/2 of variance
            energy[fam] = 10.0 * np.log10(np.maximum(np.nansum(0.5 * peak ** 2, axis=1) / var, _EPS))
            feats[f"{fam}_energy_db"] = energy[fam]
            feats[f"{fam}_even_minus_odd_db"] = _nan_reduce(np.nanmean, prom[:, 1::2]) - _nan_reduce(
                np.nanmean, prom[:, 0::2])
        feats["wpf_minus_rpfo_energy_db"] = energy["wpf"] - energy["rpfo"]

        # squared envelope spectrum of the band ses_band·fs (diagnostics.envelope, Hilbert route)
        band = (self.ses_band[0] * fs, self.ses_band[1] * fs)
        ses_f, ses = squared_envelope_spectrum(x, fs, band=band, axis=-1)
        ses_fmax = 0.5 * (band[1] - band[0])
        for fam, ks in (("shaft", (1, 2)), ("ftf", (1,)), ("rpfo", (1, 2, 3)), ("wpf", (1, 2, 3))):
            ks = np.asarray(ks, dtype=float)
            _, _, prom = self._lines(ses_f, ses, sh * self.orders_[fam] * ks, ses_fmax)
            for j, k in enumerate(ks.astype(int)):
                feats[f"ses_{fam}_h{k}_prom_db"] = prom[:, j]
        feats["ses_kurtosis"] = _pearson_kurtosis(ses[:, 1:])
        _band_energy_features(feats, f, amp, sh, fs)
        return feats

    def _line_features(self, feats, f, amp, rms_s, sh, fs):
        """Level [dB re the window's RMS] and prominence [dB] of every harmonic of every line family in the
        amplitude spectrum ``(f, amp)``, and the shaft-sideband prominence of the WPF and GMF carriers, into
        ``feats``; returns ``(prominence, peak amplitude)`` per family."""
        f_max = float(self.max_line_fraction) * fs
        orders = self.orders_
        db = lambda r: 20.0 * np.log10(np.maximum(r, _EPS))  # noqa: E731 (amplitude ratio → dB)
        fam_prom, fam_amp = {}, {}
        for fam, ks in self._line_groups():
            ks = np.asarray(list(ks), dtype=float)
            target = sh * orders[fam] * ks
            peak, found, prom = self._lines(f, amp, target, f_max)
            level = db(peak / rms_s[:, None])
            level[~np.isfinite(peak)] = np.nan
            fam_prom[fam], fam_amp[fam] = prom, peak
            for j, k in enumerate(ks.astype(int)):
                feats[f"{fam}_h{k:02d}_level_db"] = level[:, j]
                feats[f"{fam}_h{k:02d}_prom_db"] = prom[:, j]
            if fam in ("wpf", "gmf"):
                sbp = self._sideband_prominence(f, amp, found, target, sh, f_max)
                for j, k in enumerate(ks.astype(int)):
                    feats[f"{fam}_h{k:02d}_sideband_prom_db"] = sbp[:, j]
                if fam == "wpf":
                    feats["wpf_sideband_prom_max_db"] = _nan_reduce(np.nanmax, sbp)
        return fam_prom, fam_amp

    def _sideband_prominence(self, f, amp, found, target, sh, f_max):
        """Prominence [dB] (n_win, n_lines) of the stronger shaft sideband of the carrier actually found in
        each window (q·WPF ± f_s of inner-race waviness of order qZ ± 1, docs/model.md §7.3; GMF ± f_s of mesh
        modulation by the rotor), searched within ±0.25 shaft orders so the carrier never falls in the zone."""
        n_win, n_lines = found.shape
        sbp = np.full((n_win, n_lines), np.nan)
        for i in range(n_win):
            centre = np.where(np.isfinite(found[i]), found[i], target)
            t2 = np.concatenate([centre - sh, centre + sh])
            tol2 = np.minimum(float(self.tolerance), 0.25 * sh / np.maximum(t2, _EPS))
            _, _, p2 = self._lines(f, amp[i:i + 1], t2, f_max, tolerance=tol2)
            sbp[i] = np.fmax(p2[0, :n_lines], p2[0, n_lines:])
        return sbp


def _band_energy_features(feats, f, amp, sh, fs):
    """Band energies [dB re the total] from the one-sided power spectrum (Parseval on the Hann-weighted
    spectrum) in the shaft-order bands :data:`ORDER_BAND_EDGES` and the fixed bands :data:`HZ_BAND_EDGES` [Hz]
    into ``feats``; NaN for a band beyond Nyquist."""
    n_win = amp.shape[0]
    power = amp ** 2
    total = np.maximum(power[:, 1:].sum(axis=1), _EPS)
    e = ORDER_BAND_EDGES
    for i in range(len(e) - 1):
        lo, hi = sh * e[i], sh * e[i + 1]
        m = (f >= lo) & (f < hi)
        val = 10.0 * np.log10(np.maximum(power[:, m].sum(axis=1) / total, _EPS))
        feats[f"band_order_{e[i]:g}_{e[i + 1]:g}_db"] = np.full(n_win, np.nan) if hi > 0.5 * fs else val
    e = HZ_BAND_EDGES
    for i in range(len(e) - 1):
        m = (f >= e[i]) & (f < e[i + 1])
        val = 10.0 * np.log10(np.maximum(power[:, m].sum(axis=1) / total, _EPS))
        feats[f"band_hz_{e[i]:g}_{e[i + 1]:g}_db"] = np.full(n_win, np.nan) if e[i + 1] > 0.5 * fs else val


def _nan_reduce(fn, a):
    """Row-wise nan-reduction that gives NaN (without a warning) for all-NaN rows."""
    out = np.full(a.shape[0], np.nan)
    ok = np.isfinite(a).any(axis=1)
    if ok.any():
        out[ok] = fn(a[ok], axis=1)
    return out


def _pearson_kurtosis(a):
    """Pearson kurtosis of each row of a spectrum (peakedness of the SES) [-]."""
    d = a - a.mean(axis=-1, keepdims=True)
    m2 = np.maximum(np.mean(d * d, axis=-1), _EPS)
    return np.mean(d ** 4, axis=-1) / m2 ** 2
