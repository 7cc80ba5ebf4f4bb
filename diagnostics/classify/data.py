"""Windows of simulated datasets for the classifiers: reading, sensor noise, targets.

:func:`load_windows` reads one channel (or several) of a racewave dataset as fixed-length windows with
their run conditions, optionally with white sensor noise added per run (:func:`add_sensor_noise`);
:func:`target_values` gives the values each target learns.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from ..features import window_table
from ..kinematics import TRACTION_MOTOR_PINION_TEETH, get_bearing

TARGETS = ("condition", "multiple", "amplitude", "kind")
#: ``condition`` classes: the fault location (``element`` = a rolling-element defect, docs/faults.md §3)
CONDITION_CLASSES = ("healthy", "inner", "outer", "element")
#: ``kind`` classes: no fault, race waviness, a localized defect, both (docs/faults.md §3)
KIND_CLASSES = ("healthy", "waviness", "localized", "combined")

#: Gear teeth on the motor shaft of the paper's locomotive (:data:`diagnostics.kinematics.TRACTION_MOTOR_PINION_TEETH`).
LOCOMOTIVE_PINION_TEETH = TRACTION_MOTOR_PINION_TEETH


@dataclass
class WindowSet:
    """Windows of one channel of a dataset, ready for the extractor.

    Attributes
    ----------
    table : pandas.DataFrame
        Window table (:func:`diagnostics.features.window_table`): ``signal`` [m/s²], ``fs_hz``, ``shaft_hz``.
    meta : pandas.DataFrame
        One row per window (same index): ``run``, ``group_id``, ``label``, ``race``, ``wavenumber``,
        ``amplitude_um``, ``is_multiple_of_Z``, ``wavenumber_class``, ``shaft_hz``, ``speed_kmh``, ``seed``,
        ``replicate``, ``snr_db`` (noise added here; NaN = as stored).
    info : dict
        Dataset provenance and domain: ``path``, ``sha256``, ``recipe_toml``, ``recipe_sha256``,
        ``recipe_name``, ``model``, ``fs_hz``, ``channel``, ``channel_units``, ``window_length_s``,
        ``window_overlap``, ``bearing``, ``pinion_teeth``, ``sensor_model``, ``dataset_checksum``.
    """

    table: pd.DataFrame
    meta: pd.DataFrame
    info: dict = field(default_factory=dict)

    def __len__(self):
        return len(self.table)

    def subset(self, mask) -> "WindowSet":
        mask = np.asarray(mask, dtype=bool)
        return WindowSet(self.table[mask].reset_index(drop=True), self.meta[mask].reset_index(drop=True),
                         dict(self.info))

    @staticmethod
    def concat(parts) -> "WindowSet":
        parts = list(parts)
        return WindowSet(pd.concat([p.table for p in parts], ignore_index=True),
                         pd.concat([p.meta for p in parts], ignore_index=True), dict(parts[0].info))


def dataset_sha256(path) -> str:
    """sha256 hex digest of a file's bytes (the dataset hash of the model sidecar)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 22), b""):
            h.update(chunk)
    return h.hexdigest()


def add_sensor_noise(x, snr_db, rng, *, reference_rms=None) -> np.ndarray:
    """Add white Gaussian noise at ``snr_db`` [dB] to each row of ``x``.

    ``SNR = 20 log10(reference / σ_noise)``: the reference is each row's own RMS by default (the
    dataset sensor model's definition, simulator/build/sensor.py), or ``reference_rms`` [signal unit,
    scalar or one per row] — e.g. the healthy machine's RMS at the same speed, so that the noise floor
    of a sensor does not grow with the fault it is meant to detect. ``rng`` is a
    :class:`numpy.random.Generator`.
    """
    x = np.asarray(x, dtype=float)
    if snr_db is None:
        return x.copy()
    snr = float(snr_db)
    if not -30.0 <= snr <= 120.0:  # NaN fails too
        raise InputError(f"snr_db must be in [-30, 120] dB, got {snr_db!r}")
    if reference_rms is None:
        ref = x.std(axis=-1, keepdims=True)
    else:
        ref = np.asarray(reference_rms, dtype=float)
        ref = ref.reshape(ref.shape + (1,)) if ref.ndim and x.ndim > 1 else ref
    return x + ref * 10.0 ** (-snr / 20.0) * rng.standard_normal(x.shape)


