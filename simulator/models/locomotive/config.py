"""Frozen, validated configuration of the locomotive–track model (docs/model.md §1.4, §2, §4, §5, §6).

:class:`LocomotiveConfig` holds one frozen section per topic (:mod:`simulator.models.locomotive.sections`:
operation point, bodies, layout, suspension, gear, wheel–rail contact, track, irregularity, waviness,
numerics, seat, lumped bearings; SI units with the unit in each field name) plus the detailed DE bearing of
motor 1 (:class:`simulator.models.bearing.BearingModel`); the sections are re-exported here.

Preset ``hx-locomotive`` = the defaults of docs/model.md §6 at 80 km/h. Any parameter can be overridden from a
TOML file whose tables are the section names (``[track]``, ``[gear]``, ...), e.g.::

    [operation]
    speed_kmh = 70.0
    [track]
    pad_stiffness_n_m = 1.0e8

and the DE bearing takes the keys of :class:`simulator.models.bearing.BearingModel` in a ``[bearing]`` table
(waviness race/order/amplitude are given in ``[waviness]`` with edge units).
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from racewave.diagnostics.errors import InputError, check_range

from .sections import (  # noqa: F401  (re-exported)
    BEARING_SCHEMES, SECTIONS, Bodies, Contact, Gear, Irregularity, Layout, LumpedBearings, Numerics, Operation,
    Seat, Suspension, Track, Waviness,
)

__all__ = [
    "Operation", "Bodies", "Layout", "Suspension", "Gear", "Contact", "Track", "Irregularity", "Waviness",
    "Numerics", "LumpedBearings", "Seat", "LocomotiveConfig", "PRESETS", "GRAVITY", "BEARING_SCHEMES", "get_preset",
    "load_config",
]

#: gravitational acceleration used by the vehicle model [m/s²] (docs/model.md §6)
GRAVITY = 9.81


def _default_bearing():
    from racewave.simulator.models.bearing import BearingModel

    return BearingModel()


@dataclass(frozen=True)
class LocomotiveConfig:
    """Complete, validated configuration of one locomotive run (one of each section; ``bearing`` is the
    detailed DE bearing of motor 1, :class:`simulator.models.bearing.BearingModel`, whose waviness fields
    are set from ``waviness``)."""

    operation: Operation = field(default_factory=Operation)
    bodies: Bodies = field(default_factory=Bodies)
    layout: Layout = field(default_factory=Layout)
    suspension: Suspension = field(default_factory=Suspension)
    gear: Gear = field(default_factory=Gear)
    contact: Contact = field(default_factory=Contact)
    track: Track = field(default_factory=Track)
    irregularity: Irregularity = field(default_factory=Irregularity)
    waviness: Waviness = field(default_factory=Waviness)
    numerics: Numerics = field(default_factory=Numerics)
    lumped_bearings: LumpedBearings = field(default_factory=LumpedBearings)
    seat: Seat = field(default_factory=Seat)
    bearing: object = field(default_factory=_default_bearing)
    preset: str = "hx-locomotive"

    def __post_init__(self):
        from racewave.simulator.models.bearing import BearingModel

        b = self.bearing
        if isinstance(b, dict):
            b = BearingModel.from_dict(b)
        if not isinstance(b, BearingModel):
            raise InputError("bearing must be a BearingModel or a dict of its fields")
        w = self.waviness
        b = b.replace(race=w.race, wavenumber=w.wavenumber, wave_amplitude_m=w.amplitude_um * 1e-6)
        object.__setattr__(self, "bearing", b)
        wavy = w.race != "none" and w.wavenumber > 0 and w.amplitude_um > 0
        if (b.wavy or b.active_defects) and self.numerics.de_bearing == "lumped":
            raise InputError("waviness spectra and localized defects need the detailed DE bearing: "
                             "numerics.de_bearing must be 'detailed', got 'lumped'")
        if b.is_ball:
            raise InputError(f"the locomotive's DE bearing is a cylindrical roller bearing; {b.geometry.name} has "
                             "balls (simulate ball bearings on the rig)")
        if wavy and self.numerics.de_bearing == "lumped":
            raise InputError("waviness needs the detailed DE bearing: numerics.de_bearing must be 'detailed' "
                             f"when race = {w.race!r}, got 'lumped'")

    # convenience -------------------------------------------------------------------------------
    @property
    def speed_m_s(self) -> float:
        return self.operation.speed_kmh / 3.6

    @property
    def gear_ratio(self) -> float:
        return self.gear.gear_teeth / self.gear.pinion_teeth

    @property
    def shaft_hz_nominal(self) -> float:
        """Nominal rotor frequency ``f_s = i_g V/(2π R_w)`` [Hz] (no slip)."""
        return self.gear_ratio * self.speed_m_s / (2 * math.pi * self.bodies.wheel_radius_m)

    def to_dict(self) -> dict:
        out = {name: getattr(self, name).to_dict() for name in SECTIONS}
        bd = self.bearing.to_dict()
        for k in ("race", "wavenumber", "wave_amplitude_m"):
            bd.pop(k, None)
        out["bearing"] = bd
        out["preset"] = self.preset
        return out

    @classmethod
    def from_dict(cls, data: dict, base: "LocomotiveConfig | None" = None) -> "LocomotiveConfig":
        """Nested dict (TOML tables) applied on top of ``base`` (default: the preset defaults)."""
        base = base or cls()
        unknown = sorted(set(data) - set(SECTIONS) - {"bearing", "preset"})
        if unknown:
            raise InputError(f"unknown configuration tables {unknown}; allowed: "
                             f"{sorted([*SECTIONS, 'bearing', 'preset'])}")
        kw = {}
        for name, sec_cls in SECTIONS.items():
            cur = getattr(base, name)
            if name in data:
                if not isinstance(data[name], dict):
                    raise InputError(f"[{name}] must be a table")
                merged = {**cur.to_dict(), **data[name]}
                kw[name] = sec_cls.from_dict(merged)
            else:
                kw[name] = cur
        bearing = base.bearing
        if "bearing" in data:
            from racewave.simulator.models.bearing import BearingModel

            if not isinstance(data["bearing"], dict):
                raise InputError("[bearing] must be a table")
            merged = {**{k: v for k, v in base.bearing.to_dict().items()
                         if k not in ("race", "wavenumber", "wave_amplitude_m")}, **data["bearing"]}
            bearing = BearingModel.from_dict(merged)
        return cls(**kw, bearing=bearing, preset=str(data.get("preset", base.preset)))

    def with_overrides(self, **ov) -> "LocomotiveConfig":
        """Flat overrides: race, wavenumber, amplitude_um, speed_kmh, duration_s (total simulated, incl. the
        transient), stored_duration_s (after the transient; sets duration_s), seed, track_class, torque or
        torque_nm [N m], transient_s, de_bearing, dt_s, dt_bearing_s, bearing_scheme, stiff_rho, and the fault
        options of :func:`simulator.models.faults.fault_changes` for the DE bearing (spectrum_rms_um,
        spectrum_decay, spectrum_orders, defect, defect_width_mm, defect_depth_um, defect_angle_deg,
        defect_element; a sampled spectrum's phases come from the seed). None values are ignored."""
        mapping = {"race": ("waviness", "race"), "wavenumber": ("waviness", "wavenumber"),
                   "amplitude_um": ("waviness", "amplitude_um"), "speed_kmh": ("operation", "speed_kmh"),
                   "duration_s": ("operation", "duration_s"), "seed": ("operation", "seed"),
                   "transient_s": ("operation", "transient_s"),
                   "track_class": ("irregularity", "track_class"), "torque": ("operation", "torque_nm"),
                   "torque_nm": ("operation", "torque_nm"), "de_bearing": ("numerics", "de_bearing"),
                   "dt_s": ("numerics", "dt_s"), "dt_bearing_s": ("numerics", "dt_bearing_s"),
                   "bearing_scheme": ("numerics", "bearing_scheme"), "stiff_rho": ("numerics", "stiff_rho")}
        nested: dict = {}
        ov = dict(ov)
        fault = {k: ov.pop(k) for k in ("spectrum_rms_um", "spectrum_decay", "spectrum_orders", "defect",
                                        "defect_width_mm", "defect_depth_um", "defect_angle_deg", "defect_element")
                 if k in ov}
        if any(v is not None for v in fault.values()):
            from racewave.simulator.models.faults import fault_changes

            race = ov.get("race") if ov.get("race") is not None else self.waviness.race
            seed = ov.get("seed") if ov.get("seed") is not None else self.operation.seed
            changes = fault_changes(self.bearing, race=race, seed=seed, **fault)
            nested["bearing"] = {k: (v.to_dict() if hasattr(v, "to_dict") else
                                     [d.to_dict() for d in v] if isinstance(v, tuple) else v)
                                 for k, v in changes.items()}
        stored = ov.pop("stored_duration_s", None)
        if stored is not None:
            transient = ov.get("transient_s")
            transient = self.operation.transient_s if transient is None else transient
            ov["duration_s"] = float(check_range("stored_duration_s", stored, 0.0, 60.0, low_open=True,
                                                 unit="s")) + float(transient)
            ov["transient_s"] = transient
        for k, v in ov.items():
            if v is None:
                continue
            if k not in mapping:
                raise InputError(f"unknown override {k!r}; allowed: {sorted(mapping)}")
            sec, name = mapping[k]
            nested.setdefault(sec, {})[name] = v
        if "operation" in nested and "duration_s" in nested["operation"] \
                and "transient_s" not in nested["operation"]:
            d = float(nested["operation"]["duration_s"])
            if self.operation.transient_s >= d:
                nested["operation"]["transient_s"] = min(self.operation.transient_s, 0.25 * d)
        return LocomotiveConfig.from_dict(nested, base=self)


#: ``hx-locomotive``: docs/model.md §6 at 80 km/h. ``hx-paper-emulation``: the same with the DE bearing's
#: contact-stiffness excitation as P-Eqs.(18)–(21) print it (simulator.models.bearing.PAPER_EMULATION; the
#: paper's formula, not racewave's physics: docs/locomotive.md, "Two stiffness-excitation modes")
#: ``hx-locomotive-5dof``: the 5-DOF housings (roll, yaw), motor 1's DE bearing in its end-shield seat with
#: loss-factor damping instead of the viscous 2e3 N·s/m, and the ramped TVMS (docs/locomotive.md, "Sensor point
#: and seat": with the rectangular TVMS its strong 6th GMF harmonic, 4080 Hz, lands on the seat's own mode)
PRESETS = {"hx-locomotive": {},
           "hx-paper-emulation": {"bearing": {"stiffness_excitation": "literal", "wave_radius_cap_m": 1000.0}},
           "hx-locomotive-5dof": {"bodies": {"housing_tilts": True}, "seat": {"enabled": True},
                                  "numerics": {"de_parallel_damping_ns_m": 0.0}, "gear": {"tvms": "ramped"}}}


def get_preset(name: str = "hx-locomotive") -> LocomotiveConfig:
    if name not in PRESETS:
        raise InputError(f"unknown locomotive preset {name!r}; choose one of {sorted(PRESETS)}")
    return LocomotiveConfig.from_dict(PRESETS[name], base=LocomotiveConfig(preset=name))


def load_config(path, base: LocomotiveConfig | None = None) -> LocomotiveConfig:
    """Read a TOML file of overrides (tables = sections) on top of ``base`` (default preset)."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"config file not found: {p}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: not a valid TOML file ({exc})") from None
    if "locomotive" in data and isinstance(data["locomotive"], dict):
        data = data["locomotive"]
    base = base or get_preset(str(data.get("preset", "hx-locomotive")))
    return LocomotiveConfig.from_dict(data, base=base)

