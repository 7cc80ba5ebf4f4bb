"""Rule-based diagnosis on real bearing recordings: per-record table, totals per fault type, the
leave-one-source-out protocol, and golden verdict files.

    .venv/bin/python benchmarks/real_data.py                    # every record under ../shared/data
    .venv/bin/python benchmarks/real_data.py --loso             # + leave-one-source-out (fits on one rig)
    .venv/bin/python benchmarks/real_data.py --fixtures         # the crops in tests/data instead
    .venv/bin/python benchmarks/real_data.py --write-golden     # rewrite tests/data/golden_real_data.json
    .venv/bin/python benchmarks/real_data.py --fixtures --write-golden   # ... golden_fixtures.json
    .venv/bin/python benchmarks/real_data.py FOLDER [--labels FILE] [--bearing NAME] [--json OUT.json]

Data (cite when reporting): Case Western Reserve University Bearing Data Center (SKF 6205 drive-end
bearing, 12 kHz; normal baseline 97.mat at 48 kHz; DE, FE and BA accelerometers) and the MFPT Society
bearing fault data (NICE bearing, 48 828 Hz). Each folder holds a ``records.csv`` label file (columns
``file`` and ``fault`` or ``label``; optional ``bearing``). No rule reads the labels.

Speed: the record's own (``X###RPM``, MFPT ``rate``), refined by the shaft-harmonic comb as ``racewave
score`` does. Records without one (CWRU 3001/3002/3005/3006) are given the label file's median speed as
a nameplate-like nominal value, which the comb then refines (the README gives 1797/1772 rpm).
Channels: every accelerometer of the file, as ``racewave score`` analyses them.

Verdicts: a fault record is *correct* (right location), *wrong* (another location), *missed*
(``none``) or *uncertain*; a healthy record is correct (``none``), a *false alarm* (a location) or
uncertain. A ball fault blamed on a race is counted as *wrong*.

**Protocol.** The shipped rules fit nothing: every threshold comes from theory (false-alarm
probability of a noise spectrum line with Bonferroni corrections, the kurtosis bound of an
amplitude-modulated Gaussian background, the shaft-comb z-test), so their figure on each source is the
same whether that source is called calibration or evaluation. The design choices (which routes, the
corroboration by two routes, the band constraint) were made by people who had seen these records: the
in-sample figure says how the rules do here, not on new rigs. ``--loso`` adds the honest protocol for a
tuned variant: on one source (CWRU or MFPT) it picks the family-wise false-alarm probability and the
number of corroborating routes from a grid (most inner/outer-race records right with no false alarm and
no wrong location), and reports that choice on the other source.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from racewave.diagnostics.labelled import (golden, grid_runs, leave_one_source_out, load_records,  # noqa: E402
                                           summary, totals, verdict_table)

GOLDEN_REAL = ROOT / "tests" / "data" / "golden_real_data.json"
GOLDEN_FIXTURES = ROOT / "tests" / "data" / "golden_fixtures.json"


def _default_folder():
    env = os.environ.get("RACEWAVE_SHARED")
    return Path(env) / "data" if env else ROOT.parent / "shared" / "data"


def _line(tag, s):
    pct = 100.0 * s["races_correct"] / max(s["races"], 1)
    return (f"{tag:<38s} inner/outer {s['races_correct']:>2d}/{s['races']:<2d} ({pct:5.1f} %)  wrong {s['wrong']}  "
            f"false alarms {s['false_alarms']}/{s['healthy']}  healthy none {s['healthy_none']}/{s['healthy']}  "
            f"ball right {s['balls_correct']}/{s['balls']} (blamed on a race {s['ball_blamed_on_race']})")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=None, help="folder of recordings (default ../shared/data)")
    ap.add_argument("--labels", help="records.csv-style label file (default: every records.csv under FOLDER)")
    ap.add_argument("--bearing", help="bearing for every record (catalogue name or TOML)")
    ap.add_argument("--fixtures", action="store_true", help="score the crops in tests/data instead")
    ap.add_argument("--loso", action="store_true", help="also run the leave-one-source-out protocol")
    ap.add_argument("--write-golden", action="store_true", help="rewrite the golden verdict file")
    ap.add_argument("--json", help="also write the per-record table and totals as JSON")
    args = ap.parse_args(argv)
    folder = (ROOT / "tests" / "data") if args.fixtures else (args.folder or _default_folder())
    if not folder.exists():
        print(f"real_data: no data folder {folder} (give one on the command line)", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    records = load_records(folder, args.labels, args.bearing, fixtures=args.fixtures)
    df = verdict_table(folder, records=records)
    wall = time.perf_counter() - t0
    pd.set_option("display.width", 220)
    show = df.drop(columns=["expected", "source"]).copy()
    for c, fmt in (("kurtosis", "{:.1f}"), ("kurtosis_pw", "{:.2f}"), ("shaft_hz", "{:.3f}"), ("cpu_s", "{:.2f}")):
        show[c] = show[c].map(fmt.format)
    print(f"Rule-based diagnosis on {len(df)} real recordings under {folder}")
    print("(CWRU Bearing Data Center; MFPT Society bearing data)\n")
    print(show.to_string(index=False))
    print("\nTotals per fault type (shipped rules, theory thresholds; in-sample: the design saw these records):")
    print(totals(df).to_string(float_format=lambda v: f"{v:.1f}"))
    print()
    print(_line("all sources", summary(df)))
    for src in sorted(df["source"].unique()):
        print(_line(f"  {src}", summary(df[df["source"] == src])))
    print(f"CPU {df['cpu_s'].sum():.1f} s in score_record, wall {wall:.1f} s (load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    loso = None
    if args.loso:
        by_cfg = grid_runs(records)
        loso = leave_one_source_out(records, by_cfg)
        print("\nThe grid of the fit, per source (what each setting gives; the fit sees one source only):")
        for (alpha, k), g in by_cfg.items():
            for src in sorted(g["source"].unique()):
                print("  " + _line(f"false_alarm {alpha:g}, min_routes {k}, {src}", summary(g[g["source"] == src])))
        print("\nLeave-one-source-out (grid: false_alarm x min_routes fitted on the calibration source):")
        for r in loso:
            print(f"  calibrated on {r['calibrated_on']} -> false_alarm {r['false_alarm']:g}, min_routes {r['min_routes']}")
            print("    " + _line(f"calibration ({r['calibrated_on']}, in-sample)", r["calibration"]))
            print("    " + _line(f"evaluation ({r['evaluated_on']}, unseen)", r["evaluation"]))
    if args.write_golden:
        path = GOLDEN_FIXTURES if args.fixtures else GOLDEN_REAL
        path.write_text(json.dumps({"generator": "benchmarks/real_data.py" + (" --fixtures" if args.fixtures else "")
                                    + " --write-golden", "records": golden(df)}, indent=1, sort_keys=True) + "\n")
        print(f"\nwrote {path}")
    if args.json:
        Path(args.json).write_text(json.dumps({"records": df.to_dict(orient="records"),
                                               "totals": totals(df).reset_index().to_dict(orient="records"),
                                               "summary": summary(df), "loso": loso}, indent=2, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
