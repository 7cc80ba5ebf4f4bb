"""One scored record (:class:`ScoreResult`) and its per-channel analyses (:class:`ChannelResult`)."""
from __future__ import annotations

from dataclasses import dataclass, field, fields

from ..errors import InputError
from ._base import _ResultBase, jsonable
from .analysis import DataQuality, EnvelopeAnalysis, HarmonicLine, Indicators, Spectra, SpeedEstimate
from .verdict import Diagnosis, Severity

__all__ = ["ChannelResult", "ScoreResult"]


@dataclass(frozen=True)
class ChannelResult(_ResultBase):
    """The analysis of one accelerometer of a multi-channel record.

    Attributes
    ----------
    channel : str
        Channel name.
    indicators : Indicators
    envelope : EnvelopeAnalysis
    diagnosis : Diagnosis
        The verdict from this channel alone.
    quality : DataQuality
    """

    channel: str
    indicators: Indicators
    envelope: EnvelopeAnalysis
    diagnosis: Diagnosis
    quality: DataQuality = field(default_factory=DataQuality)


@dataclass(frozen=True)
class ScoreResult(_ResultBase):
    """Everything ``racewave score`` finds in one record.

    Attributes
    ----------
    record : str
        Source of the record (path and variable).
    channel : str
        Channel whose evidence carried the verdict (the analysed one for a single channel).
    fs_hz : float
        Sampling rate [Hz].
    n_samples : int
        Samples of the analysed channel [-].
    bearing : diagnostics.kinematics.BearingGeometry
        Bearing geometry used.
    frequencies : diagnostics.kinematics.BearingFrequencies
        Its characteristic frequencies at :attr:`shaft_hz` [Hz].
    speed : SpeedEstimate
        The shaft speed used and where it came from.
    indicators : Indicators
        Indicators of :attr:`channel`.
    envelope : EnvelopeAnalysis
        Envelope analysis of :attr:`channel`.
    harmonics : tuple of HarmonicLine
        Harmonic table of :attr:`channel` (every family, harmonic and sideband, every spectrum).
    diagnosis : Diagnosis
        The verdict (combined over channels).
    severity : Severity
        Severity level and action for :attr:`diagnosis`.
    quality : DataQuality
        Data-quality findings on :attr:`channel`.
    channels : tuple of ChannelResult
        One entry per analysed channel (a single entry for a one-channel record).
    warnings : tuple of str
        Reader and analysis warnings (speed disagreement, data quality, ...).
    rules : dict
        Parameters of the diagnosis rules used.
    gear_teeth : int or None
        Teeth of the pinion on the shaft whose mesh lines were searched, None without one [-].
    classifier : dict or None
        Output of a trained classifier (``racewave score --model``), else None.
    spectra : Spectra or None
        Arrays for the report (``keep_arrays=True``); not in ``to_dict()``.
    """

    record: str
    channel: str
    fs_hz: float
    n_samples: int
    bearing: object
    frequencies: object
    speed: SpeedEstimate
    indicators: Indicators
    envelope: EnvelopeAnalysis
    harmonics: tuple
    diagnosis: Diagnosis
    severity: Severity
    quality: DataQuality = field(default_factory=DataQuality)
    channels: tuple = ()
    warnings: tuple = ()
    rules: dict = field(default_factory=dict)
    gear_teeth: int | None = None
    classifier: dict | None = None
    spectra: Spectra | None = field(default=None, repr=False, compare=False, metadata={"json": False})

    @property
    def shaft_hz(self) -> float:
        """Shaft frequency used for the analysis [Hz] (``speed.shaft_hz``)."""
        return self.speed.shaft_hz

    @property
    def duration_s(self) -> float:
        """Length of the analysed channel [s]."""
        return self.n_samples / self.fs_hz

    def to_dict(self) -> dict:
        """JSON form (``racewave score --json``): the fields, with ``bearing`` as the geometry plus its
        ``frequencies_hz`` and the shaft frequency repeated at the top level (``shaft_hz``)."""
        out = jsonable(self)
        out.pop("frequencies", None)
        out["bearing"] = {**jsonable(self.bearing.to_dict()), "frequencies_hz": jsonable(self.frequencies.to_dict())}
        out["shaft_hz"] = float(self.shaft_hz)
        out["duration_s"] = float(self.duration_s)
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "ScoreResult":
        """Rebuild a result from :meth:`to_dict` output (no arrays: ``spectra`` is None)."""
        from ..kinematics import BearingFrequencies, BearingGeometry

        if isinstance(data, cls):
            return data
        if not isinstance(data, dict) or not isinstance(data.get("bearing"), dict):
            raise InputError("ScoreResult.from_dict needs the dict of ScoreResult.to_dict() (with 'bearing')")
        b = dict(data["bearing"])
        freqs = b.pop("frequencies_hz", None)
        try:
            geometry = BearingGeometry.from_dict(b)
        except InputError as e:
            raise InputError(f"ScoreResult.from_dict: bearing: {e}") from None
        frequencies = (BearingFrequencies(**{f.name: float(freqs[f.name]) for f in fields(BearingFrequencies)})
                       if isinstance(freqs, dict) else geometry.frequencies(float(data["shaft_hz"])))
        rest = super().from_dict.__func__(cls, {k: v for k, v in data.items() if k != "bearing"} |
                                          {"bearing": None, "frequencies": None})
        from dataclasses import replace

        return replace(rest, bearing=geometry, frequencies=frequencies)

ChannelResult._nested = {"indicators": Indicators, "envelope": EnvelopeAnalysis, "diagnosis": Diagnosis,
                         "quality": DataQuality}
ScoreResult._nested = {"speed": SpeedEstimate, "indicators": Indicators, "envelope": EnvelopeAnalysis,
                       "harmonics": HarmonicLine, "diagnosis": Diagnosis, "severity": Severity,
                       "quality": DataQuality, "channels": ChannelResult}
