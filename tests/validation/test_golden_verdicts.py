"""Golden per-record verdicts: a change of any verdict, rule, route or channel shows in review.

Regenerate after an intended change (and say why in the commit):

    .venv/bin/python benchmarks/real_data.py --fixtures --write-golden   # tests/data/golden_fixtures.json
    .venv/bin/python benchmarks/real_data.py --write-golden              # tests/data/golden_real_data.json

Fixtures: the crops of tests/data (fast). Full records: ../shared/data (slow; skipped without it).
Data: CWRU Bearing Data Center, MFPT Society bearing data (see tests/data/README.md).
"""
import json
import os
from pathlib import Path

import pytest

from racewave.diagnostics.labelled import golden, verdict_table
from _paths import DATA, ROOT

SHARED = Path(os.environ["RACEWAVE_SHARED"]) / "data" if os.environ.get("RACEWAVE_SHARED") \
    else ROOT.parent / "shared" / "data"


def _compare(df, path):
    want = json.loads(path.read_text())["records"]
    got = golden(df)
    assert sorted(got) == sorted(want), "records differ from the golden file"
    changed = []
    for name, w in want.items():
        g = got[name]
        same = all(g[k] == w[k] for k in ("location", "kind", "rule", "route", "channel"))
        same = same and abs(g["score"] - w["score"]) <= 0.05 and abs(g["shaft_hz"] - w["shaft_hz"]) <= 0.01
        if not same:
            changed.append(f"{name}: golden {w}, now {g}")
    assert not changed, "verdicts changed (regenerate the golden file if intended):\n" + "\n".join(changed)


def test_fixture_verdicts_match_the_golden_file():
    df = verdict_table(DATA, fixtures=True)
    _compare(df, DATA / "golden_fixtures.json")


@pytest.mark.slow
@pytest.mark.skipif(not SHARED.exists(), reason="no shared real-data folder")
def test_full_record_verdicts_match_the_golden_file():
    df = verdict_table(SHARED)
    _compare(df, DATA / "golden_real_data.json")
