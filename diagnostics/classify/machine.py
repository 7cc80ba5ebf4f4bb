"""Training windows for one target machine: simulated bearing forces seen through its sensor path.

A simulated dataset of the target's bearing (``racewave train-for`` generates it on the rig) holds the
force of the bearing on its housing [N]. :func:`machine_windows` passes each run's force (mean removed)
through the machine's :class:`~racewave.diagnostics.sensorpath.SensorPath` and adds a background:

* **hybrid route** — crops of the machine's own healthy recording (the measured background);
* **pure route** — Gaussian noise shaped like the sensor path's envelope (:meth:`SensorPath.noise`).

The fault response is scaled to a fault-to-background ratio ``r`` [dB] (RMS of the response over RMS of
the background), one copy of every window per value of ``ratios_db``: neither the force-to-acceleration
gain of the machine nor the defect's size is known in advance, so the recipe spans them. Healthy runs get
the gain of the faulty runs at the same ratio (the median over faulty runs), so a healthy bearing's own
varying-compliance lines keep their size relative to a fault.

The model's domain records the machine (:mod:`.domain`): its name, sampling rate, sensor path, route and
spectral fingerprint, with the fingerprint threshold fitted on these training windows (the largest
distance among them). No window of any other record enters.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from ..features import window_table
from .data import WindowSet, dataset_sha256
from .domain import fingerprint_distance_db, spectral_shape_db, third_octave_edges

__all__ = ["machine_windows"]

_KEEP = ("run", "group_id", "label", "race", "wavenumber", "amplitude_um", "is_multiple_of_Z", "wavenumber_class",
         "shaft_hz", "load_kn", "seed", "replicate")


def machine_windows(dataset_path, sensor_path, *, bearing, machine_name, background=None, window_s=0.5,
                    windows_per_run=2, ratios_db=(-6.0, 0.0, 6.0, 12.0, 18.0, 24.0, 30.0), force_channel="housing_force_z",
                    seed=0, lead_s=0.05, fingerprint=True, refuse_on_fingerprint=False) -> WindowSet:
    """Windows of a simulated dataset as the target machine's sensor would record them (module docstring).

    Parameters
    ----------
    dataset_path : path-like
        Dataset of the target's bearing (``racewave generate``), sampled at the machine's rate.
    sensor_path : SensorPath
        The machine's sensor path.
    bearing : str
        Catalogue name of the target bearing (the features' characteristic orders).
    machine_name : str
        Name stored in the model's domain.
    background : (ndarray, float) or None
        ``(samples [m/s²], fs [Hz])`` of the healthy recording (hybrid route); ``None`` = shaped noise (pure).
    window_s : float
        Window length [s].
    windows_per_run : int
        Windows cut from each run (consecutive, after ``lead_s``).
    ratios_db : sequence of float
        Fault-to-background ratios [dB].
    force_channel : str
        Channel of the dataset fed to the sensor path (force on the housing, N).
    seed : int
        Seed of the background crops / noise.
    lead_s : float
        Start of each run discarded after filtering [s] (the modes' transient).
    fingerprint : bool
        Store a spectral fingerprint of the machine (its healthy record's shape, or the identified path's).
        Off for a *given* generic path, whose shape is not the machine's: then only the sampling rate, the
        bearing and the speed bound the domain.
    refuse_on_fingerprint : bool
        Refuse records beyond the fingerprint threshold (``False``: the distance is reported with a warning;
        :mod:`.domain` says why that is the default).
    """
    path = Path(dataset_path)
    ratios = [float(r) for r in ratios_db]
    if not ratios or not all(-40.0 <= r <= 40.0 for r in ratios):
        raise InputError(f"ratios_db must be values in [-40, 40] dB, got {ratios_db!r}")
    cond, ok, fs, sig = _read_forces(path, force_channel)
    n_win = int(round(window_s * fs))
    lead = int(round(lead_s * fs))
    if sig.shape[1] < lead + windows_per_run * n_win:
        raise InputError(f"runs of {sig.shape[1] / fs:g} s are too short for {windows_per_run} windows of "
                         f"{window_s:g} s after a {lead_s:g} s lead-in")
    rng = np.random.default_rng(np.random.SeedSequence(int(seed)))
    bg, draw, bg_rms = _background(background, sensor_path, n_win, fs, window_s, rng)
    resp = sensor_path.apply(sig - sig.mean(axis=1, keepdims=True), fs, axis=-1)[:, lead:lead + windows_per_run * n_win]
    labels = cond.loc[ok, "label"].astype(str).to_numpy()
    rms = resp.std(axis=1)
    faulty = labels != "healthy"
    ref = float(np.median(rms[faulty])) if faulty.any() else float(np.median(rms))
    windows, rows = [], []
    for i, r in enumerate(ok):
        c = cond.loc[r]
        for ratio in ratios:
            # faulty runs: their own RMS at the ratio; healthy runs: the faulty runs' median gain
            gain = bg_rms * 10.0 ** (ratio / 20.0) / max(rms[i] if faulty[i] else ref, 1e-300)
            for j in range(windows_per_run):
                x = gain * resp[i, j * n_win:(j + 1) * n_win] + draw()
                windows.append(x)
                row = {k: (int(r) if k == "run" else c.get(k, np.nan)) for k in _KEEP}
                row.update(window=j, snr_db=ratio, noise_realisation=0, speed_kmh=np.nan)
                rows.append(row)
    meta = pd.DataFrame(rows)
    meta["is_multiple_of_Z"] = meta["is_multiple_of_Z"].fillna(0).astype(int)
    X = np.stack(windows)
    table = window_table(X, fs, meta["shaft_hz"].to_numpy(float))
    fp = _fingerprint(X, fs, bg, sensor_path, n_win, rng, refuse=refuse_on_fingerprint) if fingerprint else {}
    machine = {
        "name": str(machine_name), "fs_hz": fs, "route": "hybrid" if background is not None else "pure",
        "sensor_path": sensor_path.to_dict(), "ratios_db": ratios, "fingerprint": fp,
    }
    info = {"path": str(path), "sha256": dataset_sha256(path), "dataset_checksum": "", "recipe_toml": "",
            "recipe_sha256": "", "recipe_name": "", "model": "rig", "fs_hz": fs, "channel": "sensor",
            "channel_units": "m/s^2", "window_length_s": n_win / fs, "window_overlap": 0.0, "bearing": bearing,
            "pinion_teeth": None, "sensor_model": "{}", "snr_db_added": ratios, "noise_reference": "background",
            "machine": machine}
    return WindowSet(table, meta, info)


def _read_forces(path, force_channel):
    """``(conditions, ok runs, fs [Hz], force [N] of the ok runs (run, sample))`` of a complete dataset."""
    from racewave.diagnostics.io import schema as S
    from racewave.diagnostics.io.dataset import open_dataset

    with open_dataset(path) as ds:
        if not ds.complete:
            raise InputError(f"{path} is not complete (interrupted generation); finish it with --resume")
        cond = ds.conditions
        if force_channel not in ds.channels:
            raise InputError(f"{path} has no channel {force_channel!r}; it has {ds.channels}")
        ok = cond.index[cond["status"] == S.STATUS_OK].to_numpy()
        if ok.size == 0:
            raise InputError(f"{path} has no ok runs to learn from")
        fs = float(ds.fs_hz)
        sig = ds.signals(ok, [force_channel])[:, 0, :]
    return cond, ok, fs, sig


def _background(background, sensor_path, n_win, fs, window_s, rng):
    """``(healthy record or None, draw, background RMS [m/s²])``: ``draw()`` gives one window of background,
    a random crop of the healthy record (hybrid route) or the sensor path's shaped noise (pure route)."""
    bg = None
    if background is not None:
        bg, bg_fs = np.asarray(background[0], dtype=float), float(background[1])
        if abs(bg_fs - fs) > 1e-6 * fs:
            raise InputError(f"the healthy record is sampled at {bg_fs:g} Hz, the simulations at {fs:g} Hz")
        if bg.size < n_win:
            raise InputError(f"the healthy record ({bg.size / fs:g} s) is shorter than one window ({window_s:g} s)")
        bg = bg - bg.mean()

        def draw():
            s = int(rng.integers(0, bg.size - n_win + 1))
            return bg[s:s + n_win]
        bg_rms = float(bg.std())
    else:
        def draw():
            return sensor_path.noise(n_win, fs, rng)
        bg_rms = float(np.mean([draw().std() for _ in range(4)]))
    return bg, draw, bg_rms


def _fingerprint(X, fs, bg, sensor_path, n_win, rng, *, refuse):
    """The machine's spectral fingerprint (third-octave shape [dB] of its healthy record, or of the sensor
    path's noise without one) with its threshold: the largest distance [dB] of a training window."""
    edges = third_octave_edges(fs)
    if bg is not None:
        reference = spectral_shape_db(bg, fs, edges)
    else:
        reference = spectral_shape_db(sensor_path.noise(max(8 * n_win, int(4 * fs)), fs, rng), fs, edges)
    dists = [fingerprint_distance_db(spectral_shape_db(w, fs, edges), reference) for w in X]
    return {"edges_hz": [float(e) for e in edges], "shape_db": [float(v) for v in reference],
            "threshold_db": float(np.max(dists)), "training_median_db": float(np.median(dists)),
            "refuse": bool(refuse)}
