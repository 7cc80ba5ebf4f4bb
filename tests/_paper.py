"""The locomotive runs of the paper-trend validations (tests/validation/test_paper_trends.py and
test_paper_emulation.py): their settings and the line frequencies and band-power share they read."""
import numpy as np
from scipy.signal import welch

#: one case: 1.0 s simulated, the first 0.25 s discarded (test_paper_trends.py says why)
RUN = dict(duration_s=1.0, transient_s=0.25, seed=0, track_class="fra-5", torque=5000.0, speed_kmh=80.0)
#: rollers of the traction-motor DE bearing [-] (docs/model.md §3.1)
Z = 17


def freqs(r):
    """Shaft, cage, WPF, RPFO and GMF frequencies [Hz] of a locomotive run (docs/model.md §7.2)."""
    fs_ = r.conditions["shaft_hz"]
    fc = fs_ * 53.5e-3 / (53.5e-3 + 72.5e-3)
    return fs_, fc, Z * (fs_ - fc), Z * fc, 23 * fs_  # shaft, cage, WPF, RPFO, GMF


def band_power(x, fs, lines, lo=2000.0, hi=3600.0, tol=3.0):
    """Share [-] of the power of ``x`` in ``[lo, hi]`` [Hz] that lies within ``tol`` [Hz] of ``lines`` [Hz]
    (one-segment Welch periodogram, Hann window)."""
    f, p = welch(x - np.mean(x), fs=fs, nperseg=x.size, window="hann")
    band = (f > lo) & (f < hi)
    tot = p[band].sum()
    return sum(p[band & (np.abs(f - l) < tol)].sum() for l in lines) / tot
