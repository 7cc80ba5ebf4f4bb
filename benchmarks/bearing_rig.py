"""Speed and accuracy of the bearing rig, measured side by side in one run.

Prints
1. cold start: first ``simulate("rig")`` in a fresh interpreter with an empty numba cache (compile time);
2. real-time factor of the rig with the cached kernels (simulated seconds per wall second, one core; also per
   CPU second, which is less sensitive to a shared machine), for a healthy and two wavy cases, each with the
   default semi-implicit bearing sub-steps and with the RK4 reference sub-steps (same invocation, same load);
3. convergence check: halving the macro step (and hence the RK4 sub-step) changes the housing-acceleration
   RMS by less than 2 % (docs/model.md §5.3, §7.5 T9);
4. the same right-hand side (``simulator.core.rig.rig_rhs``: rig rotor + housing + detailed bearing as one
   first-order system) integrated by ``scipy.integrate.solve_ivp`` to the same accuracy as our scheme, and
   the speed ratio. Both are compared against a tight ``solve_ivp`` DOP853 reference on a short window; the
   stiffness excitation is off there, because its lagged load is a property of the macro-step scheme that a
   monolithic ODE cannot have.

Usage: ``python benchmarks/bearing_rig.py [--quick] [--json OUT.json]``. The machine is usually shared:
wall-clock figures carry that noise; CPU-time figures are given next to them.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

COLD = r"""
import time
t0 = time.perf_counter()
from racewave.simulator.run import simulate
simulate("rig", duration_s=0.01, transient_s=0.0, race="inner", wavenumber=17, amplitude_um=4.0)
print(time.perf_counter() - t0)
"""


def rms(x):
    x = np.asarray(x)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def cold_start() -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", COLD], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def realtime(duration_s: float, **opts) -> dict:
    from racewave.simulator.run import simulate

    simulate("rig", duration_s=0.01, transient_s=0.0, **opts)  # load the cache
    c0, w0 = time.process_time(), time.perf_counter()
    r = simulate("rig", duration_s=duration_s, roller_loads="none", **opts)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    simulated = duration_s + r.config["transient_s"]
    return {"simulated_s": simulated, "wall_s": wall, "cpu_s": cpu, "kernel_cpu_s": r.scalars["loop_cpu_s"],
            "realtime_wall": simulated / wall, "realtime_cpu": simulated / cpu,
            "realtime_kernel": r.scalars["loop_realtime_factor_cpu"], "substeps_mean": r.scalars["substeps_mean"],
            "macro_step_s": r.scalars["macro_step_s"]}


def convergence(duration_s: float, **opts) -> dict:
    from racewave.simulator.run import simulate

    out = {}
    for dt in (2.5e-5, 1.25e-5):
        r = simulate("rig", duration_s=duration_s, macro_step_s=dt, roller_loads="none", **opts)
        out[dt] = (rms(r.signals["housing_acc_x"]), rms(r.signals["housing_acc_z"]))
    (x1, z1), (x2, z2) = out[2.5e-5], out[1.25e-5]
    return {"rms_x": x1, "rms_z": z1, "change_x_pct": 100 * abs(x2 / x1 - 1), "change_z_pct": 100 * abs(z2 / z1 - 1)}


PURE = r"""
import json
from racewave.simulator.models.rig.reference import solve_ivp_reference
az, ax, wall, cpu, nfev, ok = solve_ivp_reference({window}, "RK45", {rtol}, 3)
print(json.dumps({{"wall_s": wall, "cpu_s": cpu, "nfev": nfev}}))
"""


def versus_solve_ivp(window_s: float, pure_window_s: float) -> dict:
    """Our scheme and solve_ivp on the same RHS to the same accuracy; cost per simulated second and ratio."""
    from racewave.simulator.core import rig as kr
    from racewave.simulator.models.rig import integrate_rig
    from racewave.simulator.models.rig.reference import reference_setup, solve_ivp_reference

    base = reference_setup(window_s)[0]
    dt0 = base.macro_step_s
    n_out = int(round(window_s / dt0)) + 1
    ts = np.linspace(0.0, window_s, n_out)
    keep = ts > 0.1 * window_s  # skip the start-up
    az_ref, ax_ref, ref_wall, _c, ref_nfev, _ok = solve_ivp_reference(window_s, "DOP853", 1e-9, n_out)

    def err(az, ax):
        return max(abs(rms(az[keep]) / rms(az_ref[keep]) - 1), abs(rms(ax[keep]) / rms(ax_ref[keep]) - 1))

    integrate_rig(base, n_steps=4)
    c0, w0 = time.process_time(), time.perf_counter()
    rec, info = integrate_rig(base, n_steps=n_out - 1)
    ours_wall, ours_cpu = time.perf_counter() - w0, time.process_time() - c0
    e_ours = err(rec[:, kr.C_AZH], rec[:, kr.C_AXH])
    rows = []
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        az, ax, wall, cpu, nfev, ok = solve_ivp_reference(window_s, "RK45", rtol, n_out)
        rows.append({"rtol": rtol, "wall_s": wall, "cpu_s": cpu, "nfev": nfev, "error": err(az, ax), "success": ok})
        if rows[-1]["error"] <= e_ours:
            break
    match = next((r for r in rows if r["error"] <= e_ours), rows[-1])
    out = {"window_s": window_s, "reference": f"solve_ivp DOP853 rtol 1e-9 ({ref_nfev} RHS calls)",
           "ours_error": e_ours, "ours_wall_s": ours_wall, "ours_cpu_s": ours_cpu, "solve_ivp": rows,
           "matched": match, "ratio_wall": match["wall_s"] / ours_wall, "ratio_cpu": match["cpu_s"] / ours_cpu}
    # the same RHS without numba (what a plain scipy user would run), on a shorter window, per simulated second
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    code = PURE.format(window=pure_window_s, rtol=match["rtol"])
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    pure = json.loads(res.stdout.strip().splitlines()[-1])
    out["pure_python"] = {"window_s": pure_window_s, **pure,
                          "ratio_cpu": (pure["cpu_s"] / pure_window_s) / (ours_cpu / window_s)}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    args = ap.parse_args(argv)
    dur = 0.5 if args.quick else 2.0
    out = {}

    print("bearing rig benchmark (one core; the machine may be shared — compare CPU-time figures)")
    out["cold_start_s"] = cold_start()
    print(f"  cold start (empty numba cache, first simulate): {out['cold_start_s']:.1f} s wall")

    cases = {"healthy": {}, "inner N_w=17 4um": dict(race="inner", wavenumber=17, amplitude_um=4.0),
             "outer N_w=17 4um": dict(race="outer", wavenumber=17, amplitude_um=4.0)}
    out["realtime"] = {}
    for name, opts in cases.items():
        for scheme in ("semi-implicit", "rk4"):  # default first; RK4 = the reference sub-steps, same load
            r = realtime(dur, bearing_scheme=scheme, **opts)
            out["realtime"][f"{name}, {scheme}"] = r
            print(f"  real-time factor, {name:18s} {scheme:13s}: {r['realtime_wall']:.2f}x wall "
                  f"({r['realtime_cpu']:.2f}x CPU, time loop {r['realtime_kernel']:.2f}x CPU); dt = {r['macro_step_s']:.3g} s, "
                  f"{r['substeps_mean']:.2f} sub-steps per step")

    out["convergence"] = {}
    for name, opts in cases.items():
        c = convergence(min(dur, 0.5), **opts)
        out["convergence"][name] = c
        ok = "ok" if max(c["change_x_pct"], c["change_z_pct"]) < 2.0 else "FAILS 2 %"
        print(f"  halving dt (2.5e-5 -> 1.25e-5 s), {name:18s}: housing RMS x {c['rms_x']:.4g} m/s^2 "
              f"changes {c['change_x_pct']:.2f} %, z {c['rms_z']:.4g} m/s^2 changes {c['change_z_pct']:.2f} % [{ok}]")

    v = versus_solve_ivp(0.01 if args.quick else 0.03, 0.001 if args.quick else 0.002)
    out["solve_ivp"] = v
    print(f"  same RHS (rig_rhs, stiffness excitation off), {v['window_s']} s window; error = largest relative "
          f"change of the housing-acc RMS (x, z) against {v['reference']}:")
    print(f"    ours (Zhai + semi-implicit ROS2 bearing, dt 2.5e-5 s): error {100 * v['ours_error']:.3f} %, {v['ours_wall_s']:.3f} s wall, "
          f"{v['ours_cpu_s']:.3f} s CPU")
    for r in v["solve_ivp"]:
        print(f"    solve_ivp RK45 rtol {r['rtol']:.0e}: error {100 * r['error']:.3f} %, {r['wall_s']:.3f} s wall, "
              f"{r['cpu_s']:.3f} s CPU, {r['nfev']} RHS calls")
    print(f"    -> at matching accuracy solve_ivp (numba RHS) is {v['ratio_wall']:.1f}x slower in wall time, "
          f"{v['ratio_cpu']:.1f}x in CPU time (target >= 100x)")
    p = v["pure_python"]
    print(f"    -> solve_ivp with the same RHS in plain Python (NUMBA_DISABLE_JIT=1, {p['window_s']} s window, "
          f"rtol {v['matched']['rtol']:.0e}): {p['ratio_cpu']:.0f}x slower in CPU time per simulated second")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=2, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
