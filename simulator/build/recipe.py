"""Dataset recipes (TOML): validation and expansion of the grid into simulations and runs.

A recipe names a base configuration (model, preset, config overrides, duration, output rate,
channels), one or more grid blocks whose axes are crossed, a sensor model applied after simulation
and the machine-learning windows. ``datasets/README.md`` documents every key; this module is the
authority on what is accepted. Units are those of the key names (``_um`` µm, ``_kmh`` km/h, ``_hz`` Hz,
``_kn`` kN, ``_knm`` kN·m, ``_s`` s).

Expansion is deterministic: blocks in file order; inside a block the axes nest in the order of
:data:`AXES` (race outermost, seed innermost); the healthy race ``none`` collapses the wavenumber,
amplitude and waviness-spectrum axes to ``N_w = 0, Δ_w = 0``, no spectrum, and the defect location ``none``
collapses the defect width, depth and angle to 0; exact duplicates are dropped (first occurrence kept). Each
remaining grid point is one *simulation* (a task); ``replicates`` turns it into that many *runs*, which
differ only in their sensor noise and share the simulation's ``group_id``.
"""
from __future__ import annotations

import hashlib
import itertools
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from racewave.diagnostics.errors import InputError, check_range

from .sensor import SensorModel

__all__ = ["Recipe", "Task", "load_recipe", "parse_recipe", "expand_wavenumbers", "AXES", "MODELS"]

MODELS = ("rig", "locomotive")

#: grid axes in nesting order -> (models it applies to, validator)
AXES = ("race", "wavenumber", "amplitude_um", "spectrum_rms_um", "spectrum_decay", "defect", "defect_width_mm",
        "defect_depth_um", "defect_angle_deg", "bearing", "speed_kmh", "shaft_hz", "load_kn", "unbalance_um",
        "misalignment_n", "track_class", "torque_knm", "seed")
#: fault axes shared by both models (docs/faults.md): waviness spectrum on ``race``, localized defect
FAULT_AXES = {"spectrum_rms_um", "spectrum_decay", "defect", "defect_width_mm", "defect_depth_um", "defect_angle_deg"}
_MODEL_AXES = {
    "rig": {"race", "wavenumber", "amplitude_um", "shaft_hz", "load_kn", "unbalance_um", "misalignment_n", "seed",
            "bearing"} | FAULT_AXES,
    "locomotive": {"race", "wavenumber", "amplitude_um", "speed_kmh", "track_class", "torque_knm", "seed"}
    | FAULT_AXES,
}
#: localized-defect locations of the ``defect`` axis (``none`` = no defect)
DEFECTS = ("none", "inner", "outer", "element")
_RANGES = {  # physical sanity limits [unit of the key]; the models check their own finer limits
    "amplitude_um": (0.0, 50.0, "um"),
    "spectrum_rms_um": (0.0, 50.0, "um"),
    "spectrum_decay": (0.0, 6.0, "-"),
    "defect_width_mm": (0.0, 50.0, "mm"),
    "defect_depth_um": (0.0, 10000.0, "um"),
    "defect_angle_deg": (-360.0, 360.0, "deg"),
    "speed_kmh": (1.0, 200.0, "km/h"),
    "shaft_hz": (0.1, 500.0, "Hz"),
    "load_kn": (0.0, 1000.0, "kN"),
    "unbalance_um": (0.0, 50000.0, "um"),
    "misalignment_n": (0.0, 5e5, "N"),
    "torque_knm": (-30.0, 30.0, "kN m"),
}
_TOP = {"dataset", "base", "grid", "sensor", "windows"}
_DATASET = {"name", "description", "seed", "dtype"}
_BASE = {"model", "preset", "duration_s", "output_rate_hz", "channels", "overrides"}
_GRID = set(AXES) | {"replicates", "spectrum_orders"}
_WINDOWS = {"length_s", "overlap"}


def _unknown(section: str, given, allowed) -> None:
    extra = sorted(set(given) - set(allowed))
    if extra:
        raise InputError(f"unknown key {extra[0]!r} in [{section}]; allowed: {', '.join(sorted(allowed))}")


def _int(name, v, low, high):
    if isinstance(v, bool) or not isinstance(v, int):
        raise InputError(f"{name} must be an integer in [{low}, {high}], got {v!r}")
    if not low <= v <= high:
        raise InputError(f"{name} must be an integer in [{low}, {high}], got {v!r}")
    return int(v)


