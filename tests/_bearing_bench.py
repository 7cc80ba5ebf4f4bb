"""The blocked-force bearing bench of the bearing tests (tests/simulator/test_bearing_physics.py and
test_bearing_numerics.py): outer ring fixed, inner ring displaced and spinning at a prescribed speed,
and the line amplitudes read from its force."""
import math

import numpy as np

from racewave.simulator.core import bearing as cb

#: shaft frequency of the bench [Hz] and its angular speed [rad/s]
FS = 29.524
OMEGA = 2 * math.pi * FS


def bench(model, z0=12e-6, duration=0.3, dt=1e-4, n_sub=4, skip=0.05, scheme="rk4"):
    """Blocked-force bench: outer ring fixed, inner ring displaced by z0 (down) and spinning at FS.

    ``scheme`` "rk4" (classical RK4 sub-steps, the reference) or "semi" (linearly implicit ROS2 sub-steps)."""
    f, i = model.pack()
    nz = model.n_rollers
    kin0 = np.zeros(cb.N_KIN)
    kin0[cb.K_Z] = z0
    kin0[cb.K_THETADOT] = OMEGA
    state = np.zeros(model.state_size)
    cb.initialize_bearing_state(kin0, f, i, state)
    n = int(round(duration / dt))
    out = np.zeros(cb.N_OUT)
    n_in = np.zeros(nz)
    force = np.zeros((n, 2))
    cage = np.zeros(n)
    k0, k1 = kin0.copy(), kin0.copy()
    work = np.empty(cb.work_size(nz))
    step = cb.advance_bearing_work if scheme == "rk4" else cb.advance_bearing_semi
    for s in range(n):
        k0[cb.K_THETA] = OMEGA * s * dt
        k1[cb.K_THETA] = OMEGA * (s + 1) * dt
        assert step(state, k0, k1, dt, n_sub, f, i, work) == cb.STATUS_OK
        cb.bearing_resultants(state, k1, f, i, out, n_in)
        force[s] = out[cb.R_FX_HOUSING], out[cb.R_FZ_HOUSING]
        cage[s] = state[4 * nz + 1]
    m0 = int(round(skip / dt))
    t = (np.arange(n) + 1) * dt
    return t[m0:], force[m0:], cage[m0:]


def line_amplitude(t, x, f0):
    """Single-sided amplitude of ``x`` at ``f0`` [Hz] (Hann-windowed DFT at that one frequency, times ``t`` [s])."""
    x = x - x.mean()
    w = np.hanning(len(x))
    return 2 * abs(np.sum(x * w * np.exp(-2j * np.pi * f0 * t))) / w.sum()


def dominant_line(t, force, fmin=150.0, fmax=1500.0):
    """``(frequency [Hz], bin width [Hz])`` of the strongest line of the bench force (both axes) in ``[fmin, fmax]``."""
    dt = t[1] - t[0]
    w = np.hanning(len(t))
    spec = sum(np.abs(np.fft.rfft((force[:, k] - force[:, k].mean()) * w)) ** 2 for k in range(2))
    fr = np.fft.rfftfreq(len(t), dt)
    band = (fr > fmin) & (fr < fmax)
    return fr[np.argmax(np.where(band, spec, 0.0))], fr[1] - fr[0]
