"""Typed results of :func:`diagnostics.scoring.score_record` (frozen dataclasses, ``to_dict()`` for JSON).

One :class:`ScoreResult` per scored record. It holds the verdict (:class:`Diagnosis`), its
:class:`Severity` and action, the speed actually used (:class:`SpeedEstimate`), the indicators, the
envelope analysis of every route, the data-quality findings and, for multi-channel records, one
:class:`ChannelResult` per accelerometer. Consumers (the CLI, the HTML reports, batch scoring) read
these fields; ``to_dict()`` is what ``racewave score --json`` prints.

Units: frequencies [Hz], times [s], levels [dB] (20·log10 of an amplitude ratio), signal quantities
in the record's unit (``Indicators.units``), velocity [mm/s]. Dimensionless scores are in [0, 1].
Arrays (spectra, the kurtogram map) are kept only when asked for, in :attr:`ScoreResult.spectra`,
and never go to JSON.

Modules: :mod:`._base` (JSON form), :mod:`.verdict` (diagnosis, severity), :mod:`.analysis` (what one
channel's analysis measured), :mod:`.score` (:class:`ScoreResult`, :class:`ChannelResult`); every public
name is importable from here.
"""
from ._base import jsonable
from .analysis import DataQuality, EnvelopeAnalysis, HarmonicLine, Indicators, RouteAnalysis, Spectra, SpeedEstimate
from .score import ChannelResult, ScoreResult
from .verdict import Diagnosis, Ladder, LineEvidence, Severity

__all__ = [
    "LineEvidence",
    "Ladder",
    "Diagnosis",
    "Indicators",
    "RouteAnalysis",
    "EnvelopeAnalysis",
    "SpeedEstimate",
    "Severity",
    "DataQuality",
    "HarmonicLine",
    "Spectra",
    "ChannelResult",
    "ScoreResult",
    "jsonable",
]

