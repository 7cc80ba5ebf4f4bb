"""The rig's time loop (Zhai's method for the outer DOFs and the bearing sub-steps in the kernel
:func:`simulator.core.rig.run_rig`, docs/model.md §5.1, §5.3) from the static equilibrium, the anti-aliased
outputs of :func:`simulate_rig` and the condition variables of a run.
"""
from __future__ import annotations

import math
import time

import numpy as np

from racewave.diagnostics.kinematics import bearing_frequencies
from racewave.simulator.models.rig.channels import _select, channel_table
from racewave.simulator.models.rig.config import RigModel, _resolve, rig_options
from racewave.simulator.models.rig.static import static_equilibrium


def integrate_rig(rig: RigModel, n_steps: int | None = None, timer=None):
    """Run the rig kernel from the static equilibrium; returns ``(rec, info)`` at the macro rate.

    ``rec`` is the raw channel record (rows = macro steps incl. t = 0; columns ``C_*`` then roller loads).
    Raises :class:`simulator.errors.SimulationDiverged` naming the time and the state. ``timer`` (a
    :class:`simulator.timing.RunTimer`) gets the end of the set-up and of the loop marked.
    """
    from racewave.simulator.core import bearing as cb
    from racewave.simulator.core import rig as kr
    from racewave.simulator.run import raise_diverged

    fpar, ipar = rig.bearing.pack()
    gpar = rig.pack()
    nz = rig.bearing.n_rollers
    eq = static_equilibrium(rig)
    bstate = eq["bearing_state"]
    q = np.zeros(kr.N_Q)
    v = np.zeros(kr.N_Q)
    q[kr.Q_XR] = eq["x_m"]
    q[kr.Q_ZR] = eq["z_m"]
    if rig.housing == "springs":
        # housing statically deflected by the load it carries
        q[kr.Q_XH] = gpar[kr.G_LOAD_X] / rig.housing_stiffness_n_m
        q[kr.Q_ZH] = gpar[kr.G_LOAD_Z] / rig.housing_stiffness_n_m
        q[kr.Q_XR] += q[kr.Q_XH]
        q[kr.Q_ZR] += q[kr.Q_ZH]
    if n_steps is None:
        pad = 64 * rig.decimation  # filter edge, cropped after resampling
        n_steps = int(round((rig.transient_s + rig.duration_s) / rig.macro_step_s)) + pad
    rec = np.zeros((n_steps + 1, kr.N_CH_FIXED + nz))
    fail = np.zeros(2)
    if timer is not None:
        timer.mark("setup")
    t0 = time.perf_counter()
    done = kr.run_rig(bstate, q, v, n_steps, int(rig.min_substeps), fpar, ipar, gpar, rec, fail)
    wall = time.perf_counter() - t0
    if timer is not None:
        timer.mark("loop")
    if done < n_steps:
        reason = "non-finite bearing state" if int(fail[0]) == cb.STATUS_NONFINITE else \
            "relative ring displacement beyond the bound"
        names = ["x_r", "z_r", "theta_dev", "x_h", "z_h", "beta_h"]
        state = {n_: float(val) for n_, val in zip(names, q)}
        state["cage_speed_rad_s"] = float(bstate[4 * nz + 1])
        state["max_roller_load_n"] = float(np.max(bstate[4 * nz + 2:]))
        raise_diverged(float(fail[1]), state, reason=reason)
    info = {"wall_s": wall, "n_steps": n_steps, "static": eq, "bearing_state": bstate, "q": q, "v": v}
    return rec, info


