"""Plot data computed once, drawn later as inline SVG (DESIGN.md convention 9).

Every plot is a small dataclass holding exactly the numbers it shows (already reduced for display:
a 60 s record at 50 kHz becomes a few thousand points), with

* ``plot(fig)`` drawing it on an explicit :class:`matplotlib.figure.Figure` (never pyplot's global
  state),
* ``to_dict()`` giving the same numbers for the JSON twin of a report,
* :func:`render_svg` (in :mod:`._svg`, re-exported here) turning it into an SVG fragment that can be
  pasted into an HTML page.

Display reduction keeps what a reader must see: a waveform becomes its minimum/maximum per pixel
column (so impulses survive), a spectrum becomes the maximum per frequency bin at the frequency where
that maximum sits (so lines keep their height and position).

Importing this module does not import matplotlib; drawing does, and it changes no global state:
the only rcParams touched (SVG font handling and the id hash salt) are set inside
``matplotlib.rc_context`` for the duration of one ``savefig`` and restored afterwards.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from racewave.diagnostics.errors import InputError

from ._svg import render_svg  # noqa: F401  (drawing any plot of this module into an SVG fragment)

__all__ = [
    "Marker",
    "WaveformPlot",
    "SpectrumPlot",
    "HarmonicChart",
    "KurtogramPlot",
    "Series",
    "Level",
    "LinePlot",
    "reduce_minmax",
    "reduce_peaks",
    "render_svg",
    "FAMILY_COLOURS",
]

#: Colour of each family of characteristic-frequency markers (colour-blind-safe Okabe–Ito palette).
FAMILY_COLOURS = {
    "shaft": "#555555",
    "FTF": "#009E73",
    "BPFO": "#0072B2",
    "RPFO": "#0072B2",
    "BPFI": "#D55E00",
    "WPF": "#D55E00",
    "BSF": "#CC79A7",
    "2xBSF": "#CC79A7",
    "GMF": "#7f7f7f",
    "waviness": "#E69F00",
    "sideband": "#999999",
}
_INK = "#1f2933"
_GRID = "#d9dee3"
_LINE = "#1f5f99"
#: ``axes.titley`` fixed at the top (no plot has decorations above its axes): matplotlib otherwise places
#: every title by measuring all tick labels, a sixth of a page's drawing time


# --------------------------------------------------------------------------------------------------
# display reduction
# --------------------------------------------------------------------------------------------------
def reduce_minmax(x, fs_hz, n_columns=1000):
    """Reduce a long waveform to its minimum and maximum per display column.

    Parameters
    ----------
    x : array_like, 1-D
        Samples (any unit).
    fs_hz : float
        Sampling rate [Hz].
    n_columns : int
        Number of display columns; records shorter than ``2·n_columns`` samples are returned as is.

    Returns
    -------
    time_s, lower, upper : numpy.ndarray
        Column start times [s] and the minimum / maximum of the samples in each column.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise InputError(f"waveform must be a non-empty 1-D array, got shape {x.shape}")
    if not fs_hz > 0:
        raise InputError(f"fs_hz must be > 0 Hz, got {fs_hz!r}")
    n = x.size
    if n <= 2 * n_columns:
        t = np.arange(n) / fs_hz
        return t, x.copy(), x.copy()
    edges = np.linspace(0, n, n_columns + 1).astype(np.int64)
    starts = edges[:-1]
    finite = np.where(np.isfinite(x), x, np.nan)
    lower = np.fmin.reduceat(finite, starts)
    upper = np.fmax.reduceat(finite, starts)
    return starts / fs_hz, lower, upper


