"""The rig's reference solution: the whole rig (rotor, housing and detailed DE bearing as one first-order system,
:func:`simulator.core.rig.rig_rhs`) integrated by ``scipy.integrate.solve_ivp``, for checking the macro-step
scheme of :func:`simulator.models.rig.integrate_rig` (docs/model.md §5.3, §7.5 T9) on a short window.

The case is the rig's inner-race N_w = 17, 4 µm waviness with the stiffness excitation off (its lagged load is a
property of the macro-step scheme that a monolithic ODE cannot have), from the static equilibrium and the same
start as ``integrate_rig``. Used by ``tests/validation/test_rig_convergence.py`` and
``benchmarks/bearing_rig.py``.
"""
from __future__ import annotations

import time

import numpy as np

__all__ = ["reference_setup", "solve_ivp_reference"]


def reference_setup(window_s: float):
    """The reference case over ``window_s`` [s]: ``(rig, fpar, ipar, gpar, y0, scale)`` — the :class:`RigModel`,
    its packed bearing and rig arrays, the initial state of ``rig_rhs`` and the absolute-tolerance scale of each
    state (angles [rad], rates [rad/s], lagged loads [N], displacements [m], velocities [m/s])."""
    from racewave.simulator.core import rig as kr
    from racewave.simulator.models.rig import RigModel, rig_options, static_equilibrium

    base = rig_options(RigModel(), race="inner", wavenumber=17, amplitude_um=4.0, stiffness_excitation="off",
                       transient_s=0.0, duration_s=window_s)
    nz = base.bearing.n_rollers
    fpar, ipar = base.bearing.pack()
    gpar = base.pack()
    eq = static_equilibrium(base)
    q = np.zeros(kr.N_Q)
    q[kr.Q_XH] = gpar[kr.G_LOAD_X] / base.housing_stiffness_n_m  # same start as integrate_rig
    q[kr.Q_ZH] = gpar[kr.G_LOAD_Z] / base.housing_stiffness_n_m
    q[kr.Q_XR], q[kr.Q_ZR] = eq["x_m"] + q[kr.Q_XH], eq["z_m"] + q[kr.Q_ZH]
    y0 = np.concatenate([eq["bearing_state"], q, np.zeros(kr.N_Q)])
    # absolute tolerances per state group: angles, rates, (frozen) lagged loads, displacements, velocities
    scale = np.concatenate([np.full(nz, 1e-3), np.full(nz, 1e-1), np.full(nz, 1e-3), np.full(nz, 1e-1),
                            [1e-3, 1e-1], np.full(nz, 1.0), np.full(kr.N_Q, 1e-6),
                            np.array([1e-3, 1e-3, 1e-1, 1e-3, 1e-3, 1e-3])])
    return base, fpar, ipar, gpar, y0, scale


def solve_ivp_reference(window_s: float, method: str, rtol: float, n_out: int):
    """``solve_ivp`` (``method``, relative tolerance ``rtol``, absolute ``rtol`` times the state scale) on
    ``rig_rhs`` over ``window_s`` [s]; returns ``(az, ax, wall_s, cpu_s, nfev, success)``: the housing
    accelerations z and x [m/s²] at ``n_out`` equally spaced times from 0 to ``window_s``, the wall and CPU time
    of the integration [s], the number of right-hand-side calls and the solver's success flag."""
    from scipy.integrate import solve_ivp

    from racewave.simulator.core import rig as kr

    base, fpar, ipar, gpar, y0, scale = reference_setup(window_s)
    nb = 5 * base.bearing.n_rollers + 2
    dy = np.zeros_like(y0)

    def fun(t, y):
        kr.rig_rhs(t, y, fpar, ipar, gpar, dy)
        return dy.copy()

    fun(0.0, y0)
    c0, w0 = time.process_time(), time.perf_counter()
    sol = solve_ivp(fun, (0.0, window_s), y0, method=method, rtol=rtol, atol=rtol * scale, dense_output=True)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    ts = np.linspace(0.0, window_s, n_out)
    ys = sol.sol(ts)
    az = np.empty(n_out)
    ax = np.empty(n_out)
    for k, tk in enumerate(ts):
        kr.rig_rhs(tk, ys[:, k], fpar, ipar, gpar, dy)
        az[k] = dy[nb + kr.N_Q + kr.Q_ZH]
        ax[k] = dy[nb + kr.N_Q + kr.Q_XH]
    return az, ax, wall, cpu, int(sol.nfev), bool(sol.success)