def _nominal_speed(cond):
    """Nominal speed of each run: ``speed_kmh`` where every run has one, else ``shaft_hz`` to 0.01 Hz."""
    kmh = cond["speed_kmh"].to_numpy(float) if "speed_kmh" in cond else np.full(len(cond), np.nan)
    if len(kmh) and np.isfinite(kmh).all():
        return kmh, "speed_kmh"
    return cond["shaft_hz"].round(2).to_numpy(), "shaft_hz"


def _pick_channel(ds, channel):
    """The channel asked for (name or index), or by default the drive-end housing acceleration, vertical
    first (the paper's signal, docs/model.md §7.4), selected by channel role; else the first acceleration."""
    channels, units = ds.channels, ds.channel_units
    if channel is not None:
        if isinstance(channel, str) and not channel.strip():
            raise InputError(f"channel name is empty; the dataset has {channels}")
        if isinstance(channel, (int, np.integer)):
            if not 0 <= int(channel) < len(channels):
                raise InputError(f"channel index must be in [0, {len(channels) - 1}], got {channel}")
            return channels[int(channel)]
        if channel not in channels:
            raise InputError(f"channel {channel!r} not in the dataset; it has {channels}")
        return channel
    for axis in ("z", "x"):
        pref = ds.select_channels(quantity="acceleration", station="de_housing", axis=axis)
        if pref:
            return pref[0]
    acc = ds.select_channels(quantity="acceleration") or \
        [c for c, u in zip(channels, units) if str(u).replace("²", "^2") in ("m/s^2", "g")]
    if not acc:
        raise InputError(f"the dataset has no acceleration channel (units m/s^2); channels: "
                         f"{dict(zip(channels, units))}")
    return acc[0]


def _infer_bearing_and_gear(conditions, model):
    """Bearing (catalogue name) and pinion teeth of the dataset's wavy bearing: the bearing from run_config
    JSON, the teeth from the ``pinion_teeth`` condition variable (schema 1.1; -1 = no gear), for a 1.0 file
    from the locomotive's ``gear.pinion_teeth`` in run_config."""
    bearing, teeth = None, None
    explicit = "pinion_teeth" in conditions and len(conditions)
    if explicit:
        z_p = int(conditions["pinion_teeth"].max())  # a run that failed before its model was built has -1
        teeth = z_p if z_p > 0 else None
    if "run_config" in conditions and len(conditions):
        try:
            cfg = json.loads(conditions["run_config"].iloc[0] or "{}")
        except (TypeError, ValueError):
            cfg = {}
        b = cfg.get("bearing") if isinstance(cfg, dict) else None
        if isinstance(b, dict) and b.get("name") in _catalogue_names():
            bearing = b["name"]
        elif isinstance(b, str) and b in _catalogue_names():
            bearing = b
        gear = cfg.get("gear") if isinstance(cfg, dict) else None
        if not explicit and isinstance(gear, dict) and isinstance(gear.get("pinion_teeth"), int):
            teeth = gear["pinion_teeth"]
    if bearing is None:
        z = int(conditions["n_rollers"].max()) if "n_rollers" in conditions and len(conditions) else 17
        if z != get_bearing("hx-traction-motor-de").n_elements:
            raise InputError(f"cannot tell the bearing of this dataset (Z = {z}); pass bearing=")
        bearing = "hx-traction-motor-de"  # both racewave models carry the paper's DE bearing (docs/model.md §3.1)
    if teeth is None and not explicit and str(model) == "locomotive":
        teeth = LOCOMOTIVE_PINION_TEETH
    return bearing, teeth


def _catalogue_names():
    from ..kinematics import CATALOGUE

    return set(CATALOGUE)


