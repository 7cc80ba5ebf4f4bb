"""Classifiers trained on simulation only, scored on real recordings: per source and route, beside the rules.

    .venv/bin/python benchmarks/sim_to_real.py [DATA_FOLDER] [--source cwru|mfpt|all] [--route hybrid|pure|all]
                                               [--dataset-dir DIR] [--quick] [--workers N]
                                               [--feature-set envelope|path-invariant|all]

For each source under ../shared/data (cite: Case Western Reserve University Bearing Data Center; MFPT
Society bearing fault data) a model is trained by :func:`racewave.simulator.cli.train_for.train_for_machine`
— the source's ball bearing on the rig (Hertz point contact) with inner- and outer-race pits of the CWRU EDM
diameters (0.18–0.71 mm; MFPT publishes no size, the same spread is used), random slip, three speeds (±2 %),
three loads and four rotating loads (unbalance, misalignment), the simulated forces through the machine's
sensor path — and evaluated on every real record of the source. **No real fault record enters training or
calibration.** The protocol is *not* blind in its design, though: :data:`NOT_BLIND` lists the choices that
were made after real fault records of these sets had been scored or looked at; the benchmark prints it
beside the figures.

* CWRU drive end: the healthy record 97.mat (48 kHz) is resampled to the 12 kHz of the fault records and
  split in time: its first half identifies the sensor path and (hybrid route) is the background; its
  second half is the healthy test record. Routes: hybrid and pure (noise shaped by the identified path).
* MFPT: no healthy record in the set, so no identification and no hybrid route: the pure route with a
  generic given path (``train_for.GENERIC_MODES``) and no spectral fingerprint.

Printed per source and route: per-record predictions, accuracy per class (inner / outer / healthy;
ball faults separately — the model has no ball class) beside the rule-based diagnosis
(:func:`racewave.diagnostics.scoring.score_record`) on the same records, the confusion matrix, and how
many records of the *other* source the model refuses (domain checks of ``racewave score --model``).
Record-level prediction = the class of the mean probability over the record's windows. ``fp_db`` is the
record's distance from the machine's spectral fingerprint (advisory, :mod:`racewave.diagnostics.classify.domain`).
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]

from racewave.diagnostics.classify import apply_model, save_model  # noqa: E402
from racewave.diagnostics.io import read_record  # noqa: E402
from racewave.diagnostics.record import Record  # noqa: E402
from racewave.diagnostics.scoring import score_record, speed_from_metadata  # noqa: E402
from racewave.diagnostics.sensorpath import Mode, SensorPath  # noqa: E402
from racewave.simulator.cli.train_for import FEATURE_SET, GENERIC_MODES, healthy_signal, train_for_machine  # noqa: E402

LABEL = {"inner_race": "inner", "outer_race": "outer", "normal": "healthy", "ball": "ball"}
RULE = {"inner_race": "inner", "outer_race": "outer", "none": "healthy", "rolling_element": "ball"}
SOURCES = {"cwru": ("cwru-12k-de", "skf-6205", 1797 / 60.0, 12000.0), "mfpt": ("mfpt", "mfpt-nice", 25.0, 48828.0)}
#: radial loads of the rig grid per source [kN], on the rig's rotor, whose DE bearing carries about half:
#: CWRU a 2 hp motor's rotor and coupling (rig-ball-faults.toml); MFPT 25-300 lbs on the test bearing
#: (0.11-1.33 kN, shared/data/README.md), so 0.2-2.7 kN on the rotor. --quick keeps the middle one.
LOADS_KN = {"cwru": (0.2, 0.5, 1.0), "mfpt": (0.2, 1.0, 2.7)}
NOMINAL_RPM = {0: 1797.0, 1: 1772.0}  # CWRU README: records without X###RPM
#: what in the recipe and the features was chosen after real fault records of ../shared/data had been seen
#: (everything else comes from the simulation, the data sets' published descriptions and the healthy record)
NOT_BLIND = (
    "feature set: the 'path-invariant' set (shape indicators, line and envelope prominences) replaced the full "
    "set after the full set had been scored on the CWRU fault records (every fault outside the trees' range); "
    "the 'envelope' set (shape indicators and squared-envelope lines only, the default) replaced it after the "
    "MFPT fault records had been scored (outer 0/7) and their raw-spectrum line prominences compared with the "
    "simulation's",
    "rotating loads (unbalance 0.5 and 1 x the static load, misalignment 0.5 x): added after CWRU 234/235 "
    "(0.021 in outer) had been called inner with a shaft line in their envelope spectra",
    "MFPT rig loads 0.2-2.7 kN (the DE bearing's half covers the published 25-300 lbs): corrected after the MFPT "
    "outer records had failed; the values come from the data description",
    "checked, not changed: the envelope band 0.15-0.45 fs against the MFPT fault records' kurtogram bands "
    "(13 of 14 inside 7.3-22 kHz; BPFO 26-32 dB prominent in the fixed band of every outer record)",
)


def _cpu():
    r = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return sum(x.ru_utime + x.ru_stime for x in r)


def _records(folder: Path, source: str):
    table = pd.read_csv(folder / "records.csv")
    out = []
    for row in table.to_dict(orient="records"):
        rec = read_record(folder / row["file"])
        hz = speed_from_metadata(rec.metadata)
        if hz is None and source == "cwru":
            hz = NOMINAL_RPM[int(row["motor_load_hp"])] / 60.0
        out.append((row["file"], LABEL[row["fault"]], rec, hz))
    return out


def _rule(rec, bearing, hz):
    res = score_record(rec, bearing, hz)
    d = res["diagnosis"] if isinstance(res, dict) else res.diagnosis
    loc = d["location"] if isinstance(d, dict) else d.location
    return RULE.get(loc, loc)


def run_source(folder: Path, source: str, routes, *, dataset_dir, quick, workers, feature_set=FEATURE_SET):
    sub, bearing, shaft, fs = SOURCES[source]
    recs = _records(folder / sub, source)
    healthy, test, names_split = None, [], ""
    for name, label, rec, hz in recs:
        if label == "healthy":
            x, f, _ = healthy_signal(folder / sub / name, fs=fs)
            half = x.size // 2
            healthy = x[:half]
            rec2 = Record(data=(x[half:] / 9.80665)[None, :], fs_hz=fs, channels=["DE"], units="g",
                          metadata={"shaft_hz": hz})
            test.append((name + " (2nd half, 12 kHz)", label, rec2, hz))
            names_split = (f"{name} resampled to {fs:g} Hz: its first half ({half / fs:.1f} s) identifies the sensor "
                           f"path and is the hybrid background, its second half ({(x.size - half) / fs:.1f} s) is the "
                           "healthy test record; every fault record is a test record only")
        else:
            test.append((name, label, rec, hz))
    results = {}
    for route in routes:
        if healthy is None and route == "hybrid":
            print(f"\n== {source}: no healthy record in the set: no hybrid route (pure only)")
            continue
        path = None
        if healthy is None:
            path = SensorPath(modes=tuple(Mode(a * fs, z, 1.0) for a, z in GENERIC_MODES), floor=0.01,
                              source="generic (no healthy record)")
        ds = Path(dataset_dir) / f"sim2real-{source}{'-quick' if quick else ''}.h5"
        c0, t0 = _cpu(), time.perf_counter()
        loads = LOADS_KN[source][1:2] if quick else LOADS_KN[source]
        pipe, side, path = train_for_machine(healthy, fs, bearing, shaft, route=route, sensor_path=path,
                                             machine_name=f"{source}-de", dataset=ds, loads_kn=loads,
                                             quick=quick, workers=workers, feature_set=feature_set)
        c1, t1 = _cpu(), time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            mpath = Path(tmp) / "m.skops"
            save_model(pipe, mpath, side)
            rows = []
            for name, label, rec, hz in test:
                out = apply_model(mpath, rec, {"channel": 0}, hz, bearing)
                pred = out.get("predicted", "refused")
                p = out.get("probabilities", {})
                rows.append({"file": name, "label": label, "model": pred, "p_max": max(p.values()) if p else float("nan"),
                             "rules": _rule(rec, bearing, hz), "fp_db": out.get("fingerprint_db", float("nan")),
                             "p": p, "reasons": "; ".join(out.get("reasons", []))})
            other = "mfpt" if source == "cwru" else "cwru"
            refused = n_other = 0
            osub, obearing = SOURCES[other][0], SOURCES[other][1]
            if (folder / osub).exists():
                for name, label, rec, hz in _records(folder / osub, other):
                    n_other += 1
                    refused += apply_model(mpath, rec, {"channel": 0}, hz, obearing)["status"] != "ok"
        df = pd.DataFrame(rows)
        g = side["scores"]["grouped_cv"]
        print(f"\n== {source}, {route} route: trained on {side['n_windows']} simulated windows of {side['n_groups']} "
              f"simulations in {t1 - t0:.0f} s wall / {c1 - c0:.0f} s CPU (incl. generation; shared 2-core machine)")
        print(f"   sensor path: {path.describe()}" + (f", fit {path.fit_rms_db:.1f} dB RMS" if path.fit_rms_db else ""))
        print(f"   in-sample-free check on simulation (grouped CV): balanced accuracy {g['balanced_accuracy']:.3f}, "
              "recall " + ", ".join(f"{k} {v:.3f}" for k, v in g["recall"].items()))
        print("   records: " + (f"{names_split}" if names_split else "every record of the source is a test record"))
        print(df.drop(columns=["p"]).to_string(index=False, float_format=lambda v: f"{v:.2f}"))
        print("   accuracy per class on the real records (out of sample):")
        for cls in ("inner", "outer", "healthy", "ball"):
            m = df["label"] == cls
            if m.any():
                target = cls if cls != "ball" else "ball"
                acc_m = (df.loc[m, "model"] == target).mean()
                acc_r = (df.loc[m, "rules"] == target).mean()
                print(f"     {cls:8s} n={int(m.sum()):2d}  model {100 * acc_m:5.1f} %   rules {100 * acc_r:5.1f} %"
                      + ("   (the model has no ball class)" if cls == "ball" else ""))
        core = df["label"].isin(["inner", "outer", "healthy"])
        print(f"     inner/outer/healthy: model {100 * (df.loc[core, 'model'] == df.loc[core, 'label']).mean():.1f} %, "
              f"rules {100 * (df.loc[core, 'rules'] == df.loc[core, 'label']).mean():.1f} %")
        labels = ["inner", "outer", "healthy", "ball"]
        cm = pd.crosstab(df["label"], df["model"]).reindex(index=[c for c in labels if c in set(df["label"])],
                                                            fill_value=0)
        print("   confusion matrix (rows true, columns model):")
        print("   " + cm.to_string().replace("\n", "\n   "))
        print(f"   records of the other source ({other}) refused: {refused}/{n_other}")
        results[(source, route)] = df
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=None)
    ap.add_argument("--source", choices=("cwru", "mfpt", "all"), default="all")
    ap.add_argument("--route", choices=("hybrid", "pure", "all"), default="all")
    ap.add_argument("--dataset-dir", default=str(ROOT / "datasets"), help="where the simulated datasets are kept")
    ap.add_argument("--quick", action="store_true", help="one load and one slip seed (the train-for --quick grid)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--feature-set", choices=("envelope", "path-invariant", "all"), default=FEATURE_SET,
                    help=f"features of the models (default {FEATURE_SET})")
    args = ap.parse_args(argv)
    env = os.environ.get("RACEWAVE_SHARED")
    folder = args.folder or (Path(env) / "data" if env else ROOT.parent / "shared" / "data")
    if not folder.exists():
        print(f"sim_to_real: no data folder {folder}", file=sys.stderr)
        return 2
    routes = ("hybrid", "pure") if args.route == "all" else (args.route,)
    print(f"sim_to_real: feature set {args.feature_set!r}, {'--quick grid' if args.quick else 'full grid'}; "
          "no real fault record enters training or calibration; chosen after real fault records had been seen:")
    for line in NOT_BLIND:
        print(f"  - {line}")
    for source in (("cwru", "mfpt") if args.source == "all" else (args.source,)):
        run_source(folder, source, routes, dataset_dir=args.dataset_dir, quick=args.quick, workers=args.workers,
                   feature_set=args.feature_set)
    return 0


if __name__ == "__main__":
    sys.exit(main())
