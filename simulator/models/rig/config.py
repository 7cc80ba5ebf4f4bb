"""The frozen, validated bearing-rig configuration :class:`RigModel` (SI units; the physics in the package
docstring of :mod:`simulator.models.rig`), its kernel parameter array (``RigModel.pack``) and the edge-unit
options of the CLI and the recipes (:func:`rig_options`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from racewave.diagnostics.errors import InputError, check_range
from racewave.diagnostics.kinematics import bearing_frequencies
from racewave.simulator.models.bearing import BearingModel

#: least compute (macro-step) rate of the automatic step choice [Hz]
MIN_COMPUTE_RATE_HZ = 40000.0
#: macro steps across the shortest passage of an element over a localized defect (automatic step choice,
#: docs/faults.md §2: the impact at the exit edge lasts a fraction of the passage)
STEPS_PER_DEFECT = 8
#: highest compute rate of the automatic step choice [Hz]
MAX_COMPUTE_RATE_HZ = 2.0e6


@dataclass(frozen=True)
class RigModel:
    """Frozen, validated bearing-rig configuration (SI units; the package docstring for the physics).

    Parameters
    ----------
    bearing : BearingModel
        The detailed DE bearing (geometry, contact, traction, cage, waviness).
    shaft_hz : float
        Shaft speed [Hz] (default 29.524 Hz, the paper's 80 km/h operating point, docs/model.md §7.1).
    radial_load_n : float
        Constant radial force on the rotor ``P`` [N] (rotor weight included), shared by DE and NDE bearings.
    load_angle_deg : float
        Direction of ``P`` from +z (down) toward +x [deg].
    unbalance_eccentricity_m : float
        Mass eccentricity ``e_u`` of the rotor [m] (0 = no unbalance; 13.5 µm is ISO 1940 G2.5 at 29.5 Hz); up to
        0.05 m, as the equivalent eccentricity of any rotating load at shaft rate (an overhung coupling's or the
        driven machine's unbalance, a bent shaft).
    misalignment_force_n : float
        Amplitude ``F_m`` of the 2× misalignment force on the rotor [N] (0 = aligned; module docstring).
    rotor_mass_kg, rotor_inertia_kg_m2 : float
        Rotor mass [kg] and polar inertia [kg·m²] (docs/model.md §6: 700 kg, 15 kg·m²).
    drive_stiffness_nm_rad, drive_damping_nms_rad : float
        Torsional coupling to the constant-speed drive [N·m/rad], [N·m·s/rad].
    housing : {"springs", "fixed"}
        Housing on springs (rigid body x, z, pitch) or fixed.
    housing_mass_kg, housing_inertia_kg_m2 : float
        Housing mass [kg] and pitch inertia [kg·m²].
    housing_stiffness_n_m, housing_damping_ns_m : float
        Mount stiffness [N/m] and damping [N·s/m], same in x and z.
    housing_pitch_stiffness_nm_rad, housing_pitch_damping_nms_rad : float
        Mount pitch stiffness [N·m/rad] and damping [N·m·s/rad].
    support_damping_ns_m : float
        Viscous damper between rotor and housing in parallel with the bearings [N·s/m] (oil film and
        structure; rig choice, 0 allowed). The default 6e4 N·s/m gives the rotor–bearing mode (≈ 490 Hz at
        10 kN) a damping ratio of about 2 %, typical of oil-lubricated rolling-bearing supports.
    duration_s : float
        Stored duration [s] after the transient.
    transient_s : float
        Simulated time discarded at the start [s].
    macro_step_s : float or None
        Macro step Δt [s]; ``1/Δt`` must be an integer multiple of ``output_rate_hz``. ``None`` (default)
        picks ``Δt = 1/(k f_out)`` with the smallest integer ``k`` giving a compute rate ≥ 40 kHz
        (2.5e-5 s at 20 kHz; justified by the convergence check in ``benchmarks/bearing_rig.py``) and at
        least :data:`STEPS_PER_DEFECT` steps across the shortest passage over a localized defect
        (docs/faults.md §2); :func:`rig_options` keeps an automatic step automatic.
    min_substeps : int
        Least RK4 sub-steps per macro step (≥ 1).
    stiff_target : float
        Target ``h λ`` of the automatic RK4 sub-step count, in (0, 2.5].
    bearing_scheme : {"rk4", "semi-implicit"}
        Integrator of the bearing states: classical RK4 sub-steps sized by the traction stability estimate,
        or one (``min_substeps``) linearly implicit ROS2 sub-step per macro step
        (:func:`simulator.core.bearing.advance_bearing_semi`).
    output_rate_hz : float
        Output sampling rate [Hz] (default 20 kHz, docs/model.md §5.5).
    roller_loads : {"all", "first", "none"}
        Which roller contact loads to store.
    seed : int
        Recorded with the run; the rig itself draws no random numbers (the waviness phase is ``σ_0``).
    """

    bearing: BearingModel = field(default_factory=BearingModel)
    shaft_hz: float = 29.524
    radial_load_n: float = 10.0e3
    load_angle_deg: float = 0.0
    unbalance_eccentricity_m: float = 0.0
    misalignment_force_n: float = 0.0
    rotor_mass_kg: float = 700.0
    rotor_inertia_kg_m2: float = 15.0
    drive_stiffness_nm_rad: float = 1.0e4
    drive_damping_nms_rad: float = 550.0
    housing: str = "springs"
    housing_mass_kg: float = 2100.0
    housing_inertia_kg_m2: float = 250.0
    housing_stiffness_n_m: float = 1.0e9
    housing_damping_ns_m: float = 2.0e4
    housing_pitch_stiffness_nm_rad: float = 1.0e7
    housing_pitch_damping_nms_rad: float = 2.0e4
    support_damping_ns_m: float = 6.0e4
    duration_s: float = 1.0
    transient_s: float = 0.2
    macro_step_s: float | None = None
    min_substeps: int = 1
    stiff_target: float = 1.5
    bearing_scheme: str = "semi-implicit"
    output_rate_hz: float = 20000.0
    roller_loads: str = "all"
    seed: int = 0

    def __post_init__(self):
        if isinstance(self.bearing, dict):
            object.__setattr__(self, "bearing", BearingModel.from_dict(self.bearing))
        if not isinstance(self.bearing, BearingModel):
            raise InputError(f"bearing must be a BearingModel, got {type(self.bearing).__name__}")
        check_range("shaft_hz", self.shaft_hz, 0.5, 500.0, unit="Hz")
        check_range("radial_load_n", self.radial_load_n, 0.0, 5e5, unit="N")
        check_range("load_angle_deg", self.load_angle_deg, -360.0, 360.0, unit="deg")
        check_range("unbalance_eccentricity_m", self.unbalance_eccentricity_m, 0.0, 0.05, unit="m")
        check_range("misalignment_force_n", self.misalignment_force_n, 0.0, 5e5, unit="N")
        check_range("rotor_mass_kg", self.rotor_mass_kg, 0.0, 1e5, low_open=True, unit="kg")
        check_range("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2, 0.0, 1e4, low_open=True, unit="kg m^2")
        check_range("drive_stiffness_nm_rad", self.drive_stiffness_nm_rad, 0.0, 1e9, unit="N m/rad")
        check_range("drive_damping_nms_rad", self.drive_damping_nms_rad, 0.0, 1e7, unit="N m s/rad")
        if self.housing not in ("springs", "fixed"):
            raise InputError(f"housing must be 'springs' or 'fixed', got {self.housing!r}")
        check_range("housing_mass_kg", self.housing_mass_kg, 0.0, 1e6, low_open=True, unit="kg")
        check_range("housing_inertia_kg_m2", self.housing_inertia_kg_m2, 0.0, 1e6, low_open=True, unit="kg m^2")
        check_range("housing_stiffness_n_m", self.housing_stiffness_n_m, 0.0, 1e12, low_open=True, unit="N/m")
        check_range("housing_damping_ns_m", self.housing_damping_ns_m, 0.0, 1e8, unit="N s/m")
        check_range("housing_pitch_stiffness_nm_rad", self.housing_pitch_stiffness_nm_rad, 0.0, 1e12,
                    low_open=True, unit="N m/rad")
        check_range("housing_pitch_damping_nms_rad", self.housing_pitch_damping_nms_rad, 0.0, 1e8, unit="N m s/rad")
        check_range("support_damping_ns_m", self.support_damping_ns_m, 0.0, 1e7, unit="N s/m")
        check_range("duration_s", self.duration_s, 0.0, 600.0, low_open=True, unit="s")
        check_range("transient_s", self.transient_s, 0.0, 60.0, unit="s")
        check_range("output_rate_hz", self.output_rate_hz, 100.0, 1e6, unit="Hz")
        if self.macro_step_s is None:
            object.__setattr__(self, "macro_step_s", self.auto_macro_step_s())
        check_range("macro_step_s", self.macro_step_s, 1e-7, 1e-3, unit="s")
        ratio = 1.0 / (self.macro_step_s * self.output_rate_hz)
        if abs(ratio - round(ratio)) > 1e-6 * ratio or round(ratio) < 1:
            raise InputError(
                f"1/macro_step_s must be an integer multiple of output_rate_hz, got {1 / self.macro_step_s:g} Hz "
                f"and {self.output_rate_hz:g} Hz")
        if not isinstance(self.min_substeps, (int, np.integer)) or isinstance(self.min_substeps, bool) \
                or not 1 <= self.min_substeps <= 1000:
            raise InputError(f"min_substeps must be an integer in [1, 1000], got {self.min_substeps!r}")
        check_range("stiff_target", self.stiff_target, 0.0, 2.5, low_open=True)
        if self.bearing_scheme not in ("rk4", "semi-implicit"):
            raise InputError(f"bearing_scheme must be 'rk4' or 'semi-implicit', got {self.bearing_scheme!r}")
        if self.roller_loads not in ("all", "first", "none"):
            raise InputError(f"roller_loads must be 'all', 'first' or 'none', got {self.roller_loads!r}")
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) \
                or not 0 <= self.seed <= np.iinfo(np.int64).max:  # stored as int64 in the HDF5 conditions
            raise InputError(f"seed must be an integer in [0, 2**63 - 1], got {self.seed!r}")
        # resonance check of the explicit outer integrator (docs/model.md §5.2: refuse ω_max Δt > 1)
        w = self.omega_max_estimate()
        if w * self.macro_step_s > 1.0:
            raise InputError(
                f"macro_step_s = {self.macro_step_s:g} s too large for the stiffest outer mode "
                f"(omega_max = {w:.3g} rad/s; need omega_max*dt <= 1, docs/model.md 5.2)")

    # derived ----------------------------------------------------------------------------------------
    @property
    def decimation(self) -> int:
        return int(round(1.0 / (self.macro_step_s * self.output_rate_hz)))

    def auto_macro_step_s(self) -> float:
        """The automatic macro step [s]: ``1/(k f_out)`` with the smallest integer ``k`` that gives a compute rate
        of at least 40 kHz and :data:`STEPS_PER_DEFECT` steps across the shortest defect passage."""
        rate = MIN_COMPUTE_RATE_HZ
        t_pass = self.shortest_defect_passage_s()
        if t_pass is not None:
            rate = max(rate, STEPS_PER_DEFECT / t_pass)
            if rate > MAX_COMPUTE_RATE_HZ:
                raise InputError(f"a defect passage of {t_pass * 1e6:.3g} us needs a compute rate of {rate:.3g} Hz "
                                 f"(> {MAX_COMPUTE_RATE_HZ:g}); widen the defect or lower the speed")
        k = max(1, math.ceil(rate / self.output_rate_hz - 1e-9))
        return 1.0 / (k * self.output_rate_hz)

    def shortest_defect_passage_s(self) -> float | None:
        """Shortest time [s] an element takes to cross one of the localized defects at the kinematic speeds
        (outer race: ``ω_c``, inner race: ``Ω − ω_c``, element: its spin relative to the cage), or ``None``."""
        b = self.bearing
        defects = b.active_defects
        if not defects:
            return None
        f = bearing_frequencies(b.geometry, self.shaft_hz)
        rate = {"outer": 2 * math.pi * f.ftf_hz, "inner": 2 * math.pi * (self.shaft_hz - f.ftf_hz),
                "element": 2 * math.pi * f.bsf_hz}
        radius = {"outer": b.outer_race_radius_m, "inner": b.inner_race_radius_m, "element": b.roller_radius_m}
        return min(d.width_m / radius[d.location] / rate[d.location] for d in defects)

    def omega_max_estimate(self) -> float:
        """Estimate of the fastest outer mode [rad/s] from the tangent bearing stiffness at 3× the Stribeck load."""
        b = self.bearing
        z = b.n_rollers
        stribeck = 4.37 if b.is_ball else 4.08   # Q_max Z / F_r at zero clearance (point / line contact)
        q_max = 3.0 * stribeck * max(self.radial_load_n, 1e3) / z  # generous: dynamic overload
        n = b.exponent
        delta = (q_max / b.k_equivalent) ** (1.0 / n)
        k_roller = n * b.k_equivalent * delta ** (n - 1.0)
        k_bearing = 0.5 * z * k_roller  # load-zone rollers in parallel, two bearings
        m_red = self.rotor_mass_kg if self.housing == "fixed" else \
            self.rotor_mass_kg * self.housing_mass_kg / (self.rotor_mass_kg + self.housing_mass_kg)
        return math.sqrt(2.0 * k_bearing / m_red)

    def replace(self, **changes) -> "RigModel":
        return replace(self, **changes)

    def to_dict(self) -> dict:
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["bearing"] = self.bearing.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "RigModel":
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"unknown rig keys {unknown}; allowed: {sorted(known)}")
        data = dict(data)
        if "bearing" in data and isinstance(data["bearing"], dict):
            data["bearing"] = BearingModel.from_dict(data["bearing"])
        return cls(**data)

    def pack(self) -> np.ndarray:
        """Rig parameter array ``gpar`` (layout ``G_*`` of :mod:`simulator.core.rig`).

        Packing is the first step of every rig run, so the numba cache check of :mod:`simulator.core.jit`
        runs here (once per process) before any rig kernel.
        """
        from racewave.simulator.core import bearing as cb
        from racewave.simulator.core import rig as kr
        from racewave.simulator.core.jit import refresh_stale_caches

        refresh_stale_caches()

        g = np.zeros(kr.N_GPAR)
        g[kr.G_M_ROTOR] = self.rotor_mass_kg
        g[kr.G_I_ROTOR] = self.rotor_inertia_kg_m2
        g[kr.G_M_HOUSING] = self.housing_mass_kg
        g[kr.G_J_HOUSING] = self.housing_inertia_kg_m2
        g[kr.G_K_HX] = g[kr.G_K_HZ] = self.housing_stiffness_n_m
        g[kr.G_C_HX] = g[kr.G_C_HZ] = self.housing_damping_ns_m
        g[kr.G_K_HB] = self.housing_pitch_stiffness_nm_rad
        g[kr.G_C_HB] = self.housing_pitch_damping_nms_rad
        g[kr.G_HOUSING_FIXED] = 1.0 if self.housing == "fixed" else 0.0
        ang = math.radians(self.load_angle_deg)
        g[kr.G_LOAD_X] = self.radial_load_n * math.sin(ang)
        g[kr.G_LOAD_Z] = self.radial_load_n * math.cos(ang)
        g[kr.G_UNBALANCE] = self.rotor_mass_kg * self.unbalance_eccentricity_m
        g[kr.G_MISALIGN] = self.misalignment_force_n
        g[kr.G_K_DRIVE] = self.drive_stiffness_nm_rad
        g[kr.G_C_DRIVE] = self.drive_damping_nms_rad
        g[kr.G_OMEGA] = 2.0 * math.pi * self.shaft_hz
        g[kr.G_C_DE] = self.support_damping_ns_m
        g[kr.G_RHO] = self.stiff_target
        g[kr.G_X_LIMIT] = 1e-3 + 20.0 * abs(self.bearing.clearance)
        g[kr.G_DT] = self.macro_step_s
        g[kr.G_SCHEME] = float(cb.SCHEME_SEMI if self.bearing_scheme == "semi-implicit" else cb.SCHEME_RK4)
        return g


def rig_options(base: RigModel | None = None, *, race=None, wavenumber=None, amplitude_um=None, shaft_hz=None,
                load_kn=None, duration_s=None, seed=None, spectrum_rms_um=None, spectrum_decay=None,
                spectrum_orders=None, defect=None, defect_width_mm=None, defect_depth_um=None, defect_angle_deg=None,
                defect_element=None, bearing_name=None, unbalance_um=None, misalignment_n=None,
                **fields_) -> RigModel:
    """A :class:`RigModel` from edge-unit options (µm, kN, mm, deg) as the CLI and the recipes speak them, plus
    any RigModel or BearingModel field. The fault options (``spectrum_*``, ``defect*``, ``bearing_name``; a
    string ``bearing`` is taken as ``bearing_name``) are those of :func:`simulator.models.faults.fault_changes`;
    a sampled spectrum's phases come from ``seed``. ``unbalance_um`` is the rotor's mass eccentricity [µm] and
    ``misalignment_n`` the 2× misalignment force [N] (the rotating-load options of the recipes)."""
    from racewave.simulator.models.faults import fault_changes

    rig = base if base is not None else RigModel()
    if isinstance(fields_.get("bearing"), str):
        bearing_name = fields_.pop("bearing")
    bearing_changes = {}
    if race is not None:
        bearing_changes["race"] = race
    if wavenumber is not None:
        bearing_changes["wavenumber"] = wavenumber
    if amplitude_um is not None:
        amp = float(amplitude_um)
        if not amp == amp or amp < 0 or amp > 1e6 * 50e-6:
            raise InputError(f"amplitude_um must be in [0, 50] um, got {amplitude_um!r}")
        bearing_changes["wave_amplitude_m"] = amp * 1e-6
    bearing_keys = {f.name for f in fields(BearingModel)}
    for k in list(fields_):
        if k in bearing_keys and k not in {f.name for f in fields(RigModel)}:
            bearing_changes[k] = fields_.pop(k)
    seed_eff = seed if seed is not None else fields_.get("seed", rig.seed)
    bearing_changes.update(fault_changes(
        rig.bearing, race=race, seed=seed_eff, spectrum_rms_um=spectrum_rms_um, spectrum_decay=spectrum_decay,
        spectrum_orders=spectrum_orders, defect=defect, defect_width_mm=defect_width_mm,
        defect_depth_um=defect_depth_um, defect_angle_deg=defect_angle_deg, defect_element=defect_element,
        bearing_name=bearing_name))
    changes = dict(fields_)
    if bearing_changes:
        changes["bearing"] = rig.bearing.replace(**bearing_changes)
    if shaft_hz is not None:
        changes["shaft_hz"] = shaft_hz
    if load_kn is not None:
        load = float(load_kn)
        if not load == load or load < 0 or load > 500:
            raise InputError(f"load_kn must be in [0, 500] kN, got {load_kn!r}")
        changes["radial_load_n"] = load * 1e3
    if duration_s is not None:
        changes["duration_s"] = duration_s
    if unbalance_um is not None:
        changes["unbalance_eccentricity_m"] = float(check_range("unbalance_um", unbalance_um, 0.0, 50000.0,
                                                                unit="um")) * 1e-6
    if misalignment_n is not None:
        changes["misalignment_force_n"] = float(check_range("misalignment_n", misalignment_n, 0.0, 5e5, unit="N"))
    if seed is not None:
        changes["seed"] = seed
    unknown = sorted(set(changes) - {f.name for f in fields(RigModel)})
    if unknown:
        raise InputError(f"unknown rig options {unknown}")
    # the seed of the random slip (fault_changes) does not change the step
    moves_step = set(changes) - {"bearing"} or set(bearing_changes) - {"slip_seed"}
    if moves_step and "macro_step_s" not in changes and rig.macro_step_s == rig.auto_macro_step_s():
        changes["macro_step_s"] = None   # an automatic step stays automatic for the new configuration
    return rig.replace(**changes) if changes else rig



def _resolve(config) -> RigModel:
    if config is None:
        return RigModel()
    if isinstance(config, RigModel):
        return config
    if isinstance(config, dict):
        return RigModel.from_dict(config)
    raise InputError(f"config must be a RigModel or a dict, got {type(config).__name__}")