def load_windows(path, *, channel=None, snr_db=None, n_noise=1, noise_seed=0, runs=None,
                 window_length_s=None, window_overlap=None, bearing=None, compute_hash=True,
                 noise_reference="run") -> WindowSet:
    """Read one channel (or several) of a racewave dataset as windows, optionally with added sensor noise.

    Parameters
    ----------
    path : path-like
        Dataset written by ``racewave generate`` (read through :mod:`racewave.diagnostics.io.dataset`).
    channel : str or int or list, optional
        Channel; default the drive-end housing acceleration (vertical first), else the first channel
        in m/s². A list gives multi-channel windows ``[channel, sample]`` (e.g. vertical and
        horizontal housing acceleration, whose ratio tells a load-line force from a rotating one).
    snr_db : float or sequence of float or None
        Add white noise at these SNRs [dB] (:func:`add_sensor_noise`), one copy of every run per value
        and noise realisation; ``None`` keeps the stored signals. Noise streams are spawned per
        (run, SNR, realisation) from ``noise_seed``, so the result is reproducible.
    n_noise : int
        Noise realisations per run and SNR.
    noise_reference : {"run", "healthy"}
        What the SNR refers to: each run's own RMS (as the dataset sensor model) or the mean RMS of
        the dataset's healthy runs at the same nominal speed (nearest speed if there is none) — a
        fixed sensor noise floor, which a detection-limit study needs (with "run", a fault that
        raises the vibration also raises the noise).
    runs : sequence of int, optional
        Restrict to these runs (default every ok run).
    window_length_s, window_overlap : float, optional
        Override the dataset's window attributes.
    bearing : str, optional
        Override the bearing inferred from the run configuration.
    compute_hash : bool
        Hash the file (sidecar provenance); off for speed in studies.
    """
    from racewave.diagnostics.io import schema as S

    path = Path(path)
    snrs = [None] if snr_db is None else list(np.atleast_1d(np.asarray(snr_db, dtype=object)))
    for v in snrs:
        if v is not None and not -30.0 <= float(v) <= 120.0:  # NaN fails too
            raise InputError(f"snr_db must be in [-30, 120] dB (or None for the stored signals), got {v!r}")
    if isinstance(noise_seed, bool) or not isinstance(noise_seed, (int, np.integer)) or noise_seed < 0:
        raise InputError(f"noise_seed must be an integer >= 0, got {noise_seed!r}")
    if not isinstance(n_noise, (int, np.integer)) or n_noise < 1:
        raise InputError(f"n_noise must be a positive integer, got {n_noise!r}")
    if isinstance(channel, (list, tuple)) and not channel:
        raise InputError("channel list is empty; give one channel name or several")
    src = _read_runs(path, channel, runs, window_length_s, window_overlap)
    cond, ok, chs, length, hop, fs, attrs = src.cond, src.ok, src.channels, src.length, src.hop, src.fs, src.attrs
    bearing = bearing or src.bearing
    if not np.all(np.isfinite(cond.loc[ok, "shaft_hz"].to_numpy(float))):
        raise InputError(f"{path}: some ok runs lack shaft_hz; the features need the shaft speed")
    starts = np.arange(0, src.signals.shape[-1] - length + 1, hop)
    if noise_reference not in ("run", "healthy"):
        raise InputError(f"noise_reference must be 'run' or 'healthy', got {noise_reference!r}")
    ref_rms = {}
    if noise_reference == "healthy" and any(v is not None for v in snrs):
        ref_rms = _healthy_reference_rms(path, cond, ok, chs, src.scale)
    windows, rows = _noisy_windows(src.signals, cond, ok, snrs, n_noise, noise_seed, starts, length, ref_rms)
    shaft = np.array([row["shaft_hz"] for row in rows], dtype=float)
    table = window_table(np.stack(windows), fs, shaft)
    meta = pd.DataFrame(rows)
    meta["is_multiple_of_Z"] = meta["is_multiple_of_Z"].astype(int)
    info = {
        "path": str(path),
        "sha256": dataset_sha256(path) if compute_hash else "",
        "dataset_checksum": attrs.get(S.ATTR_CHECKSUM, ""),
        "recipe_toml": attrs.get(S.ATTR_RECIPE, ""),
        "recipe_sha256": attrs.get(S.ATTR_RECIPE_SHA256, ""),
        "recipe_name": attrs.get(S.ATTR_RECIPE_NAME, ""),
        "model": src.model,
        "fs_hz": float(fs),
        "channel": chs[0] if len(chs) == 1 else chs,
        "channel_units": src.units[0] if len(chs) == 1 else src.units,
        "window_length_s": length / fs,
        "window_overlap": 1.0 - hop / length,
        "bearing": bearing,
        "pinion_teeth": src.teeth,
        "sensor_model": attrs.get(S.ATTR_SENSOR, "{}"),
        "snr_db_added": [None if s is None else float(s) for s in snrs],
        "noise_reference": noise_reference,
    }
    return WindowSet(table, meta, info)