def reduce_peaks(frequency_hz, amplitude, f_max_hz=None, n_bins=1500, f_min_hz=0.0):
    """Peak-preserving reduction of a spectrum for display.

    Each of ``n_bins`` equal frequency bins in ``[f_min_hz, f_max_hz]`` is replaced by its largest
    value, placed at the frequency where that value occurs, so spectral lines keep their height and
    position (a plain decimation would lose them).

    Returns
    -------
    frequency_hz, amplitude : numpy.ndarray
    """
    f = np.asarray(frequency_hz, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    if f.shape != a.shape or f.ndim != 1:
        raise InputError(f"frequency and amplitude must be 1-D of equal length, got {f.shape} and {a.shape}")
    hi = f[-1] if f_max_hz is None else float(f_max_hz)
    keep = (f >= f_min_hz) & (f <= hi)
    f, a = f[keep], a[keep]
    if f.size <= 2 * n_bins:
        return f.copy(), a.copy()
    idx = np.minimum(((f - f_min_hz) / (hi - f_min_hz) * n_bins).astype(np.int64), n_bins - 1)
    starts = np.flatnonzero(np.r_[True, idx[1:] != idx[:-1]])
    seg_max = np.maximum.reduceat(np.where(np.isfinite(a), a, -np.inf), starts)
    # position of each bin's maximum: the first index in the bin where the value equals the maximum
    seg_id = np.repeat(np.arange(starts.size), np.diff(np.r_[starts, f.size]))
    cand = np.flatnonzero(a == seg_max[seg_id])
    _, pick = np.unique(seg_id[cand], return_index=True)
    pos = cand[pick]
    return f[pos], a[pos]


def _finite_list(a, digits=6):
    """Array → list of floats rounded to ``digits`` significant digits, None for non-finite values."""
    out = []
    for v in np.asarray(a, dtype=float).ravel():
        if not math.isfinite(v):
            out.append(None)
        elif v == 0.0:
            out.append(0.0)
        else:
            out.append(float(f"{v:.{digits}g}"))
    return out


# --------------------------------------------------------------------------------------------------
# plot data
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Marker:
    """A labelled vertical marker in a spectrum.

    frequency_hz : float  position [Hz]
    label : str           short text, e.g. ``"2×BPFO"``
    family : str          key of :data:`FAMILY_COLOURS` (colour), e.g. ``"BPFO"``, ``"sideband"``
    labelled : bool       draw the text (markers without text are thin ticks, e.g. sidebands)
    """

    frequency_hz: float
    label: str
    family: str = "shaft"
    labelled: bool = True

    def to_dict(self):
        return {"frequency_hz": float(self.frequency_hz), "label": self.label, "family": self.family}


def _pretty(text):
    """Display form of unit strings in axis labels: ``m/s^2`` → ``m/s²``."""
    return str(text).replace("^2", "²").replace("^3", "³")


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _log_tick_label(value, _pos=None) -> str:
    """Label of a major tick of a logarithmic axis in plain text: ``10⁻³`` at a decade, ``2×10⁻³`` between
    decades; the numbers matplotlib's default labels show, without its mathtext parser (which each
    process would build for the first such label)."""
    if not (value > 0 and math.isfinite(value)):
        return ""
    exponent = math.floor(math.log10(value) + 1e-9)
    mantissa = value / 10.0 ** exponent
    power = "10" + str(exponent).translate(_SUPERSCRIPT)
    return power if abs(mantissa - 1.0) < 1e-9 else f"{mantissa:.3g}×{power}"


def _style_axes(ax):
    ax.set_facecolor("white")
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_color("#9aa5b1")
    ax.tick_params(colors=_INK, labelsize=8, length=3)
    ax.grid(True, color=_GRID, linewidth=0.6)
    ax.set_axisbelow(True)


@dataclass
class WaveformPlot:
    """Acceleration waveform reduced to a min/max band per display column."""

    time_s: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    units: str
    title: str = "Waveform"
    rms: float | None = None
    quantity: str = "acceleration"

    @classmethod
    def from_signal(cls, x, fs_hz, units, *, title="Waveform", n_columns=1000, quantity="acceleration",
                    show_rms=True):
        x = np.asarray(x, dtype=float)
        t, lo, hi = reduce_minmax(x, fs_hz, n_columns)
        finite = x[np.isfinite(x)]
        rms = float(np.sqrt(np.mean((finite - finite.mean()) ** 2))) if (finite.size and show_rms) else None
        return cls(t, lo, hi, units, title, rms, quantity)

    def plot(self, fig):
        ax = fig.add_subplot()
        _style_axes(ax)
        if np.array_equal(self.lower, self.upper):
            ax.plot(self.time_s, self.lower, color=_LINE, linewidth=0.6)
        else:
            ax.fill_between(self.time_s, self.lower, self.upper, color="#5b8fc2", linewidth=0.3,
                            edgecolor="#5b8fc2", step="post")
        if self.rms is not None:
            for s in (1, -1):
                ax.axhline(s * self.rms, color="#E69F00", linewidth=0.8, linestyle="--")
            ax.text(1.0, 1.0, _pretty(f"RMS {self.rms:.4g} {self.units}"), transform=ax.transAxes, ha="right",
                    va="bottom", fontsize=8, color="#8a5a00")
        ax.set_xlabel("time [s]", fontsize=8, color=_INK)
        ax.set_ylabel(_pretty(f"{self.quantity} [{self.units}]"), fontsize=8, color=_INK)
        ax.set_xlim(self.time_s[0] if self.time_s.size else 0, self.time_s[-1] if self.time_s.size else 1)
        ax.set_title(self.title, fontsize=9, color=_INK, loc="left")
        return ax

    def to_dict(self):
        return {"kind": "waveform", "title": self.title, "units": self.units, "rms": self.rms,
                "time_s": _finite_list(self.time_s), "min": _finite_list(self.lower),
                "max": _finite_list(self.upper)}


@dataclass
class SpectrumPlot:
    """An amplitude spectrum (or squared envelope spectrum) with labelled markers.

    amplitude is drawn on a logarithmic axis when ``log_y`` (lines spanning decades stay visible).
    """

    frequency_hz: np.ndarray
    amplitude: np.ndarray
    units: str
    title: str = "Spectrum"
    markers: list = field(default_factory=list)
    log_y: bool = True
    xlabel: str = "frequency [Hz]"

    @classmethod
    def from_spectrum(cls, frequency_hz, amplitude, units, *, title="Spectrum", markers=(),
                      f_max_hz=None, n_bins=1500, log_y=True, f_min_hz=0.0):
        f, a = reduce_peaks(frequency_hz, amplitude, f_max_hz, n_bins, f_min_hz)
        hi = f[-1] if (f_max_hz is None and f.size) else f_max_hz
        ms = [m for m in markers if hi is None or f_min_hz <= m.frequency_hz <= hi]
        return cls(f, a, units, title, ms, log_y)

    def plot(self, fig):
        ax = fig.add_subplot()
        _style_axes(ax)
        f, a = self.frequency_hz, self.amplitude
        if self.log_y:
            pos = a[np.isfinite(a) & (a > 0)]
            # robust floor: a few empty bins (DC after mean removal) must not stretch the axis by decades
            floor = max(pos.min(), np.percentile(pos, 0.5) * 0.3) if pos.size else 1e-12
            a = np.where(a > floor, a, floor)
            ax.set_yscale("log")
            from matplotlib.ticker import FuncFormatter, NullFormatter

            ax.yaxis.set_major_formatter(FuncFormatter(_log_tick_label))
            ax.yaxis.set_minor_formatter(NullFormatter())
        ax.plot(f, a, color=_LINE, linewidth=0.7)
        if f.size:
            ax.set_xlim(f[0], f[-1])
        top = ax.get_ylim()[1]
        tr = ax.get_xaxis_transform()
        rows = {}
        for m in self.markers:  # one text row per family: harmonics of one family never collide
            if m.labelled and m.family not in rows:
                rows[m.family] = len(rows)
        # the marker lines of one colour and kind as one collection (one artist per marker cost most of
        # the drawing time of a spectrum with sidebands)
        full, ticks = {}, {}
        for m in self.markers:
            colour = FAMILY_COLOURS.get(m.family, "#555555")
            (full if m.labelled else ticks).setdefault(colour, []).append(m.frequency_hz)
            if m.labelled:
                ax.text(m.frequency_hz, 0.995 - 0.075 * (rows[m.family] % 5), " " + m.label, transform=tr,
                        ha="left", va="top", fontsize=7, color=colour,
                        bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.7, "pad": 0.5})
        from matplotlib.collections import LineCollection

        for group, height, style in ((full, 1.0, {"linewidths": 0.9, "linestyles": "--", "alpha": 0.9}),
                                     (ticks, 0.06, {"linewidths": 0.8})):
            for colour, xs in group.items():  # as axvline: x in data, y in axes coordinates, limits untouched
                ax.add_collection(LineCollection([[(x, 0.0), (x, height)] for x in xs], transform=tr,
                                                 colors=colour, **style), autolim=False)
        ax.set_ylim(top=top)
        ax.set_xlabel(self.xlabel, fontsize=8, color=_INK)
        ax.set_ylabel(_pretty(self.units), fontsize=8, color=_INK)
        ax.set_title(self.title, fontsize=9, color=_INK, loc="left")
        return ax

    def to_dict(self):
        return {"kind": "spectrum", "title": self.title, "units": self.units, "log_y": self.log_y,
                "frequency_hz": _finite_list(self.frequency_hz), "amplitude": _finite_list(self.amplitude),
                "markers": [m.to_dict() for m in self.markers]}


