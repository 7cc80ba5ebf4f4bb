"""``racewave train-for`` — train a classifier for one machine from a healthy recording of it.

Composes both packages (hence a simulator command): identify the machine's sensor path from its
healthy record (:func:`racewave.diagnostics.sensorpath.identify_sensor_path`), generate the target
bearing's dataset on the rig at the machine's speed and sampling rate
(:func:`racewave.simulator.build.target.target_recipe`, :func:`racewave.simulator.build.generate`), turn
the simulated forces into that machine's sensor signals (:func:`racewave.diagnostics.classify.machine_windows`:
hybrid = plus the healthy record itself, pure = plus noise shaped like it), train and evaluate with
grouped cross-validation on the simulation, and save a skops model whose domain is that machine.
``racewave score --model`` then scores that machine's recordings and refuses others.
"""
from __future__ import annotations

from racewave.diagnostics.cli.common import add_json_flag, print_json

#: the generic path of the pure route without a healthy record: three broad modes over the usual
#: accelerometer band of bearing diagnostics (fractions of fs), documented as an assumption
GENERIC_MODES = ((0.08, 0.08), (0.17, 0.06), (0.30, 0.05))
#: features of a machine model: the simulation knows the bearing, not the machine's structure, so only features
#: that do not depend on the path's shape — the squared-envelope lines and the shape indicators
#: (:class:`racewave.diagnostics.features.WavinessFeatures`, ``feature_set``)
FEATURE_SET = "envelope"


def register(sub):
    p = sub.add_parser(
        "train-for",
        help="train a classifier for one machine from a healthy recording of it (simulation + its sensor path)",
        description="Identify the machine's sensor path from a healthy recording, simulate its bearing on the rig "
        "at its speed and sampling rate (healthy, inner and outer race), pass the simulated forces through the "
        "path and add the machine's background (hybrid: the healthy record itself; pure: noise shaped like it), "
        "train with grouped cross-validation and save a model whose domain is that machine.",
    )
    p.add_argument("record", help="healthy recording of the target machine (.npz, .mat, .csv, .wav, .h5, ...)")
    p.add_argument("--bearing", required=True, help="catalogue name or TOML geometry of the machine's bearing")
    speed = p.add_mutually_exclusive_group()
    speed.add_argument("--rpm", type=float, help="shaft speed [rpm] (default: the speed stored in the record)")
    speed.add_argument("--shaft-hz", type=float, help="shaft speed [Hz]")
    p.add_argument("-o", "--output", required=True, metavar="MODEL.skops", help="model file to write")
    p.add_argument("--route", choices=("hybrid", "pure"), default="hybrid",
                   help="background of the training windows: the healthy record itself (hybrid, default) or "
                   "noise shaped like its spectrum (pure simulation)")
    p.add_argument("--channel", help="channel of the record (default: the reader's choice)")
    p.add_argument("--fs", type=float, help="sampling rate of the machine's fault recordings [Hz]; the healthy "
                   "record is resampled to it (default: the record's own)")
    p.add_argument("--modes", type=int, default=6, help="modes of the sensor path (default 6)")
    p.add_argument("--machine", help="name of the machine in the model's domain (default: the record's file stem)")
    p.add_argument("--dataset", help="keep the simulated dataset at this .h5 path (default: a temporary file)")
    p.add_argument("--quick", action="store_true", help="smallest grid (one load, one slip seed): minutes, for a first look")
    p.add_argument("--workers", type=int, default=None, help="simulation worker processes (default: the core count)")
    p.add_argument("--seed", type=int, default=0, help="seed of the background crops and the model (default 0)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing MODEL.skops (and its sidecar)")
    add_json_flag(p)
    return p


def healthy_signal(record, *, channel=None, fs=None):
    """``(samples [m/s²], fs [Hz], record)`` of one channel of a healthy record, resampled to ``fs`` if given."""
    from fractions import Fraction

    import numpy as np
    from scipy.signal import resample_poly

    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.io import read_record

    rec = read_record(record, **({"channel": channel} if channel is not None else {}))
    units = str(rec.units).replace("²", "^2")
    scale = {"g": 9.80665, "m/s^2": 1.0}.get(units)
    if scale is None:
        raise InputError(f"{record}: units {rec.units!r}; train-for needs an acceleration in g or m/s^2")
    x = np.asarray(rec.channel(0), dtype=float) * scale
    f0 = float(rec.fs_hz)
    if fs is not None and abs(float(fs) - f0) > 1e-9 * f0:
        if not 1000.0 <= float(fs) <= 1e6:
            raise InputError(f"--fs must be in [1000, 1e6] Hz, got {fs!r}")
        ratio = Fraction(float(fs) / f0).limit_denominator(1000)
        x = resample_poly(x, ratio.numerator, ratio.denominator)
        f0 = float(fs)
    return x, f0, rec


def _same_recipe(path, recipe_text) -> bool:
    """True when ``path`` is a complete dataset generated from exactly ``recipe_text``."""
    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.io import schema as S
    from racewave.diagnostics.io.dataset import open_dataset

    if not path.exists():
        return False
    try:
        with open_dataset(path) as ds:
            return bool(ds.complete) and ds.attrs.get(S.ATTR_RECIPE, "") == recipe_text
    except (InputError, OSError):
        return False


