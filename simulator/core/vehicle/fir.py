"""The output anti-aliasing filter (docs/model.md §5.5): causal FIR filtering and decimation of the per-step
channel samples, block by block.
"""
from __future__ import annotations

import numpy as np

from racewave.simulator.core.jit import njit


@njit
def fir_decimate(block, hist, taps, q, out):
    """Causal FIR filter and decimation by ``q`` of a block of channel samples (docs/model.md §5.5).

    ``block`` (n × n_ch: one row per macro step, n a multiple of q, the block starting at a stream index
    that is a multiple of q), ``hist`` (L−1 × n_ch) the last L−1 rows before the block (zeros at the start;
    updated in place), ``taps`` (L), ``out`` (n/q × n_ch) receives ``y[k] = Σ_j taps[j] x[k − j]`` at the
    block's stream indices 0, q, 2q, … — the numbers of ``scipy.signal.lfilter(taps, 1, x)[::q]`` at 1/q
    of the cost (rows contiguous over channels, so the inner loop vectorises).
    """
    n, n_ch = block.shape
    nt = taps.size
    m = nt - 1
    xx = np.empty((m + n, n_ch))
    xx[:m] = hist
    xx[m:] = block
    for i in range(n // q):
        s = m + i * q
        for c in range(n_ch):
            out[i, c] = 0.0
        for j in range(nt):
            w = taps[j]
            row = s - j
            for c in range(n_ch):
                out[i, c] += w * xx[row, c]
    hist[:] = xx[n:]