def _list(name, v):
    if isinstance(v, list):
        if not v:
            raise InputError(f"grid axis {name} must not be empty")
        return v
    return [v]


def expand_wavenumbers(spec, name="wavenumber") -> list:
    """Wavenumbers from a list, a scalar, ``{start, stop, step}`` (stop inclusive) or
    ``{multiples_of = Z, q = [1, 2], offsets = [-1, 0, 1]}`` (gives ``qZ + offset``, so qZ±1 orders
    are one line). Each N_w is an integer in [0, 1000]."""
    if isinstance(spec, dict):
        if "multiples_of" in spec:
            _unknown(name, spec, {"multiples_of", "q", "offsets"})
            z = _int(f"{name}.multiples_of", spec["multiples_of"], 1, 1000)
            qs = [_int(f"{name}.q", q, 1, 100) for q in _list(f"{name}.q", spec.get("q", [1]))]
            offs = [_int(f"{name}.offsets", o, -z + 1, z - 1) for o in _list(f"{name}.offsets", spec.get("offsets", [0]))]
            values = [q * z + o for q in qs for o in offs]
        else:
            _unknown(name, spec, {"start", "stop", "step"})
            if "start" not in spec or "stop" not in spec:
                raise InputError(f"{name} range needs start and stop (inclusive), got {spec}")
            start = _int(f"{name}.start", spec["start"], 0, 1000)
            stop = _int(f"{name}.stop", spec["stop"], start, 1000)
            step = _int(f"{name}.step", spec.get("step", 1), 1, 1000)
            values = list(range(start, stop + 1, step))
    else:
        values = [_int(name, v, 0, 1000) for v in _list(name, spec)]
    return list(dict.fromkeys(values))


def _seeds(spec) -> list:
    if isinstance(spec, dict):
        _unknown("grid.seed", spec, {"start", "count"})
        start = _int("seed.start", spec.get("start", 0), 0, 2**62)
        count = _int("seed.count", spec.get("count", 1), 1, 100000)
        return list(range(start, start + count))
    return list(dict.fromkeys(_int("seed", s, 0, 2**62) for s in _list("seed", spec)))


@dataclass(frozen=True)
class Task:
    """One simulation of the grid: ``replicates`` runs ``first_run .. first_run + replicates - 1``.

    ``conditions`` holds the grid values (race, wavenumber, amplitude_um, seed, and the model's
    speed/load axes that the recipe sets); ``index`` is also the runs' ``group_id``.
    """

    index: int
    first_run: int
    replicates: int
    conditions: dict


@dataclass(frozen=True)
class Recipe:
    """A validated dataset recipe. ``text`` is the TOML verbatim; ``sha256`` its hash."""

    text: str
    name: str
    description: str
    seed: int
    dtype: str
    model: str
    preset: str
    duration_s: float
    output_rate_hz: float
    channels: tuple
    overrides: dict
    blocks: tuple
    sensor: SensorModel | None
    window_length_s: float
    window_overlap: float
    source: str = ""
    tasks: tuple = field(default=(), compare=False, repr=False)

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()

    @property
    def n_tasks(self) -> int:
        return len(self.tasks)

    @property
    def n_runs(self) -> int:
        return sum(t.replicates for t in self.tasks)

    def to_dict(self) -> dict:
        return {"name": self.name, "seed": self.seed, "model": self.model, "preset": self.preset,
                "duration_s": self.duration_s, "output_rate_hz": self.output_rate_hz, "channels": list(self.channels),
                "n_tasks": self.n_tasks, "n_runs": self.n_runs, "sha256": self.sha256}


