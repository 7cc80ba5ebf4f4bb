"""The configuration sections of the locomotive–track model (docs/model.md §1.4, §2, §4, §5, §6): one frozen,
validated dataclass per topic (operation point, bodies, layout, suspension, gear, wheel–rail contact, track,
irregularity, waviness, numerics, end-shield seat, lumped bearings), SI units with the unit in each field name,
range checks from each section's ``_limits`` and the dict round trip; :data:`SECTIONS` maps the TOML table
names to them. :class:`simulator.models.locomotive.config.LocomotiveConfig` holds one of each.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

from racewave.diagnostics.errors import InputError, check_range
from racewave.diagnostics.kinematics import TRACTION_MOTOR_PINION_TEETH

__all__ = ["Operation", "Bodies", "Layout", "Suspension", "Gear", "Contact", "Track", "Irregularity", "Waviness",
           "Numerics", "LumpedBearings", "Seat", "BEARING_SCHEMES", "SECTIONS"]


# =============================================================================================
# configuration sections
class _Section:
    """Mixin: range checks from ``_limits`` and dict round trip (edge = field names, SI-suffixed)."""

    _limits: dict = {}

    def __post_init__(self):
        for name, (lo, hi) in self._limits.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise InputError(f"{self._name}.{name} must be a number, got {v!r}")
            check_range(f"{self._name}.{name}", v, lo, hi)

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_dict(cls, data: dict):
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"unknown keys {unknown} in [{cls._name}]; allowed: {sorted(known)}")
        return cls(**data)


@dataclass(frozen=True)
class Operation(_Section):
    """Operating point (docs/model.md §6 "Operation", §2.5, §5.4, §5.5).

    ``torque_ramp_s = 0`` (default here) starts from the static equilibrium *under* the full torque (steady
    traction slip, coupler force) so no ramp transient exists; ``> 0`` starts from the zero-torque
    equilibrium and ramps linearly (docs/model.md §5.4 literal). ``transient_s`` is discarded from the output.
    """

    speed_kmh: float = 80.0
    torque_nm: float = 5000.0
    torque_ramp_s: float = 0.0
    duration_s: float = 3.0
    transient_s: float = 1.0
    seed: int = 0
    _name = "operation"
    _limits = {"speed_kmh": (5.0, 200.0), "torque_nm": (0.0, 2.0e4), "torque_ramp_s": (0.0, 5.0),
               "duration_s": (0.01, 60.0), "transient_s": (0.0, 30.0), "seed": (0, 2**63 - 1)}

    def __post_init__(self):
        super().__post_init__()
        if self.transient_s >= self.duration_s:
            raise InputError(f"operation.transient_s must be < duration_s ({self.duration_s}), got "
                             f"{self.transient_s}")
        if int(self.seed) != self.seed:
            raise InputError(f"operation.seed must be an integer, got {self.seed!r}")


@dataclass(frozen=True)
class Bodies(_Section):
    """Masses [kg] and inertias [kg m²] (docs/model.md §6), CoG heights above rail [m] (docs/model.md §1.4).

    ``housing_roll_inertia_kg_m2`` (about +x) and ``housing_yaw_inertia_kg_m2`` (about +z) give each motor
    housing its tilts when ``housing_tilts`` (docs/model.md §1.2 "optional extension: 5-DOF housing"; the
    default keeps the 3-DOF housing of docs/model.md §1.2, see the preset ``hx-locomotive-5dof``).
    Estimate [E]: the housing (stator, frame and gearcase, 2100 kg) as a solid cylinder 0.8 m in diameter
    and 1.0 m long along the rotor axis,
    ``m(3r² + L²)/12`` = 259 kg·m² about both transverse axes, rounded up to 300 for the gearcase overhang.
    """

    car_mass_kg: float = 63000.0
    car_pitch_inertia_kg_m2: float = 2.0e6
    car_cog_height_m: float = 2.0
    bogie_mass_kg: float = 7000.0
    bogie_pitch_inertia_kg_m2: float = 1.0e4
    bogie_cog_height_m: float = 0.75
    wheelset_mass_kg: float = 2900.0
    wheelset_spin_inertia_kg_m2: float = 150.0
    wheel_radius_m: float = 0.625
    housing_mass_kg: float = 2100.0
    housing_pitch_inertia_kg_m2: float = 250.0
    rotor_mass_kg: float = 700.0
    rotor_polar_inertia_kg_m2: float = 15.0
    rotor_diametral_inertia_kg_m2: float = 60.0
    rotor_unbalance_m: float = 13.5e-6
    housing_roll_inertia_kg_m2: float = 300.0
    housing_yaw_inertia_kg_m2: float = 300.0
    housing_tilts: bool = False
    _name = "bodies"
    _limits = {"car_mass_kg": (1e3, 5e5), "car_pitch_inertia_kg_m2": (1e3, 1e8), "car_cog_height_m": (0.5, 5),
               "bogie_mass_kg": (100, 5e4), "bogie_pitch_inertia_kg_m2": (10, 1e6),
               "bogie_cog_height_m": (0.3, 2), "wheelset_mass_kg": (100, 1e4),
               "wheelset_spin_inertia_kg_m2": (1, 2e3), "wheel_radius_m": (0.3, 0.8),
               "housing_mass_kg": (50, 2e4), "housing_pitch_inertia_kg_m2": (1, 1e4),
               "rotor_mass_kg": (10, 5e3), "rotor_polar_inertia_kg_m2": (0.01, 500),
               "rotor_diametral_inertia_kg_m2": (0.01, 2e3), "rotor_unbalance_m": (0, 1e-3),
               "housing_roll_inertia_kg_m2": (1, 1e4), "housing_yaw_inertia_kg_m2": (1, 1e4)}

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "housing_tilts", bool(self.housing_tilts))


@dataclass(frozen=True)
class Layout(_Section):
    """Geometry of the attachment points (docs/model.md §1.4). Offsets in m, heights above rail top.

    ``motor_sides`` = ``s_i`` per wheelset front→rear (+1 motor ahead of its axle, −1 behind).
    Rotor stations are measured along the rotor axis from the rotor CoG, +y toward the pinion.
    ``axle_bearing_half_span_m``: the two axle-suspension bearings sit at ``y = ±`` this from the housing CoG
    station (lateral; they carry the housing's roll and yaw when ``bodies.housing_tilts``) [E: inside the
    wheels of a 1435 mm gauge axle, 1.0 m apart]; the hanger (nose) is at ``y = 0``.
    """

    bogie_half_distance_m: float = 4.5
    bogie_half_wheelbase_m: float = 1.4
    secondary_height_m: float = 1.0
    traction_rod_height_m: float = 0.5
    primary_longitudinal_height_m: float = 0.625
    motor_angle_deg: float = 10.0
    hanger_offset_m: float = 1.0
    hanger_height_above_axle_m: float = 0.15
    motor_sides: tuple = (-1, 1, -1, 1)
    station_de_m: float = 0.40
    station_nde_m: float = -0.45
    station_pinion_m: float = 0.60
    axle_bearing_half_span_m: float = 0.50
    _name = "layout"
    _limits = {"bogie_half_distance_m": (1.0, 15.0), "bogie_half_wheelbase_m": (0.5, 3.0),
               "secondary_height_m": (0.3, 3.0), "traction_rod_height_m": (0.2, 2.0),
               "primary_longitudinal_height_m": (0.2, 1.5), "motor_angle_deg": (-60, 60),
               "hanger_offset_m": (0.3, 2.0), "hanger_height_above_axle_m": (-0.5, 0.5),
               "station_de_m": (0.01, 2.0), "station_nde_m": (-2.0, -0.01), "station_pinion_m": (0.01, 3.0),
               "axle_bearing_half_span_m": (0.05, 1.0)}

    def __post_init__(self):
        super().__post_init__()
        sides = tuple(int(s) for s in self.motor_sides)
        if len(sides) != 4 or any(s not in (-1, 1) for s in sides):
            raise InputError(f"layout.motor_sides must be four values of +1/-1, got {self.motor_sides!r}")
        object.__setattr__(self, "motor_sides", sides)
        if self.bogie_half_wheelbase_m >= self.bogie_half_distance_m:
            raise InputError("layout.bogie_half_wheelbase_m must be smaller than bogie_half_distance_m")

    def to_dict(self) -> dict:
        d = super().to_dict()
        d["motor_sides"] = list(self.motor_sides)
        return d


@dataclass(frozen=True)
class Suspension(_Section):
    """Suspension elements (docs/model.md §2.1, §2.6, §6). *Per side* values are doubled in the planar model."""

    secondary_kz_per_side_n_m: float = 1.3e6
    secondary_cz_per_side_ns_m: float = 4.5e4
    secondary_kx_per_side_n_m: float = 2.0e5
    traction_rod_k_n_m: float = 2.0e7
    traction_rod_c_ns_m: float = 0.0
    primary_kz_per_box_n_m: float = 2.4e6
    primary_cz_per_box_ns_m: float = 3.0e4
    primary_kx_per_box_n_m: float = 2.0e7
    primary_cx_per_box_ns_m: float = 0.0
    axle_bearing_k_n_m: float = 1.0e9
    axle_bearing_c_ns_m: float = 2.0e4
    hanger_k_n_m: float = 1.0e7
    hanger_c_ns_m: float = 2.0e4
    coupler_k_n_m: float = 5.0e6
    coupler_c_ns_m: float = 2.0e5
    _name = "suspension"
    _limits = {k: (0.0, 1e11) for k in (
        "secondary_kz_per_side_n_m", "secondary_cz_per_side_ns_m", "secondary_kx_per_side_n_m",
        "traction_rod_k_n_m", "traction_rod_c_ns_m", "primary_kz_per_box_n_m", "primary_cz_per_box_ns_m",
        "primary_kx_per_box_n_m", "primary_cx_per_box_ns_m", "axle_bearing_k_n_m", "axle_bearing_c_ns_m",
        "hanger_k_n_m", "hanger_c_ns_m", "coupler_k_n_m", "coupler_c_ns_m")}

    def __post_init__(self):
        super().__post_init__()
        for k in ("secondary_kz_per_side_n_m", "primary_kz_per_box_n_m", "axle_bearing_k_n_m",
                  "hanger_k_n_m", "coupler_k_n_m"):
            if getattr(self, k) <= 0:
                raise InputError(f"suspension.{k} must be > 0, got {getattr(self, k)!r}")


@dataclass(frozen=True)
class Gear(_Section):
    """Spur gear pair and TVMS (docs/model.md §2.4, §6).

    ``tvms``: ``"rectangular"`` (default; docs/model.md §2.4 as written: steps) or ``"ramped"`` (the two-level
    wave with the load-dependent extended contact of unmodified involutes, parabolic tooth-pair transitions
    computed at the mean mesh force; ``ramp_in_cycles`` / ``ramp_out_cycles`` [mesh cycles] override the
    computed widths). Why rectangular stays the default: docs/locomotive.md, "Gear mesh". Geometry:
    :mod:`simulator.models.locomotive.gear`.
    """

    pinion_teeth: int = TRACTION_MOTOR_PINION_TEETH
    gear_teeth: int = 120
    module_m: float = 0.008
    pressure_angle_deg: float = 20.0
    face_width_m: float = 0.13
    k_single_n_m: float = 1.8e9
    k_double_n_m: float = 3.2e9
    damping_ratio: float = 0.07
    n_harmonics: int = 15
    mesh_phase0: float = 0.0
    time_varying: bool = True
    transmission_error_m: float = 0.0
    tvms: str = "rectangular"
    ramp_in_cycles: float | None = None
    ramp_out_cycles: float | None = None
    _name = "gear"
    _limits = {"pinion_teeth": (8, 200), "gear_teeth": (8, 400), "module_m": (1e-3, 0.05),
               "pressure_angle_deg": (10, 35), "face_width_m": (0.01, 0.5), "k_single_n_m": (1e7, 1e11),
               "k_double_n_m": (1e7, 1e11), "damping_ratio": (0, 0.5), "n_harmonics": (1, 60),
               "mesh_phase0": (0, 1), "transmission_error_m": (-1e-4, 1e-4)}

    def __post_init__(self):
        super().__post_init__()
        for k in ("pinion_teeth", "gear_teeth", "n_harmonics"):
            if int(getattr(self, k)) != getattr(self, k):
                raise InputError(f"gear.{k} must be an integer, got {getattr(self, k)!r}")
            object.__setattr__(self, k, int(getattr(self, k)))
        if self.k_double_n_m < self.k_single_n_m:
            raise InputError("gear.k_double_n_m must be >= k_single_n_m")
        object.__setattr__(self, "time_varying", bool(self.time_varying))
        if self.tvms not in ("ramped", "rectangular"):
            raise InputError(f"gear.tvms must be 'ramped' or 'rectangular', got {self.tvms!r}")
        for k in ("ramp_in_cycles", "ramp_out_cycles"):
            v = getattr(self, k)
            if v is not None:
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    raise InputError(f"gear.{k} must be a number of mesh cycles or absent, got {v!r}")
                check_range(f"gear.{k}", v, 0.0, 0.25, unit="mesh cycles")


@dataclass(frozen=True)
class Contact(_Section):
    """Wheel–rail contact (docs/model.md §2.2, §2.3). ``tread`` is ``"worn"`` (LM) or ``"conical"``."""

    tread: str = "worn"
    youngs_modulus_pa: float = 2.1e11
    poisson_ratio: float = 0.3
    adhesion: float = 0.30
    rail_crown_radius_m: float = 0.30
    _name = "contact"
    _limits = {"youngs_modulus_pa": (1e10, 1e12), "poisson_ratio": (0.0, 0.5), "adhesion": (0.01, 1.0),
               "rail_crown_radius_m": (0.05, 5.0)}

    def __post_init__(self):
        super().__post_init__()
        if self.tread not in ("worn", "conical"):
            raise InputError(f"contact.tread must be 'worn' or 'conical', got {self.tread!r}")


@dataclass(frozen=True)
class Track(_Section):
    """Ballasted track, *per rail / per rail seat* values (docs/model.md §2.7, §6; Z04/Z09).

    The planar model uses one equivalent beam: EI, m, pads, ballast and subgrade doubled; the sleeper mass
    is the half-sleeper mass per rail seat, doubled too. ``elements_per_bay`` Hermite elements per sleeper
    bay; ``window_m`` of track beyond the outer wheels is integrated (docs/locomotive.md).
    """

    rail_youngs_modulus_pa: float = 2.059e11
    rail_inertia_m4: float = 3.217e-5
    rail_mass_kg_m: float = 60.64
    pad_stiffness_n_m: float = 6.5e7
    pad_damping_ns_m: float = 7.5e4
    sleeper_spacing_m: float = 0.6
    half_sleeper_mass_kg: float = 125.5
    ballast_mass_kg: float = 531.4
    ballast_stiffness_n_m: float = 1.3775e8
    ballast_damping_ns_m: float = 5.88e4
    subgrade_stiffness_n_m: float = 7.75e7
    subgrade_damping_ns_m: float = 3.115e4
    ballast_shear_stiffness_n_m: float = 7.8e7
    ballast_shear_damping_ns_m: float = 8.0e4
    elements_per_bay: int = 2
    window_m: float = 10.0
    margin_m: float = 5.0
    _name = "track"
    _limits = {"rail_youngs_modulus_pa": (1e10, 1e12), "rail_inertia_m4": (1e-7, 1e-3),
               "rail_mass_kg_m": (10, 200), "pad_stiffness_n_m": (1e6, 1e10), "pad_damping_ns_m": (0, 1e7),
               "sleeper_spacing_m": (0.3, 1.5), "half_sleeper_mass_kg": (10, 1e3), "ballast_mass_kg": (10, 5e3),
               "ballast_stiffness_n_m": (1e6, 1e10), "ballast_damping_ns_m": (0, 1e7),
               "subgrade_stiffness_n_m": (1e6, 1e10), "subgrade_damping_ns_m": (0, 1e7),
               "ballast_shear_stiffness_n_m": (0, 1e10), "ballast_shear_damping_ns_m": (0, 1e7),
               "elements_per_bay": (1, 8), "window_m": (3.0, 200.0), "margin_m": (1.0, 100.0)}

    def __post_init__(self):
        super().__post_init__()
        if int(self.elements_per_bay) != self.elements_per_bay:
            raise InputError(f"track.elements_per_bay must be an integer, got {self.elements_per_bay!r}")
        object.__setattr__(self, "elements_per_bay", int(self.elements_per_bay))


@dataclass(frozen=True)
class Irregularity(_Section):
    """Vertical track irregularity (docs/model.md §4.1). ``track_class``: see
    :data:`simulator.models.track.TRACK_CLASSES`.

    The profile is zero up to the front wheel's start position and fades in linearly over
    ``fade_length_m`` (6 m ≈ 10 % of the default 3 s run at 80 km/h, docs/model.md §4.1), fixed in metres so that
    runs of different length see the same track.
    """

    track_class: str = "fra-5"
    wavelength_min_m: float = 1.0
    wavelength_max_m: float = 80.0
    n_frequencies: int = 2000
    fade_length_m: float = 6.0
    table_spacing_m: float = 0.025
    _name = "irregularity"
    _limits = {"wavelength_min_m": (0.05, 100.0), "wavelength_max_m": (0.1, 1000.0),
               "n_frequencies": (16, 100000), "fade_length_m": (0.0, 1000.0), "table_spacing_m": (0.001, 0.5)}

    def __post_init__(self):
        super().__post_init__()
        from racewave.simulator.models.track import TRACK_CLASSES

        if self.track_class not in TRACK_CLASSES:
            raise InputError(f"irregularity.track_class must be one of {list(TRACK_CLASSES)}, got "
                             f"{self.track_class!r}")
        if self.wavelength_max_m <= self.wavelength_min_m:
            raise InputError("irregularity.wavelength_max_m must exceed wavelength_min_m")
        object.__setattr__(self, "n_frequencies", int(self.n_frequencies))


@dataclass(frozen=True)
class Waviness(_Section):
    """Waviness of the DE bearing of motor 1 (docs/model.md §3.4, §4.3). Edge units (µm)."""

    race: str = "none"
    wavenumber: int = 0
    amplitude_um: float = 0.0
    _name = "waviness"
    _limits = {"wavenumber": (0, 500), "amplitude_um": (0.0, 50.0)}

    def __post_init__(self):
        super().__post_init__()
        if self.race not in ("none", "inner", "outer"):
            raise InputError(f"waviness.race must be none, inner or outer, got {self.race!r}")
        if int(self.wavenumber) != self.wavenumber:
            raise InputError(f"waviness.wavenumber must be an integer, got {self.wavenumber!r}")
        object.__setattr__(self, "wavenumber", int(self.wavenumber))


#: DE bearing integrators (simulator.core.bearing.SCHEME_*): linearly implicit ROS2 sub-steps (default) or
#: classical RK4 sub-steps sized by the traction stability estimate (the reference)
BEARING_SCHEMES = {"rk4": 0, "semi-implicit": 1}


@dataclass(frozen=True)
class Numerics(_Section):
    """Integration and output (docs/model.md §5.2, §5.5).

    ``de_bearing``: ``"detailed"`` (roller model of docs/model.md §3, default) or ``"lumped"`` (docs/model.md §2.9, for
    comparison/speed). ``bearing_scheme``: ``"semi-implicit"`` (default; ``ceil(dt/dt_bearing)`` linearly
    implicit ROS2 sub-steps per macro step, the traction linearised per roller, docs/locomotive.md deviation 4)
    or ``"rk4"`` (the reference of docs/model.md §5.3: ``max(ceil(dt/dt_bearing), ceil(dt λ/ρ))`` RK4 sub-steps
    with λ the bearing's own stiffness estimate and ρ = ``stiff_rho``).
    """

    dt_s: float = 1.0e-5
    dt_bearing_s: float = 1.0e-5
    stiff_rho: float = 1.5
    bearing_scheme: str = "semi-implicit"
    output_rate_hz: float = 20000.0
    fir_taps_per_factor: int = 20
    de_bearing: str = "detailed"
    de_parallel_damping_ns_m: float = 2.0e3
    chunk_steps: int = 10000
    _name = "numerics"
    _limits = {"dt_s": (1e-7, 1e-4), "dt_bearing_s": (1e-8, 1e-4), "stiff_rho": (0.1, 2.7),
               "output_rate_hz": (100.0, 1e6), "fir_taps_per_factor": (4, 200),
               "de_parallel_damping_ns_m": (0.0, 1e7), "chunk_steps": (100, 10**7)}

    def __post_init__(self):
        super().__post_init__()
        if int(self.fir_taps_per_factor) % 2:
            raise InputError(f"numerics.fir_taps_per_factor must be even, got {self.fir_taps_per_factor!r}")
        if self.bearing_scheme not in BEARING_SCHEMES:
            raise InputError(f"numerics.bearing_scheme must be 'semi-implicit' or 'rk4', got {self.bearing_scheme!r}")
        if self.de_bearing not in ("detailed", "lumped"):
            raise InputError(f"numerics.de_bearing must be 'detailed' or 'lumped', got {self.de_bearing!r}")
        q = 1.0 / (self.dt_s * self.output_rate_hz)
        if abs(q - round(q)) > 1e-6 or round(q) < 1:
            raise InputError(f"numerics: 1/(dt_s*output_rate_hz) must be an integer, got {q:g}")
        if self.dt_bearing_s > self.dt_s:
            raise InputError("numerics.dt_bearing_s must not exceed dt_s")


@dataclass(frozen=True)
class Seat(_Section):
    """The DE bearing seat of motor 1: the end-shield hub the outer ring sits in (docs/locomotive.md, "Sensor
    point and seat").

    With ``enabled`` the outer ring is a body of ``mass_kg`` (x, z) on a spring of ``stiffness_n_m`` to the
    housing point at the DE station, in series with the bearing; its damping is a loss factor ``loss_factor``
    (hysteretic, frequency-independent over ``band_low_hz``–``band_high_hz``), realised causally by Maxwell
    elements (spring in series with a dashpot) in parallel, ``elements_per_decade`` per decade of relaxation
    frequency (:func:`simulator.models.locomotive.seat.loss_factor_ladder`). ``enabled = false`` seats the
    bearing rigidly in the housing (the model of docs/model.md §1.2).
    Values [E]: stiffness 3e9 N/m, about the bearing's own radial stiffness at the 75 kN DE load (in-plane
    stiffness of a steel end-shield hub with its bearing cartridge and fits); mass 10 kg (the outer ring,
    ≈ 2.2 kg for a 170 mm outside diameter and 45 mm width, plus the end shield's bearing bore ring,
    ≈ 7 kg for 200/145 mm and 60 mm of steel); loss factor 0.02 — cast iron's material loss factor is of
    order 1e-2 and steel's 1e-3, and in assembled structures the bolted and press-fitted joints dominate and
    add to it. The seat's own mode is then ≈ 4 kHz, above the paper's 2–3.5 kHz band. The acceleration of
    this body is the channel ``de_seat_acc_*``. Off by default (docs/locomotive.md, "Sensor point and seat":
    the preset ``hx-locomotive-5dof`` turns it on with the 5-DOF housing).
    """

    enabled: bool = False
    stiffness_n_m: float = 3.0e9
    mass_kg: float = 10.0
    loss_factor: float = 0.02
    band_low_hz: float = 10.0
    band_high_hz: float = 10000.0
    elements_per_decade: int = 2
    _name = "seat"
    _limits = {"stiffness_n_m": (1e7, 1e12), "mass_kg": (0.5, 500.0), "loss_factor": (0.0, 0.5),
               "band_low_hz": (0.1, 1e4), "band_high_hz": (10.0, 1e5), "elements_per_decade": (1, 4)}

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "enabled", bool(self.enabled))
        if int(self.elements_per_decade) != self.elements_per_decade:
            raise InputError(f"seat.elements_per_decade must be an integer, got {self.elements_per_decade!r}")
        object.__setattr__(self, "elements_per_decade", int(self.elements_per_decade))
        if self.band_high_hz <= 10.0 * self.band_low_hz:
            raise InputError(f"seat.band_high_hz must exceed 10 x band_low_hz, got {self.band_low_hz:g}-"
                             f"{self.band_high_hz:g} Hz")


@dataclass(frozen=True)
class LumpedBearings(_Section):
    """Lumped kinematic bearings of docs/model.md §2.9 (all motor bearings except the detailed DE of motor 1)."""

    damping_ns_m: float = 2.0e3
    _name = "lumped_bearings"
    _limits = {"damping_ns_m": (0.0, 1e7)}


#: TOML table name -> section class
SECTIONS = {
    "operation": Operation, "bodies": Bodies, "layout": Layout, "suspension": Suspension, "gear": Gear,
    "contact": Contact, "track": Track, "irregularity": Irregularity, "waviness": Waviness,
    "numerics": Numerics, "lumped_bearings": LumpedBearings, "seat": Seat,
}