@dataclass
class HarmonicChart:
    """Prominence [dB over the local noise floor] of harmonics 1..K of each characteristic line.

    rows : list of dict with keys ``line`` (e.g. ``"BPFO"``), ``harmonic`` (int), ``domain``
    (``"spectrum"`` or ``"ses"``) and ``prominence_db`` (float or None when not found).
    threshold_db : float or None
        The detection threshold drawn as a dashed line.
    """

    rows: list
    title: str = "Harmonic indicators"
    threshold_db: float | None = None
    margins_in = (0.8, 0.25, 0.6, 0.3)
    wspace = 0.08  # the four panels sit close together

    def _panels(self):
        domains = []
        for r in self.rows:
            if r["domain"] not in domains:
                domains.append(r["domain"])
        return domains

    def plot(self, fig):
        domains = self._panels() or ["spectrum"]
        axes = fig.subplots(1, len(domains), sharey=True, squeeze=False)[0]
        lines = []
        for r in self.rows:
            if r["line"] not in lines:
                lines.append(r["line"])
        harmonics = sorted({int(r["harmonic"]) for r in self.rows}) or [1]
        width = 0.8 / len(harmonics)
        shades = np.linspace(1.0, 0.45, len(harmonics))
        from matplotlib.collections import PolyCollection

        all_y = [0.0]
        for ax, dom in zip(axes, domains):
            _style_axes(ax)
            ax.grid(True, axis="y", color=_GRID, linewidth=0.6)
            ax.grid(False, axis="x")
            for j, h in enumerate(harmonics):
                xs, ys, cs = [], [], []
                for i, line in enumerate(lines):
                    val = next((r["prominence_db"] for r in self.rows
                                if r["domain"] == dom and r["line"] == line and int(r["harmonic"]) == h), None)
                    if val is None or not math.isfinite(val):
                        continue
                    xs.append(i - 0.4 + width * (j + 0.5))
                    ys.append(val)
                    cs.append(_shade(FAMILY_COLOURS.get(_family_of(line), "#555555"), shades[j]))
                # one collection of rectangles per harmonic rather than one patch per bar: the same
                # drawing, several times faster to render as SVG (a fault page draws hundreds of bars)
                half = 0.46 * width
                verts = [((x - half, min(0.0, y)), (x + half, min(0.0, y)), (x + half, max(0.0, y)),
                          (x - half, max(0.0, y))) for x, y in zip(xs, ys)]
                if verts:
                    ax.add_collection(PolyCollection(verts, facecolors=cs, linewidths=0))
                    all_y.extend(ys)
            if self.threshold_db is not None:
                ax.axhline(self.threshold_db, color="#c53030", linestyle="--", linewidth=0.8)
                ax.text(1.0, self.threshold_db, f"threshold {self.threshold_db:.1f} dB ", color="#c53030", fontsize=7,
                        transform=ax.get_yaxis_transform(), va="bottom", ha="right")
            ax.axhline(0, color="#9aa5b1", linewidth=0.6)
            ax.set_xlim(-0.6, len(lines) - 0.4)
            ax.set_xticks(range(len(lines)), lines, fontsize=8)
            ax.set_title({"ses": "SES, whole band", "ses_band": "SES, kurtogram band",
                          "spectrum": "raw spectrum"}.get(dom, dom),
                         fontsize=9, color=_INK, loc="left")
        top = max(all_y + ([self.threshold_db] if self.threshold_db is not None else []))
        bottom = min(all_y)
        pad = 0.05 * max(top - bottom, 1.0)
        axes[0].set_ylim(bottom - (pad if bottom < 0 else 0.0), top + pad)  # shared y: collections do not autoscale
        axes[0].set_ylabel("prominence over noise floor [dB]", fontsize=8, color=_INK)
        axes[-1].text(1.0, -0.2, "bars: harmonics " + ", ".join(str(h) for h in harmonics) + " (left to right)",
                      transform=axes[-1].transAxes, ha="right", va="top", fontsize=7, color="#52606d")
        return axes

    def to_dict(self):
        return {"kind": "harmonics", "title": self.title, "threshold_db": self.threshold_db,
                "rows": [dict(r) for r in self.rows]}