def _parse_block(i, block, model) -> dict:
    where = "grid" if i is None else f"grid #{i + 1}"
    if not isinstance(block, dict):
        raise InputError(f"[{where}] must be a table")
    _unknown(where, block, _GRID)
    for axis in block:
        if axis in _MODEL_AXES["rig"] | _MODEL_AXES["locomotive"] and axis not in _MODEL_AXES[model]:
            raise InputError(f"grid axis {axis} does not apply to model {model!r}; its axes are "
                             f"{', '.join(sorted(_MODEL_AXES[model]))}")
    out = {}
    races = _list("race", block.get("race", ["none"]))
    for r in races:
        if r not in ("none", "inner", "outer"):
            raise InputError(f"race must be one of none, inner, outer, got {r!r}")
    out["race"] = list(dict.fromkeys(races))
    out["wavenumber"] = expand_wavenumbers(block.get("wavenumber", [0]))
    amps = []
    for a in _list("amplitude_um", block.get("amplitude_um", [0.0])):
        if isinstance(a, bool) or not isinstance(a, (int, float)):
            raise InputError(f"amplitude_um must be a number in [0, 50] um, got {a!r}")
        amps.append(check_range("amplitude_um", a, *_RANGES["amplitude_um"][:2], unit="um"))
    out["amplitude_um"] = list(dict.fromkeys(amps))
    for axis in ("speed_kmh", "shaft_hz", "load_kn", "unbalance_um", "misalignment_n", "torque_knm", "spectrum_rms_um", "spectrum_decay",
                 "defect_width_mm", "defect_depth_um", "defect_angle_deg"):
        if axis in block:
            lo, hi, unit = _RANGES[axis]
            vals = []
            for v in _list(axis, block[axis]):
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    raise InputError(f"{axis} must be a number in [{lo:g}, {hi:g}] {unit}, got {v!r}")
                vals.append(check_range(axis, v, lo, hi, unit=unit))
            out[axis] = list(dict.fromkeys(vals))
    if "defect" in block:
        defects = _list("defect", block["defect"])
        for d in defects:
            if d not in DEFECTS:
                raise InputError(f"defect must be one of {', '.join(DEFECTS)}, got {d!r}")
        out["defect"] = list(dict.fromkeys(defects))
        if any(d != "none" for d in defects):
            for key in ("defect_width_mm", "defect_depth_um"):
                if key not in block:
                    raise InputError(f"a grid block with a localized defect needs {key}")
    if "bearing" in block:
        vals = []
        for v in _list("bearing", block["bearing"]):
            if not isinstance(v, str) or not v.strip():
                raise InputError(f"bearing must be a catalogue name or a TOML file, got {v!r}")
            vals.append(v)
        out["bearing"] = list(dict.fromkeys(vals))
    if "spectrum_orders" in block:
        so = block["spectrum_orders"]
        if not (isinstance(so, list) and len(so) == 2):
            raise InputError(f"spectrum_orders must be [first, last], got {so!r}")
        first = _int("spectrum_orders[0]", so[0], 1, 2000)
        out["spectrum_orders"] = [first, _int("spectrum_orders[1]", so[1], first, 2000)]
    if "track_class" in block:
        vals = []
        for v in _list("track_class", block["track_class"]):
            if isinstance(v, bool) or not isinstance(v, (str, int)) or str(v).strip() == "":
                raise InputError(f"track_class must be a class name or number, got {v!r}")
            vals.append(v)
        out["track_class"] = list(dict.fromkeys(vals))
    out["seed"] = _seeds(block.get("seed", [0]))
    out["replicates"] = _int("replicates", block.get("replicates", 1), 1, 1000)
    return out


def _expand(blocks) -> tuple:
    seen = {}
    for block in blocks:
        axes = [a for a in AXES if a in block]
        for values in itertools.product(*(block[a] for a in axes)):
            cond = dict(zip(axes, values))
            if cond["race"] == "none":
                cond["wavenumber"], cond["amplitude_um"] = 0, 0.0
                for key in ("spectrum_rms_um", "spectrum_decay"):
                    if key in cond:
                        cond[key] = 0.0
            if cond.get("defect", "none") == "none":
                for key in ("defect_width_mm", "defect_depth_um", "defect_angle_deg"):
                    if key in cond:
                        cond[key] = 0.0
            if cond.get("spectrum_rms_um", 0.0) > 0 and "spectrum_orders" in block:
                cond["spectrum_orders"] = tuple(block["spectrum_orders"])
            key = tuple(sorted((k, repr(v)) for k, v in cond.items()))
            if key not in seen:
                seen[key] = (cond, block["replicates"])
    tasks, first = [], 0
    for i, (cond, reps) in enumerate(seen.values()):
        tasks.append(Task(index=i, first_run=first, replicates=reps, conditions=cond))
        first += reps
    return tuple(tasks)


