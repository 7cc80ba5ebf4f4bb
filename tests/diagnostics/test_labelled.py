"""Verdict classes and the tables of racewave.diagnostics.labelled on hand-built rows (the real-record tables
are pinned by tests/validation/test_golden_verdicts.py)."""
import pandas as pd
import pytest

from racewave.diagnostics.labelled import EXPECTED, label_files, summary, totals, verdict
from racewave.diagnostics.errors import InputError


@pytest.mark.parametrize("expected, location, want", [
    ("outer_race", "outer_race", "correct"), ("outer_race", "inner_race", "wrong"),
    ("rolling_element", "outer_race", "wrong"), ("inner_race", "none", "missed"),
    ("inner_race", "uncertain", "uncertain"), ("none", "none", "correct"),
    ("none", "inner_race", "false alarm"), ("none", "uncertain", "uncertain")])
def test_verdict_classes(expected, location, want):
    assert verdict(expected, location) == want


def test_label_spellings_map_to_locations():
    assert EXPECTED["ball"] == "rolling_element" and EXPECTED["normal"] == EXPECTED["healthy"] == "none"


def _rows():
    rows = [("inner_race", "inner_race"), ("inner_race", "none"), ("outer_race", "inner_race"),
            ("ball", "outer_race"), ("ball", "rolling_element"), ("normal", "none"), ("normal", "outer_race")]
    return pd.DataFrame([{"label": lab, "expected": EXPECTED[lab], "location": loc,
                          "verdict": verdict(EXPECTED[lab], loc)} for lab, loc in rows])


def test_summary_counts():
    s = summary(_rows())
    assert s == {"races": 3, "races_correct": 1, "wrong": 2, "false_alarms": 1, "healthy": 2, "healthy_none": 1,
                 "balls": 2, "balls_correct": 1, "ball_blamed_on_race": 1}


def test_totals_per_label():
    t = totals(_rows())
    assert t.loc["inner_race", "records"] == 2 and t.loc["inner_race", "correct_%"] == pytest.approx(50.0)
    assert t.loc["normal", "false alarm"] == 1 and t.loc["outer_race", "wrong"] == 1
    assert list(t.columns) == ["records", "correct", "wrong", "missed", "uncertain", "false alarm", "correct_%"]


def test_a_folder_without_label_file_is_refused(tmp_path):
    (tmp_path / "records.csv").write_text("file,timestamp\na.csv,2024-01-01\n")  # no fault label
    with pytest.raises(InputError, match="no records.csv label file"):
        label_files(tmp_path, None)