def train_for_machine(healthy, fs_hz, bearing, shaft_hz, *, route="hybrid", sensor_path=None, n_modes=6,
                      machine_name="machine", dataset=None, quick=False, workers=None, seed=0, progress=False,
                      loads_kn=None, seeds=None, widths_mm=None, elements=False, ratios_db=None,
                      feature_set=FEATURE_SET):
    """Generate, window, train and evaluate a model for one machine; returns ``(pipeline, sidecar, path)``.

    ``healthy`` is the machine's healthy signal [m/s²] at ``fs_hz`` or ``None`` (then ``sensor_path`` must
    be given and the route is pure). ``sensor_path`` overrides the identification. ``dataset`` keeps the
    simulated dataset at that path (an existing complete file there is reused). ``feature_set`` is the
    extractor's (:class:`racewave.diagnostics.features.WavinessFeatures`; :data:`FEATURE_SET` says why).
    """
    import tempfile
    from pathlib import Path

    from racewave.diagnostics.classify import machine_windows, train_model
    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.sensorpath import identify_sensor_path
    from racewave.simulator.build import generate
    from racewave.simulator.build.target import target_recipe

    if healthy is None and route == "hybrid":
        raise InputError("the hybrid route needs a healthy recording of the machine")
    if sensor_path is None:
        if healthy is None:
            raise InputError("without a healthy recording, give the sensor path (modes)")
        sensor_path = identify_sensor_path(healthy, fs_hz, n_modes=n_modes, source=machine_name)
    kw = {}
    if quick:
        kw.update(loads_kn=(0.5,), seeds=(1,))
    for k, v in (("loads_kn", loads_kn), ("seeds", seeds), ("widths_mm", widths_mm)):
        if v is not None:
            kw[k] = v
    recipe = target_recipe(bearing, shaft_hz, fs_hz, name=f"train-for-{machine_name}", elements=elements, **kw)
    with tempfile.TemporaryDirectory(prefix="racewave-train-for-") as tmp:
        out = Path(dataset) if dataset else Path(tmp) / "target.h5"
        if not (dataset and _same_recipe(out, recipe)):  # a kept dataset of another recipe is regenerated
            generate(recipe, out, workers=workers, overwrite=bool(dataset), progress=progress)
        ws = machine_windows(out, sensor_path, bearing=bearing, machine_name=machine_name,
                             background=None if route == "pure" else (healthy, fs_hz), seed=seed,
                             fingerprint=healthy is not None,
                             **({} if ratios_db is None else {"ratios_db": ratios_db}))
        ws.info["recipe_toml"] = recipe
        ws.info["recipe_name"] = f"train-for-{machine_name}"
        pipe, side = train_model(ws, "condition", random_state=seed, feature_params={"feature_set": feature_set})
    return pipe, side, sensor_path


def run(args) -> int:
    from pathlib import Path

    from racewave.diagnostics.classify import read_sidecar, save_model
    from racewave.diagnostics.cli.common import check_output_file, shaft_hz_from
    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.kinematics import get_bearing
    from racewave.diagnostics.scoring import speed_from_metadata

    out = check_output_file(Path(args.output), suffixes=(".skops",), overwrite=args.overwrite, option="-o")
    if not 1 <= args.modes <= 20:
        raise InputError(f"--modes must be in [1, 20], got {args.modes}")
    if args.seed < 0:
        raise InputError(f"--seed must be an integer >= 0, got {args.seed}")
    bearing = get_bearing(args.bearing).name
    x, fs, rec = healthy_signal(args.record, channel=args.channel, fs=args.fs)
    shaft = shaft_hz_from(args.rpm, args.shaft_hz) or speed_from_metadata(rec.metadata)
    if shaft is None:
        raise InputError(f"{args.record}: no shaft speed in the record; give --rpm or --shaft-hz")
    name = args.machine or Path(args.record).stem
    pipe, side, path = train_for_machine(x, fs, bearing, float(shaft), route=args.route, n_modes=args.modes,
                                         machine_name=name, dataset=args.dataset, quick=args.quick,
                                         workers=args.workers, seed=args.seed)
    save_model(pipe, out, side)
    side = read_sidecar(out)
    if args.json:
        print_json({"model": str(out), "sidecar": str(out) + ".json", **side})
        return 0
    g = side["scores"]["grouped_cv"]
    mach = side["domain"]["machine"]
    print(f"trained for machine {name!r} ({bearing}, {shaft * 60:.0f} rpm, {fs:g} Hz, {args.route} route) on "
          f"{side['n_windows']} windows of {side['n_groups']} simulations")
    print(f"  sensor path: {path.describe()}; fit {path.fit_rms_db:.1f} dB RMS against the record's envelope")
    print(f"  grouped CV on simulation: balanced accuracy {g['balanced_accuracy']:.3f}; recall "
          + ", ".join(f"{k} {v:.3f}" for k, v in g["recall"].items()))
    fp = mach.get("fingerprint") or {}
    if fp:
        print(f"  domain: {fs:g} Hz, shaft {side['domain']['shaft_hz_min']:.3g}-{side['domain']['shaft_hz_max']:.3g} Hz, "
              f"fingerprint threshold {fp['threshold_db']:.1f} dB" + ("" if fp.get("refuse", True) else " (advisory)"))
    print(f"  model: {out}  sidecar: {out}.json")
    return 0