def parse_recipe(text: str, source: str = "") -> Recipe:
    """Validate recipe TOML text and expand its grid. Raises :class:`InputError` (one line) on
    bad TOML, unknown keys, missing keys or impossible values."""
    label = source or "recipe"
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{label} is not valid TOML: {exc}") from None
    _unknown("top level", data, _TOP)
    for sec in ("dataset", "base"):
        if sec not in data or not isinstance(data[sec], dict):
            raise InputError(f"{label} needs a [{sec}] table")
    ds, base = data["dataset"], data["base"]
    _unknown("dataset", ds, _DATASET)
    _unknown("base", base, _BASE)
    name = ds.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError("[dataset] name must be a non-empty string")
    seed = _int("dataset.seed", ds.get("seed", 0), 0, 2**62)
    dtype = ds.get("dtype", "float64")
    if dtype not in ("float64", "float32"):
        raise InputError(f"dataset.dtype must be float64 or float32, got {dtype!r}")
    model = base.get("model")
    if model not in MODELS:
        raise InputError(f"base.model must be one of {', '.join(MODELS)}, got {model!r}")
    preset = base.get("preset", "")
    if not isinstance(preset, str):
        raise InputError(f"base.preset must be a string, got {preset!r}")
    if preset and model == "rig":
        raise InputError("base.preset is for the locomotive (e.g. 'hx-locomotive'); the rig takes its "
                         "parameters from [base.overrides]")
    if "duration_s" not in base:
        raise InputError("[base] needs duration_s (stored seconds per run)")
    duration = check_range("base.duration_s", base["duration_s"], 0.0, 600.0, low_open=True, unit="s")
    rate = check_range("base.output_rate_hz", base.get("output_rate_hz", 20000.0), 100.0, 1e6, unit="Hz")
    if round(duration * rate) < 2:
        raise InputError(f"base.duration_s x output_rate_hz must give at least 2 samples, got {duration * rate:g}")
    channels = base.get("channels", [])
    if not isinstance(channels, list) or not all(isinstance(c, str) and c for c in channels):
        raise InputError(f"base.channels must be a list of channel names, got {channels!r}")
    if len(set(channels)) != len(channels):
        raise InputError(f"base.channels lists a channel twice: {channels}")
    overrides = base.get("overrides", {})
    if not isinstance(overrides, dict):
        raise InputError("base.overrides must be a table of configuration parameters")

    grid = data.get("grid", {})
    raw_blocks = grid if isinstance(grid, list) else [grid]
    if not raw_blocks:
        raise InputError("[[grid]] needs at least one block")
    blocks = tuple(_parse_block(None if not isinstance(grid, list) else i, b, model) for i, b in enumerate(raw_blocks))

    sensor = SensorModel.from_dict(data["sensor"], rate) if "sensor" in data else None
    win = data.get("windows", {})
    if not isinstance(win, dict):
        raise InputError("[windows] must be a table")
    _unknown("windows", win, _WINDOWS)
    wlen = check_range("windows.length_s", win.get("length_s", 0.0), 0.0, duration, unit="s")
    if 0 < wlen * rate < 2:
        raise InputError(f"windows.length_s must hold at least 2 samples at {rate:g} Hz, got {wlen}")
    wover = check_range("windows.overlap", win.get("overlap", 0.0), 0.0, 1.0, high_open=True)
    tasks = _expand(blocks)
    return Recipe(text=text, name=name.strip(), description=str(ds.get("description", "")), seed=seed, dtype=dtype,
                  model=model, preset=preset, duration_s=duration, output_rate_hz=rate, channels=tuple(channels),
                  overrides=overrides, blocks=blocks, sensor=sensor, window_length_s=wlen, window_overlap=wover,
                  source=source, tasks=tasks)


def load_recipe(path_or_text) -> Recipe:
    """A :class:`Recipe` from a ``.toml`` path (or from TOML text containing a newline)."""
    if isinstance(path_or_text, Recipe):
        return path_or_text
    if isinstance(path_or_text, str) and "\n" in path_or_text:
        return parse_recipe(path_or_text)
    path = Path(path_or_text)
    if not path.is_file():
        raise InputError(f"recipe {path} does not exist")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read recipe {path}: {exc}") from None
    return parse_recipe(text, source=str(path))

