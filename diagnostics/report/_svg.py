"""Inline SVG of a plot: draws any object with ``plot(fig)`` (the dataclasses of :mod:`.plots`) on an
explicit matplotlib figure and turns the SVG into a fragment that can be pasted into an HTML page.

Importing this module does not import matplotlib; drawing does, and it changes no global state: the
only rcParams touched (SVG font handling, the id hash salt, the title height) are set inside
``matplotlib.rc_context`` for the duration of one ``savefig`` and restored afterwards.
"""
from __future__ import annotations

import io
import re

from racewave.diagnostics.errors import InputError

__all__ = ["render_svg"]

_SVG_RC = {"svg.fonttype": "none", "svg.hashsalt": "racewave-report", "svg.image_inline": True, "axes.titley": 1.0}


_ID_RE = re.compile(r'\bid="([^"]+)"')
_URL_RE = re.compile(r"url\(#([^)]+)\)")
_HREF_RE = re.compile(r'href="#([^"]+)"')


def _clean_svg(text: str, prefix: str) -> str:
    """Make matplotlib's SVG embeddable: drop the XML prolog, DOCTYPE, RDF metadata and the global
    ``*{...}`` style block, and prefix every id (several figures share one HTML document)."""
    start = text.find("<svg")
    text = text[start:]
    text = re.sub(r"<metadata>.*?</metadata>", "", text, flags=re.S)
    text = re.sub(r"<defs>\s*<style[^>]*>.*?</style>\s*</defs>", "", text, flags=re.S)
    text = _ID_RE.sub(lambda m: f'id="{prefix}{m.group(1)}"', text)
    text = _URL_RE.sub(lambda m: f"url(#{prefix}{m.group(1)})", text)
    text = _HREF_RE.sub(lambda m: f'href="#{prefix}{m.group(1)}"', text)
    # let CSS size the figure: keep the viewBox, drop the fixed width/height in pt
    text = re.sub(r'^<svg([^>]*?) width="[^"]*" height="[^"]*"', r'<svg\1', text, count=1)
    text = text.replace("<svg", f'<svg class="plot" role="img" aria-labelledby="{prefix}title"', 1)
    return text.strip()


def render_svg(plot, key: str, *, width_in=9.0, height_in=2.8, title: str | None = None) -> str:
    """Draw ``plot`` (anything with ``plot(fig)``) into an SVG fragment for inline use in HTML.

    Parameters
    ----------
    plot : object with ``plot(fig)``
    key : str
        Unique name of the figure inside its page (letters, digits, ``-``); prefixes all SVG ids.
    width_in, height_in : float
        Figure size [in] (the page scales it to its column width).
    title : str, optional
        Accessible title of the image (escaped).
    """
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]*", key):
        raise InputError(f"figure key must be letters, digits, '-' or '_', got {key!r}")
    import matplotlib
    from matplotlib.backends.backend_svg import FigureCanvasSVG
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), dpi=72, facecolor="white")
    FigureCanvasSVG(fig)
    buf = io.StringIO()
    with matplotlib.rc_context(_SVG_RC):
        plot.plot(fig)
        # fixed margins in inches (constrained layout would double the drawing time of a report)
        left, right, bottom, top = getattr(plot, "margins_in", (0.8, 0.25, 0.5, 0.3))
        fig.subplots_adjust(left=left / width_in, right=1 - right / width_in, bottom=bottom / height_in,
                            top=1 - top / height_in, wspace=getattr(plot, "wspace", 0.25))
        fig.savefig(buf, format="svg", metadata={"Creator": None, "Date": None, "Format": None, "Type": None})
    svg = _clean_svg(buf.getvalue(), f"{key}-")
    from markupsafe import escape

    label = escape(title or getattr(plot, "title", "") or key)
    return svg.replace(">", f'><title id="{key}-title">{label}</title>', 1)
