"""Speed of use: what a maintenance engineer waits for, beside a machine reference measured in the same run.

Prints (wall and CPU seconds; on a shared machine the CPU figures are the ones to compare):

1. ``racewave score`` of one 10 s record at 51.2 kHz, start-up included (a fresh process), and the
   import time of that process (``python -X importtime``);
2. the fault page: ``racewave score --report`` minus ``racewave score`` of the same record;
3. the peak memory (max RSS of the process) of scoring a 60 s record at 51.2 kHz, with a shaft line (the
   stated speed is used as it is) and without one (the tacholess speed-ramp search runs);
4. a batch of N records (default 1000 records of 2 s at 12 kHz, cut from the CWRU fixtures) on 2 local
   worker processes into a fresh SQLite store: records/s wall, CPU seconds per record, and the
   records/s that 2 cores give at that CPU cost;
5. the machine: CPU model, cores, load average, and a fixed numpy kernel (float64 FFT of 2^20 points)
   timed in this run, so that figures from other machines can be scaled.

    .venv/bin/python benchmarks/fleet_speed.py            # the full batch of 1000 records
    .venv/bin/python benchmarks/fleet_speed.py --n 200    # quicker batch
    .venv/bin/python benchmarks/fleet_speed.py --json out.json
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
RACEWAVE = Path(sys.executable).with_name("racewave")


def machine_reference():
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        cpu = platform.processor() or "unknown"
    x = np.random.default_rng(0).standard_normal(1 << 20)
    np.fft.rfft(x)
    reps, t0 = 0, time.process_time()
    while time.process_time() - t0 < 1.0:
        np.fft.rfft(x)
        reps += 1
    per_fft = (time.process_time() - t0) / reps
    return {"cpu": cpu, "cores": os.cpu_count(), "load_average": os.getloadavg(), "python": platform.python_version(),
            "numpy": np.__version__, "fft_2e20_ms_cpu": 1e3 * per_fft}


def run_child(argv):
    """(wall s, CPU s, max RSS [MB], completed process) of one command in a fresh process; the CPU time
    and the peak memory are that child's own (``wait4``), not the largest of all children so far."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(argv, stdout=out, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        done = subprocess.CompletedProcess(argv, proc.returncode, out.read().decode(), err.read().decode())
    if done.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(map(str, argv))} failed: {done.stderr.strip()}")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, done


def synthetic_record(path, seconds, fs=51_200.0, rpm=1771.4, shaft_line=True):
    """A traction-motor-like record: noise, a shaft line (unless ``shaft_line`` is false) and outer-race
    impacts [g]."""
    from racewave.diagnostics.io.npz import write_npz

    rng = np.random.default_rng(1)
    n = int(seconds * fs)
    t = np.arange(n) / fs
    x = 0.05 * rng.standard_normal(n) + (0.02 * np.sin(2 * np.pi * rpm / 60 * t) if shaft_line else 0.0)
    bpfo = 7.0 * rpm / 60
    impacts = (np.floor(t * bpfo) != np.floor((t - 1 / fs) * bpfo)).astype(float)
    ring = np.exp(-np.arange(200) / 30.0) * np.sin(2 * np.pi * 3500 * np.arange(200) / fs)
    x += 0.3 * np.convolve(impacts, ring)[:n]
    write_npz(path, x, fs, channels=["de_acc"], units="g", rpm=rpm)
    return path


def import_seconds(record):
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "racewave", "score", str(record), "--bearing",
                           "hx-traction-motor-de"], capture_output=True, text=True)
    total = 0
    for line in proc.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            parts = line.split("|")
            try:
                if not parts[2].startswith("  "):  # top-level imports only (cumulative)
                    total += int(parts[1])
            except (ValueError, IndexError):
                continue
    return total / 1e6


