"""Which envelope route diagnoses the real recordings best? The variants side by side.

    .venv/bin/python benchmarks/envelope_variants.py [FOLDER] [--variants V0,V1,V2,V3,V4] [--channels DE,FE,BA]

Every variant keeps the raw amplitude spectrum (waviness lines) and the rules of
:func:`diagnostics.diagnosis.diagnose`; only the envelope spectra handed to the rules change:

* ``V0`` — the chain of ``racewave score``: cepstral prewhitening (CPW), the SES of the whole
  prewhitened band and the SES of the band the kurtogram of the prewhitened signal picks.
* ``V1`` — CPW + SES of the whole band only (Smith & Randall 2015's benchmark method).
* ``V2`` — the classical route: kurtogram of the *raw* signal, SES of the raw signal in its band.
* ``V3`` — CPW, SES of the kurtogram band only.
* ``V4`` — "protrugram"-like band search (Barszcz & Jabłoński 2011): for every band of the
  1/3-binary tree (widths down to the minimum bandwidth), the SES of the prewhitened signal in that
  band; the band whose best fault ladder (fundamental + one more harmonic significant) carries the
  most evidence is kept. The false-alarm probability per line is divided by the number of bands
  searched (Bonferroni), so the search does not buy ladders by trying many bands.

Channels: the drive-end accelerometer (``DE``) and, where the CWRU file has them, the fan-end (``FE``)
and base (``BA``) accelerometers, each scored on its own.

Output: per-record locations and, per variant and channel, the counts the issue's target uses
(inner/outer-race records correct, wrong locations anywhere, false alarms on the healthy record,
uncertain, ball faults correct). Data: the CWRU Bearing Data Center and MFPT Society recordings under
``../shared/data`` (cite them). Speed as in ``benchmarks/real_data.py`` (records without one: the 1x
shaft line within ±5 % of the label file's median speed). No rule reads the labels.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from real_data import _default_folder  # noqa: E402

from racewave.diagnostics.diagnosis import diagnose  # noqa: E402
from racewave.diagnostics.envelope import (  # noqa: E402
    fast_kurtogram, kurtogram_levels, minimum_bandwidth, prewhiten_cepstral, squared_envelope_spectrum,
)
from racewave.diagnostics.harmonics import harmonic_table  # noqa: E402
from racewave.diagnostics.indicators import iso20816_zone, velocity_rms  # noqa: E402
from racewave.diagnostics.io import read_record  # noqa: E402
from racewave.diagnostics.kinematics import get_bearing  # noqa: E402
from racewave.diagnostics.labelled import EXPECTED, bearing_for, label_files, verdict  # noqa: E402
from racewave.diagnostics.order import estimate_shaft_speed  # noqa: E402
from racewave.diagnostics.scoring import analyse_signal, speed_from_metadata  # noqa: E402

VARIANTS = ("V0", "V1", "V2", "V3", "V4")
_LOCATION_FAMILIES = ("BPFO", "BPFI", "2xBSF")


def _ladder_evidence(table):
    """Largest ladder evidence [dB above threshold] over the location families of one SES table."""
    best = 0.0
    for _, g in table[(table["sideband"] == 0) & table["family"].isin(_LOCATION_FAMILIES)].groupby("family"):
        g = g.sort_values("harmonic")
        sig = g["significant"].to_numpy(dtype=bool)
        if sig.size and sig[0] and sig[1:].sum() >= 1:
            best = max(best, float((g["prominence_db"] - g["threshold_db"])[sig].sum()))
    return best


def _protrugram_table(x, fs, bearing, shaft_hz, top, bmin):
    """V4: harmonic table of the prewhitened SES in the band with the strongest fault ladder."""
    xw = prewhiten_cepstral(x, fs)
    levels = kurtogram_levels(np.log2(fs / 2.0 / bmin))
    n_bands = sum(nb for _, nb in levels)
    best = (-1.0, None)
    for _, nb in levels:
        width = fs / 2.0 / nb
        for j in range(nb):
            f, s = squared_envelope_spectrum(xw, fs, band=(j * width, (j + 1) * width), max_hz=min(top, width))
            t = harmonic_table({"ses_band": (f, s)}, bearing, shaft_hz, p_false=1e-3 / n_bands)
            score = _ladder_evidence(t)
            if score > best[0]:
                best = (score, t)
    return best[1]


def diagnose_variant(x, fs, bearing, shaft_hz, variant, units="g"):
    """Location from one channel ``x`` [g] with the envelope spectra of ``variant``."""
    chain = analyse_signal(x, fs, bearing, shaft_hz)
    ind, fr, kg = chain["indicators_raw"], chain["frequencies"], chain["kurtogram"]
    table = chain["table"]
    top = min(6 * max(fr.bpfi_hz, fr.bpfo_hz, fr.two_bsf_hz) + fr.shaft_hz, fs / 2.0)
    bmin = min(minimum_bandwidth([fr.bpfi_hz, fr.bpfo_hz, fr.two_bsf_hz], fr.shaft_hz), fs / 2.0)
    raw_rows = table[table["spectrum"] == "raw"]
    if variant == "V1":
        table = table[table["spectrum"] != "ses_band"]
    elif variant == "V3":
        table = table[table["spectrum"] != "ses"]
    elif variant == "V2":
        kg = fast_kurtogram(x, fs, min_bandwidth_hz=bmin)
        ses = squared_envelope_spectrum(x, fs, band=kg.band, max_hz=min(top, kg.bandwidth_hz))
        table = pd.concat([raw_rows, harmonic_table({"ses_band": ses}, bearing, fr.shaft_hz)], ignore_index=True)
    elif variant == "V4":
        table = pd.concat([raw_rows, table[table["spectrum"] == "ses"],
                           _protrugram_table(x, fs, bearing, fr.shaft_hz, top, bmin)], ignore_index=True)
    elif variant != "V0":
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    zone = iso20816_zone(float(velocity_rms(x, fs, units=units, shaft_hz=fr.shaft_hz))) if fs > 2000 else None
    d = diagnose(table, fr, kurtosis=ind["kurtosis"], signal_rms=ind["rms"], n_samples=x.size, velocity_zone=zone,
                 band_kurtosis=ind["band_kurtosis"], band_kurtosis_threshold=kg.null_threshold,
                 prewhitened_kurtosis=ind["prewhitened_kurtosis"])
    return d.location


def run(folder, variants, channels):
    rows = []
    for sub, label_file in label_files(folder, None):
        labels = pd.read_csv(label_file)
        label_col = "fault" if "fault" in labels.columns else "label"
        records = {r["file"]: read_record(sub / r["file"]) for r in labels.to_dict(orient="records")
                   if (sub / r["file"]).exists()}
        known = [hz for rec in records.values() if (hz := speed_from_metadata(rec.metadata)) is not None]
        median = float(np.median(known)) if known else None
        for r in labels.to_dict(orient="records"):
            if r["file"] not in records:
                continue
            rec = records[r["file"]]
            bearing = get_bearing(bearing_for(sub, r, None))
            label = str(r[label_col])
            row = {"file": r["file"], "label": label, "expected": EXPECTED.get(label, label)}
            for ch in channels:
                if len(rec.channels) == 1:  # MFPT, CWRU 3001-3006: the one accelerometer counts as DE
                    idx = [0] if ch == "DE" else []
                else:
                    idx = [i for i, name in enumerate(rec.channels)
                           if ch in str(name).upper().replace(".", "_").split("_")]
                if not idx:
                    continue
                x = np.asarray(rec.data[idx[0]], dtype=float)
                shaft = speed_from_metadata(rec.metadata)
                if shaft is None:
                    shaft = estimate_shaft_speed(rec.data[0], rec.fs_hz, (0.95 * median, 1.05 * median), n_harmonics=3)
                for v in variants:
                    row[f"{v}_{ch}"] = diagnose_variant(x, rec.fs_hz, bearing, shaft, v, units=rec.units)
            rows.append(row)
    return pd.DataFrame(rows)


def summary(df):
    out = []
    races = df["expected"].isin(["inner_race", "outer_race"])
    for col in df.columns[3:]:
        have = df[col].notna()
        verdicts = pd.Series([verdict(e, l) for e, l in zip(df["expected"], df[col].fillna("none"))], index=df.index)
        out.append({
            "variant_channel": col, "records": int(have.sum()),
            "races_correct": f"{int(((verdicts == 'correct') & races & have).sum())}/{int((races & have).sum())}",
            "wrong": int(((verdicts == "wrong") & have).sum()),
            "false_alarm": int(((verdicts == "false alarm") & have).sum()),
            "uncertain": int(((verdicts == "uncertain") & have).sum()),
            "ball_correct": int(((df["expected"] == "rolling_element") & (df[col] == "rolling_element")).sum()),
        })
    return pd.DataFrame(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=None)
    ap.add_argument("--variants", default="V0,V1,V2,V3", help=f"comma-separated subset of {','.join(VARIANTS)} "
                    "(V4 searches every band: about 1 s per record)")
    ap.add_argument("--channels", default="DE", help="comma-separated accelerometers: DE, FE, BA")
    args = ap.parse_args(argv)
    folder = args.folder or _default_folder()
    if not folder.exists():
        print(f"envelope_variants: no data folder {folder}", file=sys.stderr)
        return 2
    variants = [v.strip() for v in args.variants.split(",") if v.strip()]
    bad = [v for v in variants if v not in VARIANTS]
    if bad:
        print(f"envelope_variants: unknown variants {bad}; allowed {list(VARIANTS)}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    df = run(folder, variants, [c.strip().upper() for c in args.channels.split(",")])
    pd.set_option("display.width", 250)
    print(f"Envelope variants on {len(df)} real recordings under {folder} (CWRU; MFPT)\n")
    print(df.drop(columns=["expected"]).to_string(index=False))
    print()
    print(summary(df).to_string(index=False))
    print(f"\nwall time {time.perf_counter() - t0:.0f} s (shared, loaded machine)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