def _family_of(line):
    for key in ("2xBSF", "BPFO", "BPFI", "RPFO", "WPF", "BSF", "FTF", "GMF"):
        if key.lower() in str(line).lower().replace("×", "x"):
            return key
    return "shaft"


def _shade(hex_colour, factor):
    """Blend a colour toward white: factor 1 = the colour, 0 = white."""
    h = hex_colour.lstrip("#")
    rgb = [int(h[i:i + 2], 16) for i in (0, 2, 4)]
    mixed = [round(255 - (255 - c) * factor) for c in rgb]
    return "#" + "".join(f"{c:02x}" for c in mixed)


@dataclass
class KurtogramPlot:
    """Fast kurtogram map: spectral kurtosis per band (rows = tree levels) with the selected band outlined.

    Built from :class:`diagnostics.envelope.Kurtogram` (``levels``, ``n_bands``, ``kurtosis`` of shape
    ``(n_levels, max_bands)``, ``fs_hz``, ``level``, ``center_hz``, ``bandwidth_hz``).
    """

    levels: np.ndarray
    n_bands: np.ndarray
    kurtosis: np.ndarray
    fs_hz: float
    level: float
    center_hz: float
    bandwidth_hz: float
    title: str = "Fast kurtogram (spectral kurtosis of each band)"
    margins_in = (0.8, 0.9, 0.5, 0.3)

    @classmethod
    def from_kurtogram(cls, kg):
        return cls(np.asarray(kg.levels, float), np.asarray(kg.n_bands, int), np.asarray(kg.kurtosis, float),
                   float(kg.fs_hz), float(kg.level), float(kg.center_hz), float(kg.bandwidth_hz))

    def image(self, n_columns=512):
        """Rows of the map resampled on ``n_columns`` equal frequency bins of ``[0, fs/2]``."""
        cols = (np.arange(n_columns) + 0.5) / n_columns
        img = np.full((self.levels.size, n_columns), np.nan)
        for i, nb in enumerate(self.n_bands):
            idx = np.minimum((cols * nb).astype(int), nb - 1)
            img[i] = self.kurtosis[i, idx]
        return img

    def plot(self, fig):
        from matplotlib.patches import Rectangle

        ax = fig.add_subplot()
        img = self.image()
        n = self.levels.size
        im = ax.imshow(img, aspect="auto", origin="upper", cmap="viridis", interpolation="nearest",
                       extent=(0, self.fs_hz / 2, n - 0.5, -0.5))
        ax.set_yticks(range(n), [f"{lv:.1f}" for lv in self.levels], fontsize=6)
        i = int(np.argmin(np.abs(self.levels - self.level)))
        ax.add_patch(Rectangle((self.center_hz - self.bandwidth_hz / 2, i - 0.5), self.bandwidth_hz, 1.0,
                               fill=False, edgecolor="#ff4d4d", linewidth=1.5))
        ax.tick_params(labelsize=7)
        ax.set_xlabel("frequency [Hz]", fontsize=8, color=_INK)
        ax.set_ylabel("level", fontsize=8, color=_INK)
        ax.set_title(self.title + f": band {self.center_hz - self.bandwidth_hz / 2:.0f}–"
                     f"{self.center_hz + self.bandwidth_hz / 2:.0f} Hz", fontsize=9, color=_INK, loc="left")
        cb = fig.colorbar(im, ax=ax, pad=0.01, fraction=0.04)
        cb.ax.tick_params(labelsize=7)
        cb.set_label("SK [-]", fontsize=7)
        return ax

    def to_dict(self):
        return {"kind": "kurtogram", "title": self.title, "fs_hz": self.fs_hz,
                "levels": _finite_list(self.levels), "n_bands": [int(v) for v in self.n_bands],
                "kurtosis": [_finite_list(row) for row in self.kurtosis], "level": self.level,
                "center_hz": self.center_hz, "bandwidth_hz": self.bandwidth_hz}


