"""One error style for the whole distribution (DESIGN.md convention 4).

* Bad values raise :class:`InputError` (a ``ValueError``) whose message names the parameter, the
  allowed range and the value given, e.g. ``"amplitude_um must be in [0, 50], got -3"``.
* The CLI turns any :class:`RacewaveError`, ``ValueError`` or ``OSError`` into one line on stderr and
  exit code 2.
"""


class RacewaveError(Exception):
    """Base class of every error racewave raises on purpose."""


class InputError(RacewaveError, ValueError):
    """A user-supplied value, file or parameter is unusable."""


class SchemaError(InputError):
    """An HDF5 file is not a racewave file or has an unsupported schema version."""


def check_range(name, value, low=None, high=None, *, low_open=False, high_open=False, unit=""):
    """Validate ``low <= value <= high`` (bounds may be open or ``None``) and return ``float(value)``.

    Raises :class:`InputError` with the message ``"<name> must be in [low, high] <unit>, got <value>"``.
    NaN always fails.
    """
    v = float(value)
    ok = v == v  # not NaN
    if ok and low is not None:
        ok = v > low if low_open else v >= low
    if ok and high is not None:
        ok = v < high if high_open else v <= high
    if not ok:
        lo = "-inf" if low is None else f"{low:g}"
        hi = "inf" if high is None else f"{high:g}"
        lb = "(" if (low_open or low is None) else "["
        rb = ")" if (high_open or high is None) else "]"
        u = f" {unit}" if unit else ""
        raise InputError(f"{name} must be in {lb}{lo}, {hi}{rb}{u}, got {value!r}")
    return v


class MissingDependency(InputError):
    """An optional dependency of racewave is not installed; the message names the extra that provides it."""


#: importable module -> (distribution to install, racewave extra that installs it)
OPTIONAL = {
    "numba": ("numba", "sim"),
    "dask": ("dask[distributed]", "dask"),
    "distributed": ("dask[distributed]", "dask"),
    "sklearn": ("scikit-learn", "ml"),
    "skops": ("skops", "ml"),
    "nptdms": ("npTDMS", "formats"),
    "pyuff": ("pyuff", "formats"),
    "psycopg": ("psycopg[binary]", "postgresql"),
}


def require(module: str, purpose: str):
    """Import the optional dependency ``module`` (a key of :data:`OPTIONAL`) and return it.

    Raises :class:`MissingDependency` naming the purpose and the install command of the extra, e.g.
    ``"reading TDMS files needs npTDMS, which is not installed: pip install 'racewave[formats]'"``.
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise missing_dependency(module, purpose) from None


def missing_dependency(module: str, purpose: str) -> MissingDependency:
    """The :class:`MissingDependency` for ``module`` (a key of :data:`OPTIONAL`, or a submodule of one):
    ``"<purpose> needs <distribution>, which is not installed: pip install 'racewave[<extra>]'"``."""
    dist, extra = OPTIONAL[module.split(".")[0]]
    return MissingDependency(f"{purpose} needs {dist}, which is not installed: pip install 'racewave[{extra}]'")
