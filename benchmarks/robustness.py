"""Robustness of the rule-based diagnosis to what field recordings do to a signal: a wrong nominal speed, a
drifting speed, other sampling rates, a DC offset, strong discrete lines at the defect frequencies of a
healthy machine, a mildly impulsive healthy machine, a band-limited sensor, clipping, spliced buffers.

    .venv/bin/python benchmarks/robustness.py                 # full records under ../shared/data
    .venv/bin/python benchmarks/robustness.py --fixtures      # the crops in tests/data (fast)
    .venv/bin/python benchmarks/robustness.py --only speed,drift

Each perturbation is applied to every inner/outer-race record and to the healthy record(s); the table
gives, per perturbation and fault type, how many keep the right location (races) or ``none`` (healthy),
how many get a wrong location or a false alarm, and how many keep the unperturbed verdict. The speed
perturbations drop the stored speed and give the perturbed value as the only nominal one (the
refinement must find the shaft), and also give it *beside* the stored one (the stored one must win).
Data: CWRU Bearing Data Center, MFPT Society bearing data (cite them). No rule reads the labels; the
perturbations are the same for every record (:mod:`racewave.diagnostics.perturb`, shared with
``tests/validation/test_robustness.py``, which asserts the properties on the fixtures, not these figures).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from real_data import _default_folder  # noqa: E402

from racewave.diagnostics.labelled import EXPECTED, load_records  # noqa: E402
from racewave.diagnostics.perturb import (band_limited, clipped, drifting, resampled, spliced,  # noqa: E402
                                          with_lines, with_offset, without_speed)
from racewave.diagnostics.scoring import score_record, speed_from_metadata  # noqa: E402


def perturbations(source_bearing, shaft_hz):
    """{name: function(record) -> (record, kwargs for score_record)}."""
    out = {}
    for d in (-0.05, -0.03, -0.01, 0.01, 0.03, 0.05):
        out[f"speed {100 * d:+.0f} % alone"] = (lambda r, d=d: (without_speed(r), {"shaft_hz": shaft_hz * (1 + d)}))
        out[f"speed {100 * d:+.0f} % given"] = (lambda r, d=d: (r, {"shaft_hz": shaft_hz * (1 + d)}))
    out["drift ±10 %"] = lambda r: (drifting(r), {})
    for fs in (20_000.0, 25_600.0, 48_000.0, 51_200.0):
        out[f"resampled {fs / 1000:g} kHz"] = (lambda r, fs=fs: (resampled(r, fs), {}))
    out["DC offset 3 sigma"] = lambda r: (with_offset(r), {})
    out["lines at BPFO+BPFI"] = lambda r: (with_lines(r, source_bearing, shaft_hz), {})
    out["band-limited 5 kHz"] = lambda r: (band_limited(r), {})
    out["clipped at 50 % of peak"] = lambda r: (clipped(r), {})
    out["5 spliced buffers"] = lambda r: (spliced(r), {})
    return out


def run(records, only=None):
    rows = []
    for source, name, label, brg, rec, nominal in records:
        expected = EXPECTED.get(label, label)
        if expected not in ("inner_race", "outer_race", "none"):
            continue
        shaft = speed_from_metadata(rec.metadata) or nominal
        base = score_record(rec, brg, nominal).diagnosis.location
        for pname, fn in perturbations(brg, shaft).items():
            if only and not any(pname.startswith(o) for o in only):
                continue
            if pname.startswith("lines") and expected != "none":
                continue
            prec, kw = fn(rec)
            kw = {"shaft_hz": nominal, **kw}
            c0 = time.process_time()
            res = score_record(prec, brg, **kw)
            loc = res.diagnosis.location
            rows.append({"perturbation": pname, "source": source, "file": name, "label": label, "expected": expected,
                         "baseline": base, "location": loc, "right": loc == expected,
                         "wrong": loc not in ("none", "uncertain", expected), "same": loc == base,
                         "cpu_s": time.process_time() - c0})
    return pd.DataFrame(rows)


def table(df):
    g = df.groupby(["perturbation", "label"])
    out = pd.DataFrame({"records": g.size(), "right": g["right"].sum(), "wrong/false alarm": g["wrong"].sum(),
                        "same verdict": g["same"].sum()})
    order = list(dict.fromkeys(df["perturbation"]))
    return out.reindex(order, level=0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=None)
    ap.add_argument("--fixtures", action="store_true", help="the crops in tests/data instead of ../shared/data")
    ap.add_argument("--only", help="comma-separated perturbation name prefixes (speed, drift, resampled, DC, lines, "
                    "band, clipped, 5 spliced)")
    ap.add_argument("--details", action="store_true", help="also list every record that is not right, per perturbation")
    args = ap.parse_args(argv)
    folder = (ROOT / "tests" / "data") if args.fixtures else (args.folder or _default_folder())
    if not folder.exists():
        print(f"robustness: no data folder {folder}", file=sys.stderr)
        return 2
    only = [o.strip() for o in args.only.split(",")] if args.only else None
    t0 = time.perf_counter()
    df = run(load_records(folder, fixtures=args.fixtures), only)
    pd.set_option("display.width", 200)
    pd.set_option("display.max_rows", 500)
    print(f"Robustness of the rule-based diagnosis on {df['file'].nunique()} records under {folder}")
    print("(CWRU Bearing Data Center; MFPT Society bearing data); races: right location; normal: 'none'\n")
    print(table(df).to_string())
    if args.details:
        bad = df[~df["right"]]
        print("\nrecords not right (perturbation, file, unperturbed verdict -> perturbed verdict):")
        for r in bad.to_dict(orient="records"):
            print(f"  {r['perturbation']:<24s} {r['file']:<28s} {r['label']:<11s} {r['baseline']} -> {r['location']}"
                  + ("  WRONG" if r["wrong"] else ""))
    races = df[df["expected"] != "none"]
    print(f"\nall perturbations: races right {int(races['right'].sum())}/{len(races)}, wrong locations "
          f"{int(races['wrong'].sum())}, healthy false alarms {int(df[df['expected'] == 'none']['wrong'].sum())}; "
          f"CPU {df['cpu_s'].sum():.0f} s, wall {time.perf_counter() - t0:.0f} s (shared machine)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
