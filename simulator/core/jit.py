"""The numba policy of the kernels: one decorator, one on/off switch, one cache-freshness check.

Every kernel of :mod:`simulator.core` is compiled with :func:`njit` (``numba.njit`` with ``cache=True``: the
machine code is kept on disk beside the source, in numba's cache directory). No fastmath anywhere: the
kernels check for NaN on every step.

**Switch.** numba runs every kernel as plain Python when ``NUMBA_DISABLE_JIT=1`` is set before it is
imported; the numba-on/off tests run the same case in a subprocess with :func:`jit_environment`
``(os.environ, enabled=False)`` and compare. :func:`jit_enabled` tells which mode this process runs in.

**Cache freshness across files.** numba keys a kernel's cache entry on the timestamp of the kernel's own
source file only, but a kernel that calls kernels of another file compiles their code (and their module
constants) into its own entry. After an edit of ``bearing/semi.py`` the cached ``vehicle.run_chunk`` would
still run the old bearing step. :data:`INLINES` lists every such cross-file use (``tests/simulator/test_jit.py`` checks the list
against the imports of ``simulator/core``); :func:`refresh_stale_caches` — called once per process by the
model builders, before any kernel runs, never at import — compares a digest of the inlined sources with the
stamp kept in the dependent module's numba cache directory and, when they differ, empties the dependent's
cache entries (numba's own ``flush``) and writes the new stamp. By hand: delete
``simulator/core/__pycache__``. This module imports only numpy and numba (the layer rule of
``simulator/core``).
"""
from __future__ import annotations

import numba
import numpy as np

__all__ = ["njit", "jit_enabled", "jit_environment", "INLINES", "refresh_stale_caches", "check_inlined_caches",
           "DISABLE_JIT_VARIABLE"]

#: environment variable numba reads at import: "1" runs every kernel as plain Python
DISABLE_JIT_VARIABLE = "NUMBA_DISABLE_JIT"

_CORE = "racewave.simulator.core."

_B = _CORE + "bearing."
_V = _CORE + "vehicle."

#: module -> the core modules it imports kernels or constants from (compiled into its own cache entries);
#: the check follows the table transitively (vehicle.step -> bearing -> bearing.semi -> bearing.contact -> ...)
INLINES = {
    _CORE + "vehicle": tuple(_V + m for m in ("layout", "laws", "bodies", "track", "de_station", "forces", "step",
                                             "fir")),
    _V + "laws": (_V + "layout",),
    _V + "bodies": (_CORE + "bearing", _V + "layout", _V + "laws"),
    _V + "track": (_V + "layout", _V + "laws"),
    _V + "de_station": (_CORE + "bearing", _V + "layout", _V + "laws"),
    _V + "forces": (_CORE + "bearing", _V + "layout", _V + "laws", _V + "bodies", _V + "track", _V + "de_station"),
    _V + "step": (_CORE + "bearing", _CORE + "zhai", _V + "layout", _V + "forces", _V + "track", _V + "de_station"),
    _CORE + "rig": (_CORE + "bearing", _CORE + "zhai"),
    _CORE + "bearing": tuple(_B + m for m in ("layout", "faults", "contact", "equations", "substep", "rk4", "semi",
                                             "lateral", "lumped")),
    _B + "faults": (_B + "layout",),
    _B + "contact": (_B + "layout", _B + "faults"),
    _B + "equations": (_B + "layout", _B + "faults", _B + "contact"),
    _B + "substep": (_B + "layout",),
    _B + "rk4": (_B + "layout", _B + "faults", _B + "contact", _B + "equations", _B + "substep"),
    _B + "semi": (_B + "layout", _B + "faults", _B + "contact", _B + "equations", _B + "substep"),
    _B + "lateral": (_B + "layout",),
    _B + "lumped": (_B + "layout",),
}

_checked = False


def njit(*args, **kwargs):
    """``numba.njit`` with ``cache=True`` unless given; use as ``@njit`` or ``@njit(inline="always")``."""
    kwargs.setdefault("cache", True)
    return numba.njit(*args, **kwargs)


