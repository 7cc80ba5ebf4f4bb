"""Full real recordings (../shared/data, CWRU + MFPT) through racewave.diagnostics.labelled (the tables
benchmarks/real_data.py prints) — slow tier.

Skipped where the shared data folder is absent. Asserts the properties the issue asks for, not the
exact figures (those are in the golden file, tests/validation/test_golden_verdicts.py): no wrong location on any
fault, no race blamed for a ball fault, no false alarm on the healthy record (``none``, not
``uncertain``), every MFPT record right, and at least 24 of the 28 inner/outer-race records right. The
four others show no corroborated ladder of their bearing's frequencies in any route or channel:
CWRU 197/198 (0.014 in outer race) and the 0.028 in inner-race 3001/3002 (Smith & Randall 2015: not
diagnosable by envelope analysis).
"""
import os
from pathlib import Path

import pytest

from racewave.diagnostics.labelled import verdict_table
from _paths import ROOT

SHARED = Path(os.environ["RACEWAVE_SHARED"]) / "data" if os.environ.get("RACEWAVE_SHARED") \
    else ROOT.parent / "shared" / "data"

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not SHARED.exists(), reason="no shared real-data folder")]


def test_full_records():
    df = verdict_table(SHARED)
    assert len(df) == 37
    assert (df["verdict"] == "wrong").sum() == 0
    assert (df["verdict"] == "false alarm").sum() == 0
    races = df[df["label"].isin(["inner_race", "outer_race"])]
    assert (races["verdict"] == "correct").sum() >= 24
    assert (df[df["source"] == "mfpt"]["verdict"] == "correct").all()
    balls = df[df["label"] == "ball"]
    assert not balls["location"].isin(["inner_race", "outer_race"]).any()
    assert df.set_index("file").loc["97.mat", "location"] == "none"