def simulate_rig(config: RigModel | dict | None = None, *, channels=None, **overrides):
    """Simulate the bearing rig; returns a :class:`simulator.result.RunResult` (package docstring).

    ``config`` is a :class:`RigModel`, a dict of its fields (``RigModel.from_dict``) or ``None`` (defaults);
    ``overrides`` are :func:`rig_options` keywords (``race``, ``wavenumber``, ``amplitude_um``, ``shaft_hz``,
    ``load_kn``, ``duration_s``, ``seed``, or any RigModel/BearingModel field). ``channels`` (names of
    :data:`CHANNELS` and ``roller_load_NN``; default all of the run's table) are the outputs to filter and
    store; the others are not computed. Timing scalars: :mod:`simulator.timing`.
    """
    from racewave.simulator.core import rig as kr
    from racewave.simulator.models.filters import downsample_centered
    from racewave.simulator.result import RunResult
    from racewave.simulator.timing import RunTimer

    timer = RunTimer()
    rig = rig_options(_resolve(config), **overrides)
    table = channel_table(rig.bearing.n_rollers, rig.roller_loads)
    if channels is not None:
        table = _select(table, channels, rig.bearing.n_rollers)
    rec, info = integrate_rig(rig, timer=timer)
    k = rig.decimation
    i0 = int(round(rig.transient_s * rig.output_rate_hz))
    n_out = int(round(rig.duration_s * rig.output_rate_hz))
    names = list(table)
    block = np.empty((len(names), rec.shape[0]))
    for r, name in enumerate(names):
        ch = table[name]
        block[r] = rec[:, ch.index] if ch.scale == 1.0 else rec[:, ch.index] * ch.scale
    y = downsample_centered(block, k) if k > 1 else block
    signals = {name: np.ascontiguousarray(y[r, i0:i0 + n_out], dtype=np.float64) for r, name in enumerate(names)}
    freqs = bearing_frequencies(rig.bearing.geometry, rig.shaft_hz)
    keep = slice(int(round(rig.transient_s / rig.macro_step_s)), None)
    nsub = rec[1:, kr.C_NSUB]
    loop_simulated = (len(rec) - 1) * rig.macro_step_s
    scalars = {
        "mean_cage_hz": float(np.mean(rec[keep, kr.C_CAGE]) / (2 * math.pi)),
        "mean_element_spin_hz": float(np.mean(rec[keep, kr.C_SPIN1]) / (2 * math.pi)),
        "ftf_hz": freqs.ftf_hz, "bpfo_hz": freqs.bpfo_hz, "bpfi_hz": freqs.bpfi_hz, "bsf_hz": freqs.bsf_hz,
        "macro_step_s": rig.macro_step_s, "substeps_mean": float(np.mean(nsub)), "substeps_max": int(np.max(nsub)),
        "static_de_load_n": info["static"]["de_force_n"], "static_q_max_n": info["static"]["q_max_n"],
        "static_rel_disp_x_m": info["static"]["x_m"], "static_rel_disp_z_m": info["static"]["z_m"],
    }
    timer.mark("output")
    scalars.update(timer.scalars(rig.transient_s + rig.duration_s, loop_simulated))
    return RunResult(signals=signals, fs_hz=float(rig.output_rate_hz),
                     units={n: ch.unit for n, ch in table.items()},
                     long_names={n: ch.long_name for n, ch in table.items()}, conditions=run_conditions(rig),
                     config=rig.to_dict(), t0_s=float(i0 / rig.output_rate_hz), status="ok", scalars=scalars,
                     roles={n: ch.role for n, ch in table.items()})


def run_conditions(rig: RigModel) -> dict:
    """Condition variables of a run of ``rig``, with the explicit ``n_rollers`` of the DE bearing and
    ``pinion_teeth = -1`` (the rig has no gear)."""
    from racewave.simulator.models.faults import fault_conditions

    b = rig.bearing
    wavy = b.race != "none" and b.wavenumber > 0 and b.wave_amplitude_m > 0
    faults = fault_conditions(b)   # spectrum, defect, bearing (docs/faults.md §3)
    race = faults.pop("spectrum_race")
    return {
        "model": "rig", "race": b.race if wavy else race,
        "wavenumber": b.wavenumber if wavy else 0,
        "amplitude_um": b.wave_amplitude_m * 1e6 if wavy else 0.0,
        "n_rollers": b.n_rollers, "pinion_teeth": -1, "shaft_hz": rig.shaft_hz,
        "load_kn": rig.radial_load_n * 1e-3, "unbalance_um": rig.unbalance_eccentricity_m * 1e6,
        "misalignment_n": rig.misalignment_force_n, "seed": rig.seed, "duration_s": rig.duration_s, "status": "ok",
        **faults,
    }


def rig_conditions(config: RigModel | dict | None = None, **overrides) -> dict:
    """:func:`run_conditions` of the rig ``simulate_rig(config, **overrides)`` would run, without running it
    (what a dataset records for a run that then fails)."""
    return run_conditions(rig_options(_resolve(config), **overrides))
