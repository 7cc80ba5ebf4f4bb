"""The analysis' Fourier transforms (racewave.diagnostics._fft): numpy.fft for long double-precision transforms
must give scipy.fft's numbers to the last bit (so the dispatch threshold cannot change a score), and must not keep
record-sized plans alive."""
import numpy as np
import pytest
import scipy.fft as sf

from racewave.diagnostics import _fft


@pytest.mark.parametrize("n", [_fft.LONG, 600_001, 1_536_000])
def test_long_double_transforms_equal_scipy_to_the_bit(n):
    rng = np.random.default_rng(n)
    x = rng.standard_normal(n)
    s = sf.rfft(x)
    assert np.array_equal(_fft.rfft(x), s)
    assert np.array_equal(_fft.rfft(x, n=n + 7), sf.rfft(x, n=n + 7))
    assert np.array_equal(_fft.irfft(s, n=n), sf.irfft(s, n=n))
    z = s[: n // 2] + 0.5j
    assert np.array_equal(_fft.fft(z, n=n), sf.fft(z, n=n))
    want = sf.ifft(z)
    zz = z.copy()
    got = _fft.ifft(zz, overwrite_x=True)
    assert np.array_equal(got, want) and np.shares_memory(got, zz)   # in place, as scipy may do
    m = np.stack([x, x[::-1]])
    assert np.array_equal(_fft.rfft(m, axis=-1), sf.rfft(m, axis=-1))


def test_the_dispatch_by_length_and_precision():
    assert _fft._long(np.zeros(_fft.LONG), None, -1)
    assert not _fft._long(np.zeros(_fft.LONG - 1), None, -1)
    assert _fft._long(np.zeros(10), _fft.LONG, -1)                   # zero-padded to a long transform
    assert not _fft._long(np.zeros(_fft.LONG, np.float32), None, -1)  # single precision stays on scipy
    assert not _fft._long(np.zeros((_fft.LONG, 3)), None, -1)        # the transformed axis counts
    x = np.random.default_rng(0).standard_normal(1000).astype(np.float32)
    assert np.array_equal(_fft.rfft(x), sf.rfft(x)) and _fft.rfft(x).dtype == np.complex64


def test_no_plan_of_a_long_transform_is_kept():
    """Resident memory after repeated long transforms returns to where it was (scipy would keep their plans)."""
    import ctypes
    import gc

    try:
        trim = ctypes.CDLL("libc.so.6").malloc_trim
    except OSError:
        pytest.skip("not glibc: resident memory after free is the allocator's choice")

    def resident_mb():
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * 4096 / 1e6

    n = 3_000_017           # a length no other test transforms
    x = np.random.default_rng(1).standard_normal(n)
    gc.collect(); trim(0)
    before = resident_mb()
    for _ in range(2):
        y = _fft.irfft(_fft.rfft(x), n=n)
        del y
    gc.collect(); trim(0)
    assert resident_mb() - before < 8.0      # one plan of this length would be ~24-48 MB
