"""The verdict on a record: the line evidence and fault ladders behind it (:class:`Diagnosis`), and its
:class:`Severity` and action."""
from __future__ import annotations

from dataclasses import dataclass

from ._base import _ResultBase

__all__ = ["LineEvidence", "Ladder", "Diagnosis", "Severity"]


@dataclass(frozen=True)
class LineEvidence(_ResultBase):
    """One spectral line that counted for the verdict.

    Attributes
    ----------
    line : str
        Harmonic family: ``"BPFO"``, ``"BPFI"``, ``"2xBSF"`` (``"BSF"``, ``"FTF"``, ``"GMF"`` in tables).
    spectrum : str
        Spectrum or analysis route the line was found in (``"raw"`` amplitude spectrum, or an
        envelope route of :class:`EnvelopeAnalysis`, e.g. ``"cpw_ses"``).
    harmonic : int
        Harmonic number ``h`` [-].
    sideband : int
        Sideband index ``-1, 0, +1`` around the harmonic (spacing ``f_s`` for BPFI, ``FTF`` for 2×BSF) [-].
    expected_hz : float
        Kinematic frequency of the line at the shaft speed used [Hz].
    frequency_hz : float
        Frequency of the maximum found in the search window [Hz].
    prominence_db : float
        Level of the line over the median of its neighbourhood (the local floor) [dB].
    threshold_db : float
        Prominence a noise-only spectrum exceeds with the false-alarm probability of the search [dB].
    excess_db : float
        ``prominence_db - threshold_db`` [dB].
    """

    line: str
    spectrum: str
    harmonic: int
    sideband: int
    expected_hz: float
    frequency_hz: float
    prominence_db: float
    threshold_db: float
    excess_db: float


@dataclass(frozen=True)
class Ladder(_ResultBase):
    """The ladder of one fault family in one analysis route of one channel.

    Attributes
    ----------
    location : str
        ``"outer_race"``, ``"inner_race"`` or ``"rolling_element"``.
    family : str
        Family whose harmonics make the ladder (``"BPFO"``, ``"BPFI"``, ``"2xBSF"``, or a raw-spectrum
        sideband ladder ``"BPFI-fs"``/``"BPFI+fs"``).
    route : str
        Analysis route (``"raw"`` spectrum or an envelope route name).
    channel : str
        Channel the spectrum came from.
    n_significant : int
        Harmonics of the ladder that count (significant and exclusively assigned) [-].
    n_searched : int
        Harmonics searched [-].
    detected : bool
        The ladder passes the detection rule of the route.
    score : float
        Bounded evidence strength in [0, 1]: the mean over the searched harmonics of each counted
        line's excess over its threshold, saturating at :data:`diagnostics.diagnosis.SATURATION_DB` [-].
    excess_db : tuple of float
        Excess over the threshold of each counted harmonic, in harmonic order [dB].
    power_share : float
        Share of the signal variance in the counted lines (raw spectrum only, else 0) [-].
    power_share_rest : float
        The same without the ladder's strongest line (raw spectrum only, else 0) [-].
    """

    location: str
    family: str
    route: str
    channel: str
    n_significant: int
    n_searched: int
    detected: bool
    score: float
    excess_db: tuple = ()
    power_share: float = 0.0
    power_share_rest: float = 0.0


@dataclass(frozen=True)
class Diagnosis(_ResultBase):
    """The verdict on one record (or one channel) with the evidence that decided it.

    Attributes
    ----------
    location : str
        ``"none"``, ``"inner_race"``, ``"outer_race"``, ``"rolling_element"`` or ``"uncertain"``.
    kind : str
        ``"localized"`` (impacts: spall, pit), ``"waviness"`` (distributed, deterministic lines) or
        ``"null"`` (no fault named).
    reason : str
        One sentence saying why.
    rule : str
        Name of the rule that decided (a function of :mod:`diagnostics.diagnosis.rules`).
    route : str or None
        Analysis route that carried the evidence (``"raw"`` or an envelope route), None without one.
    channel : str or None
        Channel that carried the evidence, None without one.
    score : float
        Bounded strength of the deciding evidence in [0, 1] (:attr:`Ladder.score`); 0 without one [-].
    evidence : tuple of LineEvidence
        The lines that decided (harmonics and their sidebands).
    ladders : tuple of Ladder
        Every ladder searched (all locations, routes and channels), for inspection.
    impulsive : bool
        Kurtosis above the impulsiveness level of the rules.
    kurtosis : float
        Pearson kurtosis of the raw signal (3 for Gaussian noise) [-].
    prewhitened_kurtosis : float or None
        Kurtosis of the cepstrally prewhitened signal [-].
    """

    location: str
    kind: str
    reason: str
    rule: str = ""
    route: str | None = None
    channel: str | None = None
    score: float = 0.0
    evidence: tuple = ()
    ladders: tuple = ()
    impulsive: bool = False
    kurtosis: float = float("nan")
    prewhitened_kurtosis: float | None = None

    @property
    def is_fault(self) -> bool:
        """A fault location is named (not ``none`` or ``uncertain``)."""
        return self.location not in ("none", "uncertain")


@dataclass(frozen=True)
class Severity(_ResultBase):
    """How bad, and what to do — computed once, shown the same in the terminal, JSON and HTML.

    Attributes
    ----------
    level : str
        ``"ok"``, ``"watch"``, ``"warning"`` or ``"alarm"``.
    label : str
        Display form of ``level`` (``"OK"``, ``"Watch"``, ...).
    headline : str
        One line for the page title.
    finding : str
        What the evidence shows, in plain words.
    action : str
        The recommended maintenance action.
    basis : str
        What the level rests on (fault evidence, ISO 20816-3 zone, the asset's baseline).
    iso_zone : str or None
        ISO 20816-3 zone ``"A"``–``"D"`` of the velocity r.m.s., None outside the standard's scope or
        without a velocity.
    iso_applicable : bool
        The asset is within ISO 20816-3's scope (industrial machine on a fixed foundation).
    iso_note : str
        Which table was used, or why the standard does not apply.
    asset : str
        ``"fixed"`` (machine on a fixed foundation) or ``"rail-vehicle"``.
    baseline_ratio : float or None
        Velocity r.m.s. (else r.m.s.) over the asset's own baseline value [-].
    notes : tuple of str
        Further remarks (zone escalation, baseline exceedance, data quality).
    """

    level: str
    label: str
    headline: str
    finding: str
    action: str
    basis: str
    iso_zone: str | None = None
    iso_applicable: bool = False
    iso_note: str = ""
    asset: str = "fixed"
    baseline_ratio: float | None = None
    notes: tuple = ()


Diagnosis._nested = {"evidence": LineEvidence, "ladders": Ladder}