@dataclass(frozen=True)
class _Runs:
    """The ok runs of a dataset that :func:`load_windows` reads, with their signals in m/s²."""

    cond: pd.DataFrame        # the condition table (every run)
    ok: np.ndarray            # the runs read [-]
    channels: list            # their channel names
    units: list               # the channels' stored units
    scale: np.ndarray         # (channel, 1): stored unit -> m/s² [-]
    length: int               # window length [samples]
    hop: int                  # window hop [samples]
    fs: float                 # sampling rate [Hz]
    attrs: dict               # the dataset's attributes
    model: str                # the simulator model that wrote it
    bearing: str | None       # the bearing its configuration implies
    teeth: int | None         # pinion teeth, None without a gear [-]
    signals: np.ndarray       # (run, [channel,] sample) [m/s²]


def _read_runs(path, channel, runs, window_length_s, window_overlap):
    """The ok runs (``runs`` of them, if given) and channels of a complete dataset (:class:`_Runs`)."""
    from racewave.diagnostics.io import schema as S
    from racewave.diagnostics.io.dataset import open_dataset

    with open_dataset(path) as ds:
        if not ds.complete:
            raise InputError(f"{path} is not complete (interrupted generation); finish it with --resume")
        cond = ds.conditions
        ok = cond.index[cond["status"] == S.STATUS_OK].to_numpy()
        if runs is not None:
            ok = np.intersect1d(ok, np.asarray(runs, dtype=int))
        if ok.size == 0:
            raise InputError(f"{path} has no ok runs to learn from")
        if isinstance(channel, (list, tuple)):
            chs = [_pick_channel(ds, c) for c in channel]
        else:
            chs = [_pick_channel(ds, channel)]
        if len(set(chs)) != len(chs):
            raise InputError(f"channels must be distinct, got {chs}")
        units = [ds.channel_units[ds.channels.index(c)] for c in chs]
        scale = np.array([9.80665 if u == "g" else 1.0 for u in units])[:, None]
        length, hop = ds.window_spec(window_length_s, window_overlap)
        attrs = ds.attrs
        model = attrs.get(S.ATTR_MODEL, "")
        bearing, teeth = _infer_bearing_and_gear(cond, model)
        sig = ds.signals(ok, chs) * scale[None, :, :]
        if len(chs) == 1:
            sig = sig[:, 0, :]
        return _Runs(cond=cond, ok=ok, channels=chs, units=units, scale=scale, length=length, hop=hop, fs=ds.fs_hz,
                     attrs=attrs, model=model, bearing=bearing, teeth=teeth, signals=sig)