def batch_folder(folder, n, seconds=2.0):
    from racewave.diagnostics.io import read_record
    from racewave.diagnostics.io.npz import write_npz

    sources = [read_record(p) for p in sorted(DATA.glob("cwru_*_*.npz")) if "_97_" not in p.name]
    k = int(seconds * 12000)
    for i in range(n):
        rec = sources[i % len(sources)]
        start = (i * 331) % max(1, rec.n_samples - k)
        d = folder / f"loco-{i % 50:03d}" / f"tm{i % 8 + 1}-de"
        d.mkdir(parents=True, exist_ok=True)
        write_npz(d / f"rec_{i:05d}.npz", rec.data[0, start:start + k], rec.fs_hz, channels=["DE"], units="g",
                  rpm=float(rec.metadata["rpm"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="records in the batch (default 1000)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", type=Path, help="also write the figures as JSON")
    args = ap.parse_args(argv)
    ref = machine_reference()
    out = {"machine": ref}
    with tempfile.TemporaryDirectory(prefix="racewave-bench-") as tmp:
        tmp = Path(tmp)
        rec10 = synthetic_record(tmp / "rec10.npz", 10.0)
        rec60 = synthetic_record(tmp / "rec60.npz", 60.0)
        ramp60 = synthetic_record(tmp / "ramp60.npz", 60.0, shaft_line=False)
        base = [str(RACEWAVE), "score", str(rec10), "--bearing", "hx-traction-motor-de"]
        run_child(base)  # warm the file cache
        w1, c1, m1, _ = min((run_child(base) for _ in range(3)), key=lambda r: r[1])
        imp = import_seconds(rec10)
        wr, cr, _, _ = min((run_child(base + ["--report", str(tmp / "r.html"), "--overwrite"]) for _ in range(3)),
                           key=lambda r: r[1])
        w60, c60, m60, _ = run_child([str(RACEWAVE), "score", str(rec60), "--bearing", "hx-traction-motor-de"])
        _, cr60, mr60, _ = run_child([str(RACEWAVE), "score", str(ramp60), "--bearing", "hx-traction-motor-de"])
        out["single"] = {"score_10s_wall_s": w1, "score_10s_cpu_s": c1, "imports_s": imp,
                         "fault_page_extra_wall_s": wr - w1, "fault_page_extra_cpu_s": cr - c1,
                         "score_60s_max_rss_mb": m60, "score_60s_cpu_s": c60,
                         "score_60s_ramp_max_rss_mb": mr60, "score_60s_ramp_cpu_s": cr60}
        folder = tmp / "fleet"
        batch_folder(folder, args.n)
        store = tmp / "fleet.sqlite"
        wb, cb, _, res = run_child([str(RACEWAVE), "score", str(folder), "--bearing", "skf-6205", "--store", str(store),
                                    "--workers", str(args.workers), "--json", "--no-progress"])
        summary = json.loads(res.stdout)
        n_done = summary["n_scored"] + summary["n_failed"]
        out["batch"] = {"n": args.n, "workers": args.workers, "wall_s": wb, "cpu_s": cb,
                        "records_per_s_wall": n_done / wb, "cpu_s_per_record": cb / max(n_done, 1),
                        "records_per_s_at_2_cores_from_cpu": 2.0 / (cb / max(n_done, 1)), "failed": summary["n_failed"]}
    s, b = out["single"], out["batch"]
    print(f"machine: {ref['cpu']}, {ref['cores']} cores, load average {ref['load_average'][0]:.1f}; "
          f"numpy {ref['numpy']} float64 FFT of 2^20 points: {ref['fft_2e20_ms_cpu']:.1f} ms CPU")
    print(f"{'figure':<58s}{'wall':>10s}{'CPU':>10s}   target")
    print(f"{'racewave score, one 10 s record at 51.2 kHz (start-up incl.)':<58s}{s['score_10s_wall_s']:>9.2f}s"
          f"{s['score_10s_cpu_s']:>9.2f}s   <= 1.5 s wall")
    print(f"{'  of which imports (python -X importtime)':<58s}{s['imports_s']:>9.2f}s")
    print(f"{'fault page, beyond the analysis (--report)':<58s}{s['fault_page_extra_wall_s']:>9.2f}s"
          f"{s['fault_page_extra_cpu_s']:>9.2f}s   <= 1 s")
    print(f"{'racewave score, 60 s record at 51.2 kHz: peak memory':<58s}{s['score_60s_max_rss_mb']:>8.0f}MB"
          f"{s['score_60s_cpu_s']:>9.2f}s   <= 250 MB")
    print(f"{'  the same without a shaft line (speed-ramp search)':<58s}{s['score_60s_ramp_max_rss_mb']:>8.0f}MB"
          f"{s['score_60s_ramp_cpu_s']:>9.2f}s   <= 250 MB")
    label = f"batch of {b['n']} records of 2 s at 12 kHz on {b['workers']} workers"
    print(f"{label:<58s}{b['wall_s']:>9.1f}s{b['cpu_s']:>9.1f}s")
    print(f"{'  records/s (wall) | records/s that 2 cores give at its CPU cost':<58s}{b['records_per_s_wall']:>10.2f}"
          f"{b['records_per_s_at_2_cores_from_cpu']:>10.2f}   >= 4 /s")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
