"""The rule-based diagnosis scored against labelled recordings: label files, the verdict of each record,
totals per fault type, the leave-one-source-out protocol and the golden-verdict form.

A folder holds recordings and a ``records.csv`` label file (columns ``file`` and ``fault`` or ``label``;
optional ``bearing``); no rule reads the labels. A fault record is *correct* (right location), *wrong*
(another location), *missed* (``none``) or *uncertain*; a healthy record is correct (``none``), a *false
alarm* (a location) or uncertain; a ball fault blamed on a race is *wrong*. Records without a stored speed
get the label file's median speed as a nameplate-like nominal value, which the shaft comb refines.

**Protocol** (:func:`leave_one_source_out`): the shipped rules fit nothing (every threshold comes from
theory), so their figure on a source is in-sample for the design only. A tuned variant picks the family-wise
false-alarm probability and the number of corroborating routes from :data:`LOSO_GRID` on one source (most
inner/outer-race records right with no false alarm and no wrong location) and is reported on the others.
``benchmarks/real_data.py`` prints these tables; ``tests/validation/test_golden_verdicts.py`` pins the
verdicts of the fixtures. Units: shaft speeds [Hz], CPU times [s].
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from .diagnosis import DiagnosisRules
from .errors import InputError
from .io import read_record
from .scoring import score_record, speed_from_metadata

__all__ = ["EXPECTED", "LOSO_GRID", "label_files", "bearing_for", "verdict", "load_records", "verdict_table",
           "totals", "summary", "grid_runs", "leave_one_source_out", "golden"]

#: label (as label files spell it) -> the location a correct diagnosis names
EXPECTED = {"inner_race": "inner_race", "outer_race": "outer_race", "ball": "rolling_element",
            "rolling_element": "rolling_element", "normal": "none", "healthy": "none", "none": "none"}
#: the grid of the leave-one-source-out fit: (false_alarm, min_routes)
LOSO_GRID = [(a, k) for a in (1e-2, 1e-3, 1e-4, 1e-6) for k in (1, 2)]


def bearing_for(folder: Path, row, override):
    """The bearing of a label-file row: ``override``, the row's ``bearing`` column, or the rig the folder's name
    says (CWRU: SKF 6205, MFPT: NICE)."""
    if override:
        return override
    if "bearing" in row and isinstance(row["bearing"], str) and row["bearing"]:
        return row["bearing"]
    name = str(folder).lower()
    if "cwru" in name:
        return "skf-6205"
    if "mfpt" in name:
        return "mfpt-nice"
    raise InputError(f"no bearing for {folder}: add a 'bearing' column or pass --bearing")


def label_files(folder: Path, labels):
    """``[(folder of the records, label file)]``: ``labels`` for ``folder``, else every ``records.csv`` with a
    fault label below it."""
    if labels is not None:
        return [(folder, Path(labels))]
    # label files only (FEMTO's records.csv lists run-to-failure snapshots without a fault label)
    found = [p for p in sorted(folder.rglob("records.csv"))
             if {"fault", "label"} & set(pd.read_csv(p, nrows=0).columns)]
    if not found:
        raise InputError(f"no records.csv label file under {folder}")
    return [(p.parent, p) for p in found]


def verdict(expected, location):
    """The verdict class of a diagnosed ``location`` against the ``expected`` one (module docstring)."""
    if expected == "none":
        return {"none": "correct", "uncertain": "uncertain"}.get(location, "false alarm")
    if location == expected:
        return "correct"
    return {"none": "missed", "uncertain": "uncertain"}.get(location, "wrong")


def _source(folder_name, file_name):
    text = f"{folder_name}/{file_name}".lower()
    return "mfpt" if "mfpt" in text else "cwru" if "cwru" in text else folder_name


def load_records(folder: Path, labels=None, bearing=None, *, fixtures=False):
    """[(source, file, label, bearing, Record, nominal_hz or None)] for every labelled record."""
    out = []
    for sub, label_file in label_files(folder, labels):
        table = pd.read_csv(label_file)
        label_col = "label" if fixtures and "label" in table.columns else ("fault" if "fault" in table.columns
                                                                           else "label")
        recs = {}
        for r in table.to_dict(orient="records"):
            path = sub / r["file"]
            if path.exists():
                recs[r["file"]] = (r, read_record(path))
        known = [hz for _, rec in recs.values() if (hz := speed_from_metadata(rec.metadata)) is not None]
        median = float(np.median(known)) if known else None
        for name, (r, rec) in recs.items():
            nominal = None
            if speed_from_metadata(rec.metadata) is None:
                if median is None:
                    raise InputError(f"{name}: no speed in the record and none in its label file")
                nominal = median
            out.append((_source(sub.name, name), name, str(r[label_col]), bearing_for(sub, r, bearing), rec, nominal))
    return out


def verdict_table(folder: Path, labels=None, bearing=None, *, rules=None, fixtures=False, records=None):
    """Per-record table (pandas) of the verdicts of ``score_record`` with ``rules``."""
    rows = []
    for source, name, label, brg, rec, nominal in (records or load_records(folder, labels, bearing,
                                                                            fixtures=fixtures)):
        c0 = time.process_time()
        res = score_record(rec, brg, nominal, rules=rules)
        cpu = time.process_time() - c0
        d = res.diagnosis
        expected = EXPECTED.get(label, label)
        rows.append({
            "source": source, "file": name, "label": label, "expected": expected, "location": d.location,
            "kind": d.kind, "verdict": verdict(expected, d.location), "rule": d.rule, "route": d.route or "",
            "channel": d.channel or "", "score": round(d.score, 3), "kurtosis": res.indicators.kurtosis,
            "kurtosis_pw": res.indicators.prewhitened_kurtosis, "shaft_hz": res.shaft_hz,
            "speed": res.speed.source, "cpu_s": cpu,
        })
    return pd.DataFrame(rows)


def totals(df: pd.DataFrame) -> pd.DataFrame:
    """Records per label and verdict class, with the share correct [%]."""
    cols = ["correct", "wrong", "missed", "uncertain", "false alarm"]
    out = df.groupby("label")["verdict"].value_counts().unstack(fill_value=0)
    for c in cols:
        if c not in out.columns:
            out[c] = 0
    out = out[cols]
    out.insert(0, "records", out.sum(axis=1))
    out["correct_%"] = 100.0 * out["correct"] / out["records"]
    return out


def summary(df: pd.DataFrame) -> dict:
    """The headline figures: inner/outer-race records right, wrong locations, false alarms, healthy none."""
    races = df[df["expected"].isin(["inner_race", "outer_race"])]
    healthy = df[df["expected"] == "none"]
    balls = df[df["expected"] == "rolling_element"]
    return {"races": len(races), "races_correct": int((races["verdict"] == "correct").sum()),
            "wrong": int((df["verdict"] == "wrong").sum()), "false_alarms": int((healthy["verdict"] == "false alarm").sum()),
            "healthy": len(healthy), "healthy_none": int((healthy["location"] == "none").sum()),
            "balls": len(balls), "balls_correct": int((balls["verdict"] == "correct").sum()),
            "ball_blamed_on_race": int(balls["location"].isin(["inner_race", "outer_race"]).sum())}


def _fit_key(s):
    """Calibration objective: no false alarm and no wrong location first, then most races right."""
    return (s["false_alarms"] == 0 and s["wrong"] == 0, s["races_correct"])


def grid_runs(records):
    """{(false_alarm, min_routes): per-record table} over :data:`LOSO_GRID`."""
    return {(alpha, k): verdict_table(None, rules=DiagnosisRules(false_alarm=alpha, min_routes=k), records=records)
            for alpha, k in LOSO_GRID}


def leave_one_source_out(records, by_cfg=None):
    """For each source: fit (false_alarm, min_routes) on it, evaluate on the others. Returns rows."""
    by_cfg = grid_runs(records) if by_cfg is None else by_cfg
    sources = sorted({r[0] for r in records})
    out = []
    default = (DiagnosisRules().false_alarm, DiagnosisRules().min_routes)
    for cal in sources:
        fits = {cfg: summary(df[df["source"] == cal]) for cfg, df in by_cfg.items()}
        # best objective; ties go to the theory default, then to the stricter setting
        best = max(fits, key=lambda c: (_fit_key(fits[c]), c == default, -c[0], c[1]))
        for ev in sources:
            if ev == cal:
                continue
            df = by_cfg[best]
            out.append({"calibrated_on": cal, "evaluated_on": ev, "false_alarm": best[0], "min_routes": best[1],
                        "calibration": summary(df[df["source"] == cal]), "evaluation": summary(df[df["source"] == ev])})
    return out


def golden(df: pd.DataFrame) -> dict:
    """Per-record verdicts as stored in the golden files (what a review should see change)."""
    keep = ["location", "kind", "rule", "route", "channel"]
    return {r["file"]: {**{k: r[k] for k in keep}, "score": round(float(r["score"]), 2),
                        "shaft_hz": round(float(r["shaft_hz"]), 3)} for r in df.to_dict(orient="records")}