def _healthy_reference_rms(path, cond, ok, chs, scale):
    """``{run: RMS}`` [m/s²] of the dataset's healthy runs at the nominal speed nearest each ok run's (a
    fixed sensor noise floor for ``noise_reference="healthy"``); per channel for several channels."""
    from racewave.diagnostics.io import schema as S
    from racewave.diagnostics.io.dataset import open_dataset

    speed_all, _ = _nominal_speed(cond)
    healthy = (cond["label"].to_numpy() == "healthy") & (cond["status"].to_numpy() == S.STATUS_OK)
    if not healthy.any():
        raise InputError(f"{path} has no healthy runs to refer the SNR to (noise_reference='healthy')")
    with open_dataset(path) as ds:
        h_runs = cond.index[healthy].to_numpy()
        h_sig = ds.signals(h_runs, chs) * scale[None, :, :]
    h_rms = h_sig.std(axis=-1)  # (run, channel)
    h_speed = speed_all[healthy]
    pos = {r: k for k, r in enumerate(cond.index)}
    ref_rms = {}
    for r in ok:
        sp = speed_all[pos[r]]
        near = h_speed[np.argmin(np.abs(h_speed - sp))]
        ref = h_rms[h_speed == near].mean(axis=0)
        ref_rms[int(r)] = ref[0] if len(chs) == 1 else ref
    return ref_rms


#: condition columns every window row carries
_WINDOW_COLUMNS = ("run", "group_id", "label", "race", "wavenumber", "amplitude_um", "is_multiple_of_Z",
                   "wavenumber_class", "shaft_hz", "speed_kmh", "load_kn", "seed", "replicate", "kind", "defect",
                   "defect_width_mm", "spectrum_rms_um")


def _noisy_windows(sig, cond, ok, snrs, n_noise, noise_seed, starts, length, ref_rms):
    """The windows of every run, SNR and noise realisation (noise streams spawned per (run, SNR,
    realisation) from ``noise_seed``), and one metadata row per window."""
    root = np.random.SeedSequence(int(noise_seed))
    windows, rows = [], []
    for i, r in enumerate(ok):
        c = cond.loc[r]
        for si, snr in enumerate(snrs):
            for k in range(int(n_noise) if snr is not None else 1):
                if snr is None:
                    x = sig[i]
                else:
                    ss = np.random.SeedSequence(root.entropy, spawn_key=(int(r), si, k))
                    x = add_sensor_noise(sig[i], float(snr), np.random.default_rng(ss),
                                         reference_rms=ref_rms.get(int(r)))
                for j, s in enumerate(starts):
                    windows.append(x[..., s:s + length])
                    row = {name: (int(r) if name == "run" else c.get(name, np.nan)) for name in _WINDOW_COLUMNS}
                    row.update(window=j, snr_db=np.nan if snr is None else float(snr), noise_realisation=k)
                    rows.append(row)
    return windows, rows


def target_values(meta, target):
    """``(y, mask)``: target values of the windows and the windows that take part.

    ``condition``: label strings of every window; ``multiple``: 0/1 of the wavy windows only;
    ``amplitude``: Δ_w [µm] of every window (healthy = 0); ``kind``: fault-kind strings of every window
    (a dataset of schema 1.0 has no ``kind``: its faulty runs are waviness).
    """
    if target not in TARGETS:
        raise InputError(f"target must be one of {list(TARGETS)}, got {target!r}")
    if target == "condition":
        y = meta["label"].astype(str).to_numpy()
        bad = sorted(set(y) - set(CONDITION_CLASSES))
        if bad:
            raise InputError(f"unknown labels {bad}; expected {list(CONDITION_CLASSES)}")
        return y, np.ones(len(meta), dtype=bool)
    if target == "kind":
        kind = meta["kind"] if "kind" in meta else None
        if kind is None or kind.isna().all():
            kind = np.where(meta["label"].astype(str) == "healthy", "healthy", "waviness")
        y = np.asarray(kind).astype(str)
        bad = sorted(set(y) - set(KIND_CLASSES))
        if bad:
            raise InputError(f"unknown fault kinds {bad}; expected {list(KIND_CLASSES)}")
        return y, np.ones(len(meta), dtype=bool)
    if target == "multiple":
        mask = (meta["label"] != "healthy").to_numpy()
        return meta["is_multiple_of_Z"].to_numpy(int)[mask], mask
    return meta["amplitude_um"].to_numpy(float), np.ones(len(meta), dtype=bool)