def jit_enabled() -> bool:
    """True when the kernels run compiled (``NUMBA_DISABLE_JIT`` unset or 0 when numba was imported)."""
    return not numba.config.DISABLE_JIT


def jit_environment(environ, enabled: bool) -> dict:
    """A copy of ``environ`` (e.g. ``os.environ``) for a subprocess whose kernels run compiled
    (``enabled=True``) or as plain Python (``enabled=False``)."""
    env = dict(environ)
    env[DISABLE_JIT_VARIABLE] = "0" if enabled else "1"
    return env


def refresh_stale_caches() -> None:
    """:func:`check_inlined_caches` of :data:`INLINES`, once per process (later calls return at once)."""
    global _checked
    if _checked:
        return
    _checked = True
    check_inlined_caches(INLINES)


def check_inlined_caches(table: dict) -> list:
    """Empty the numba cache of every dependent module of ``table`` whose inlined sources changed.

    ``table`` maps an importable module name to the names of the modules it imports kernels or constants
    from; the inlined sources of a module are all those it reaches through the table. For each module with
    cached kernels the digest of its inlined sources is compared with the stamp file
    ``<module>.inlines.stamp`` in its numba cache directory; on a mismatch every cached kernel of the module
    is flushed first and the stamp written after, so a concurrent process never pairs a new stamp with old
    machine code (at worst both recompile). Returns the names of the flushed modules. Without caching (JIT disabled, no
    writable cache directory) it does nothing.
    """
    flushed = []
    for name in table:
        module = __import__(name, fromlist=["_"])
        caches = [d._cache for d in _dispatchers(module)]
        caches = [c for c in caches if getattr(c, "cache_path", None)]
        if not caches:
            continue
        reached = _reached(table, name)
        if not reached:
            continue
        stamp = caches[0].cache_path + "/" + name.rsplit(".", 1)[-1] + ".inlines.stamp"
        try:
            digest = _sources_digest([__import__(d, fromlist=["_"]).__file__ for d in reached])
            try:
                with open(stamp, encoding="utf-8") as fh:
                    if fh.read() == digest:
                        continue
            except FileNotFoundError:
                pass
            for c in caches:
                c.flush()
            with open(stamp, "w", encoding="utf-8") as fh:
                fh.write(digest)
        except OSError:  # read-only cache directory: numba falls back to its own behaviour
            continue
        flushed.append(name)
    return flushed


def _reached(table: dict, name: str) -> list:
    """The modules ``name`` reaches through ``table`` (not itself), sorted."""
    seen, todo = set(), list(table.get(name, ()))
    while todo:
        m = todo.pop()
        if m not in seen and m != name:
            seen.add(m)
            todo.extend(table.get(m, ()))
    return sorted(seen)


def _dispatchers(module) -> list:
    """The numba dispatchers defined in ``module`` (not the ones it imported)."""
    out = []
    for obj in vars(module).values():
        py = getattr(obj, "py_func", None)
        if py is not None and hasattr(obj, "_cache") and py.__module__ == module.__name__:
            out.append(obj)
    return out


def _sources_digest(paths) -> str:
    """One line per file: byte length and a 64-bit weighted sum of its bytes, the weights being the
    splitmix64 sequence of the byte index made odd (any one-byte change alters the sum; a change detector
    for cache invalidation, not a cryptographic hash)."""
    lines = []
    for path in paths:
        with open(path, "rb") as fh:
            data = fh.read()
        b = np.frombuffer(data, dtype=np.uint8).astype(np.uint64)
        z = (np.arange(1, b.size + 1, dtype=np.uint64) * np.uint64(0x9E3779B97F4A7C15))
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        w = (z ^ (z >> np.uint64(31))) | np.uint64(1)
        lines.append(f"{path.replace(chr(92), '/').rsplit('/', 1)[-1]} {len(data)} "
                     f"{int(np.sum(b * w, dtype=np.uint64)):016x}\n")
    return "".join(lines)