@dataclass(frozen=True)
class Series:
    """One line of a :class:`LinePlot`: ``x`` numbers (or datetimes), ``y`` values, label and colour."""

    x: tuple
    y: tuple
    label: str = ""
    colour: str = _LINE
    marker: str = "o"
    linestyle: str = "-"


@dataclass(frozen=True)
class Level:
    """A horizontal reference line (alert level, healthy baseline, threshold)."""

    y: float
    label: str
    colour: str = "#c53030"
    linestyle: str = "--"


@dataclass
class LinePlot:
    """Lines over a shared x axis with optional horizontal levels (trend charts, parameter sweeps).

    ``x_ticklabels`` replaces numeric ticks by text (one per distinct x); ``highlight_x`` shades the
    given x positions (e.g. wavenumbers that are multiples of the roller count).
    """

    series: list
    xlabel: str
    ylabel: str
    title: str = ""
    levels: list = field(default_factory=list)
    log_y: bool = False
    x_ticklabels: list | None = None
    highlight_x: list = field(default_factory=list)
    x_is_time: bool = False
    gaps_x: list = field(default_factory=list)  # x of records with no value (failed, other units): marked "×"

    def _tilted(self):
        labels = self.x_ticklabels or []
        return sum(len(str(t)) for t in labels) > 40

    @property
    def margins_in(self):
        right = 1.0 if self.levels else 0.25
        bottom = 0.5
        if self.x_ticklabels is not None and self._tilted():
            bottom = min(1.2, 0.35 + 0.025 * max(len(str(t)) for t in self.x_ticklabels))
        return (0.8, right, bottom, 0.3)

    def plot(self, fig):
        ax = fig.add_subplot()
        _style_axes(ax)
        for hx in self.highlight_x:
            ax.axvline(hx, color="#E69F00", linewidth=6, alpha=0.18)
        for s in self.series:
            ax.plot(list(s.x), list(s.y), color=s.colour, marker=s.marker, markersize=3.5, linewidth=1.2,
                    linestyle=s.linestyle, label=s.label or None)
        for gx in self.gaps_x:
            ax.axvline(gx, color="#7b8794", linestyle=(0, (1, 2)), linewidth=0.8)
        if self.gaps_x:
            ax.plot(list(self.gaps_x), [0.02] * len(self.gaps_x), linestyle="none", marker="x", color="#52606d",
                    markersize=5, transform=ax.get_xaxis_transform(), label="no value (see the table)")
        for lv in self.levels:
            ax.axhline(lv.y, color=lv.colour, linestyle=lv.linestyle, linewidth=1.1)
            ax.text(1.0, lv.y, " " + lv.label, transform=ax.get_yaxis_transform(), color=lv.colour, fontsize=7,
                    va="center", ha="left", clip_on=False)
        if self.log_y:
            ax.set_yscale("log")
        if self.x_ticklabels is not None and self.series:
            xs = list(self.series[0].x)
            labels = list(self.x_ticklabels)
            if len(xs) > 20:  # a long series: every k-th label, so that they stay legible
                step = math.ceil(len(xs) / 15)
                xs, labels = xs[::step], labels[::step]
            tilt = self._tilted()
            ax.set_xticks(xs, labels, fontsize=7, rotation=25 if tilt else 0,
                          ha="right" if tilt else "center")
        if self.x_is_time:
            import datetime as _dt

            import matplotlib.dates as mdates

            xs_all = [x for srs in self.series for x in srs.x] + list(self.gaps_x)
            if xs_all and min(xs_all) == max(xs_all):  # one time only: a day either side, not a zero-width axis
                ax.set_xlim(min(xs_all) - _dt.timedelta(days=1), max(xs_all) + _dt.timedelta(days=1))
            loc = mdates.AutoDateLocator(maxticks=7)
            ax.xaxis.set_major_locator(loc)
            ax.xaxis.set_major_formatter(mdates.ConciseDateFormatter(loc))
        if any(s.label for s in self.series) or self.gaps_x:
            ax.legend(fontsize=7, frameon=False, loc="best")
        ax.set_xlabel(self.xlabel, fontsize=8, color=_INK)
        ax.set_ylabel(_pretty(self.ylabel), fontsize=8, color=_INK)
        if self.title:
            ax.set_title(self.title, fontsize=9, color=_INK, loc="left")
        return ax

    def to_dict(self):
        def conv(v):
            if hasattr(v, "isoformat"):
                return v.isoformat()
            return v
        return {"kind": "lines", "title": self.title, "xlabel": self.xlabel, "ylabel": self.ylabel,
                "series": [{"label": s.label, "x": [conv(v) for v in s.x], "y": _finite_list(s.y)}
                           for s in self.series],
                "levels": [{"y": lv.y, "label": lv.label} for lv in self.levels],
                "x_ticklabels": self.x_ticklabels, "gaps_x": [conv(v) for v in self.gaps_x]}
