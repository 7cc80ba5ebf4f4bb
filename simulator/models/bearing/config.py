"""The frozen configuration :class:`BearingModel` (docs/model.md §3, §6): its fields in SI units, defaults,
derived quantities (radii, masses, contact coefficients, effective waviness) and the dict round trip;
validation in :mod:`simulator.models.bearing.checks`, packing in :mod:`simulator.models.bearing.pack`.
Defaults and sources: the package docstring of :mod:`simulator.models.bearing`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from racewave.diagnostics.errors import InputError
from racewave.diagnostics.kinematics import CATALOGUE, BearingGeometry
from racewave.simulator.core.bearing import state_size
from racewave.simulator.models.bearing.checks import check_model
from racewave.simulator.models.faults import WavinessSpectrum
from racewave.simulator.models.hertz import ball_race_radii, effective_modulus, point_contact

#: load–deflection exponent of a line contact, P-Eq.(1) [-]
LOAD_EXPONENT = 10.0 / 9.0
#: load–deflection exponent of a Hertz point contact (balls, docs/faults.md §4) [-]
POINT_EXPONENT = 1.5
#: groove conformity r/d of a ball bearing whose geometry does not state one (Harris & Kotzalas 2007: typical
#: deep-groove values 0.515–0.53) [-]
DEFAULT_CONFORMITY = 0.52

#: the paper emulation (docs/locomotive.md, "Two stiffness-excitation modes"): the contact-stiffness excitation
#: of P-Eqs.(18)–(21) read literally — the radius of the curvature of the wave alone as the race radius —
#: with the cap at 1000 m (the formula, not racewave's physics; the default is the signed curvature)
PAPER_EMULATION = {"stiffness_excitation": "literal", "wave_radius_cap_m": 1000.0}


def palmgren_coefficient(length_m: float) -> float:
    """Palmgren line-contact coefficient ``K = 8.06e10 · l^{8/9}`` [N/m^{10/9}] for roller length ``l`` [m].

    From ``δ[mm] = 3.84e−5 Q^{0.9}/l^{0.8}`` (N, mm; Harris & Kotzalas 2007), docs/model.md §3.3.
    """
    return 8.06e10 * length_m ** (8.0 / 9.0)


def series_coefficient(k_in: float, k_ou: float, n: float = LOAD_EXPONENT) -> float:
    """Equivalent coefficient of two contacts in series ``[K_in^{−1/n} + K_ou^{−1/n}]^{−n}`` (corrected P-Eq.(2))."""
    return (k_in ** (-1.0 / n) + k_ou ** (-1.0 / n)) ** (-n)


@dataclass(frozen=True)
class BearingModel:
    """Detailed roller-bearing configuration (SI units; defaults and sources in the package docstring).

    Parameters
    ----------
    geometry : BearingGeometry or str
        Roller-bearing geometry with race radii and contact length (catalogue name or object).
    clearance_m : float or None
        Clearance parameter ``e`` of P-Eq.(1) [m] (``−e/2`` per contact); ``None`` takes the geometry's.
        Negative values model a uniform interference preload (docs/model.md §7.5 T6 uniform-preload variant);
        allowed range [−50, 1000] µm.
    youngs_modulus_pa, poisson_ratio, density_kg_m3 : float
        Roller and race material (same for both) [Pa], [-], [kg/m³].
    k_inner, k_outer : float or None
        Power-law coefficients of the two contacts [N/m^{10/9}]; ``None`` = Palmgren (docs/model.md §3.3).
    traction_a, traction_b, traction_c, traction_d : float
        Traction curve of P-Eq.(5) [-, s/m, s/m, -]; ``a = −d`` is required so that μ(0) = 0 (docs/model.md §3.6).
    cage_pocket_stiffness_n_m, cage_pocket_damping_ns_m : float or None
        Linear pocket stiffness [N/m] and damping [N·s/m] at the pitch radius; the kernels use the angular
        form ``K_rc = k R_m`` [N/rad], ``C_rc = c R_m`` [N·s/rad] (docs/model.md §3.7). ``None`` (default):
        1e7 N/m and 50 N·s/m scaled by the element mass over the paper bearing's roller mass (exactly those values
        for that bearing; the same pocket frequency and damping ratio for any other, docs/faults.md §4).
    cage_friction : float
        Roller–cage friction coefficient μ_c [-] (P-Eq.(7)).
    cage_mass_kg : float or None
        Cage mass [kg]; ``I_c = m R_m²``. ``None`` (default): 0.8 kg scaled by the elements' total mass over the
        paper bearing's (docs/faults.md §4).
    pocket_clearance_m : float
        Total pocket clearance as arc length [m] (0 = the paper's law without clearance; docs/faults.md §6 on
        what a play does to the slip).
    race : {"none", "inner", "outer"}
        Race of the single-order waviness of the paper (docs/model.md §3.4).
    wavenumber : int
        Waviness order ``N_w`` ≥ 0.
    wave_amplitude_m, wave_offset_m : float
        ``Δ_w`` ≥ 0 and ``Δ_0`` of P-Eq.(14) [m]; ``Δ_w + |Δ_0| ≤ MAX_AMPLITUDE_M``.
    wave_phase_rad : float
        ``σ_0`` of P-Eq.(14) [rad].
    stiffness_excitation : {"signed", "literal", "off"} or None
        Contact-stiffness excitation of docs/model.md §3.5 (signed curvature; the paper's printed formula; none).
        ``None`` (default): ``"signed"`` for rollers, ``"off"`` for balls (the formula is the line contact's,
        docs/faults.md §4).
    inner_waviness, outer_waviness : WavinessSpectrum, dict or None
        Waviness spectrum of each race (docs/faults.md §1), on top of the single order of ``race``.
    defects : tuple of LocalizedDefect (or dicts)
        Localized defects (docs/faults.md §2).
    random_slip : float
        Random slip of the rolling elements at a localized defect (docs/faults.md §2.1) [-]: the RMS fluctuation of
        the interval between two consecutive elements' impacts at a race defect, as a fraction of its mean; each
        element's orbit angle wanders about its place with an RMS of ``random_slip/√2`` of the pitch ``2π/Z``.
        Default 0.01 (real bearings: 1–2 %, Randall & Antoni 2011); 0 = the deterministic slip of the dynamics
        alone. Acts on the defects only (a healthy or wavy bearing is unchanged).
    slip_bandwidth : float
        Highest frequency of the wander [cycles per cage revolution] (flat spectrum up to it; default 1: an
        element's place is reset once per passage of the load zone, docs/faults.md §2.1).
    slip_revolutions : int
        Span of the wander's periodic table [cage revolutions] (power of two, default 256); a longer run repeats it.
    slip_seed : int or None
        Seed of the wander (its own stream, :func:`simulator.models.faults.slip_rng`). ``None`` (default): the
        run's seed, which the rig and the locomotive write here (``fault_changes``; 0 when there is none).
    inner_conformity, outer_conformity : float or None
        Groove conformity ``r/d`` of a ball bearing (``None``: the geometry's, else :data:`DEFAULT_CONFORMITY`).
    gravity_m_s2 : float
        Gravity on the rollers along +z [m/s²] (P-Eq.(10)).
    centrifugal : bool
        Include ``M_r σ̇² R_m`` in the outer contact load (P-Eq.(1)).
    lumped_damping_ns_m : float
        Viscous damping ``c_b`` of the lumped bearing law (docs/model.md §2.9) [N·s/m].
    load_floor_n : float
        Floor of the lagged load in the stiffness ratio [N] (docs/model.md §3.5 item 4).
    wave_radius_cap_m : float
        Cap of the literal-mode wave radius ``R_w`` [m] (docs/model.md §3.5). An emulation parameter: at 1 m
        (the default) it is active at every angle for N_w = 17, 4 µm and the literal mode is a constant
        stiffness change; :data:`PAPER_EMULATION` uses 1000 m, where the wave-only radius's blow-up twice per
        wave (the paper's formula) is kept.
    rib_stiffness_n_m : float
        Roller–rib lateral contact stiffness ``K_ry`` [N/m] of the optional lateral kernels (P-Eq.(8));
        the paper gives no value, 1e8 N/m is an engineering estimate [VERIFY].
    """

    geometry: BearingGeometry = field(default_factory=lambda: CATALOGUE["hx-traction-motor-de"])
    clearance_m: float | None = None
    youngs_modulus_pa: float = 2.08e11
    poisson_ratio: float = 0.3
    density_kg_m3: float = 7850.0
    k_inner: float | None = None
    k_outer: float | None = None
    traction_a: float = -0.03
    traction_b: float = 0.3
    traction_c: float = 2.0
    traction_d: float = 0.03
    cage_pocket_stiffness_n_m: float | None = None
    cage_pocket_damping_ns_m: float | None = None
    cage_friction: float = 0.1
    cage_mass_kg: float | None = None
    pocket_clearance_m: float = 0.0
    race: str = "none"
    wavenumber: int = 0
    wave_amplitude_m: float = 0.0
    wave_offset_m: float = 0.0
    wave_phase_rad: float = 0.0
    stiffness_excitation: str | None = None
    gravity_m_s2: float = 9.81
    centrifugal: bool = True
    lumped_damping_ns_m: float = 2.0e3
    load_floor_n: float = 100.0
    wave_radius_cap_m: float = 1.0
    rib_stiffness_n_m: float = 1.0e8
    inner_waviness: WavinessSpectrum | None = None
    outer_waviness: WavinessSpectrum | None = None
    defects: tuple = ()
    inner_conformity: float | None = None
    outer_conformity: float | None = None
    random_slip: float = 0.01
    slip_bandwidth: float = 1.0
    slip_revolutions: int = 256
    slip_seed: int | None = None

    def __post_init__(self):
        check_model(self)

    # derived quantities ----------------------------------------------------------------------------
    @property
    def n_rollers(self) -> int:
        return self.geometry.n_elements

    @property
    def is_ball(self) -> bool:
        return self.geometry.element_kind == "ball"

    @property
    def cos_alpha(self) -> float:
        """``cos α`` of the contact angle (1 for rollers)."""
        return math.cos(self.geometry.contact_angle_rad) if self.is_ball else 1.0

    @property
    def inner_race_radius_m(self) -> float:
        """Radius of the inner contact about the bearing axis [m]: the geometry's for rollers,
        ``(d_m − D cos α)/2`` for balls (docs/faults.md §4)."""
        geo = self.geometry
        if geo.element_kind == "ball":
            return 0.5 * (geo.pitch_diameter_m - geo.element_diameter_m * math.cos(geo.contact_angle_rad))
        return geo.inner_race_radius_m

    @property
    def outer_race_radius_m(self) -> float:
        """Radius of the outer contact about the bearing axis [m] (``(d_m + D cos α)/2`` for balls)."""
        geo = self.geometry
        if geo.element_kind == "ball":
            return 0.5 * (geo.pitch_diameter_m + geo.element_diameter_m * math.cos(geo.contact_angle_rad))
        return geo.outer_race_radius_m

    @property
    def exponent(self) -> float:
        """Load–deflection exponent ``n`` of the contact law ``Q = K δ^n`` [-]."""
        return POINT_EXPONENT if self.is_ball else LOAD_EXPONENT

    def conformity(self, race: str) -> float:
        """Groove conformity ``r/d`` of a ball bearing's ``race`` [-]."""
        v = getattr(self, f"{race}_conformity")
        if v is None:
            v = getattr(self.geometry, f"{race}_conformity", None)
        return DEFAULT_CONFORMITY if v is None else float(v)

    def contact_radii(self, race: str) -> tuple[float, float]:
        """Effective radii ``(R_x, R_y)`` [m] of the element–race contact: rolling direction, across it
        (``R_y = inf`` for the line contact)."""
        r = self.roller_radius_m
        if self.is_ball:
            geo = self.geometry
            return ball_race_radii(geo.element_diameter_m, geo.pitch_diameter_m, geo.contact_angle_rad,
                                   self.conformity(race), race)
        if race == "inner":
            return 1.0 / (1.0 / r + 1.0 / self.inner_race_radius_m), math.inf
        return 1.0 / (1.0 / r - 1.0 / self.outer_race_radius_m), math.inf

    def race_spectrum(self, race: str) -> WavinessSpectrum | None:
        """Effective waviness of ``race``: its spectrum plus the single order of ``race`` (same orders add as
        phasors), or ``None``."""
        spec = getattr(self, f"{race}_waviness")
        single = self.race == race and self.wavenumber > 0 and self.wave_amplitude_m > 0
        if not single:
            return spec
        one = WavinessSpectrum.single(self.wavenumber, self.wave_amplitude_m, self.wave_phase_rad)
        if spec is None:
            return one
        orders = list(spec.orders)
        amps = list(spec.amplitudes_m)
        phases = list(spec.phases_rad)
        if self.wavenumber in orders:
            k = orders.index(self.wavenumber)
            z = amps[k] * np.exp(1j * phases[k]) + self.wave_amplitude_m * np.exp(1j * self.wave_phase_rad)
            amps[k], phases[k] = float(abs(z)), float(np.angle(z))
        else:
            orders.append(self.wavenumber)
            amps.append(self.wave_amplitude_m)
            phases.append(self.wave_phase_rad)
        return WavinessSpectrum(tuple(orders), tuple(amps), tuple(phases), source=spec.source + " + single order")

    def _body_radius(self, location: str) -> float:
        if location == "inner":
            return self.inner_race_radius_m
        if location == "outer":
            return self.outer_race_radius_m
        return self.roller_radius_m

    @property
    def wavy(self) -> bool:
        """Any waviness on either race."""
        return self.race_spectrum("inner") is not None or self.race_spectrum("outer") is not None

    @property
    def active_defects(self) -> tuple:
        return tuple(d for d in self.defects if d.active)

    @property
    def roller_radius_m(self) -> float:
        return 0.5 * self.geometry.element_diameter_m

    @property
    def pitch_radius_m(self) -> float:
        return 0.5 * self.geometry.pitch_diameter_m

    @property
    def clearance(self) -> float:
        """Clearance parameter e [m] actually used."""
        if self.clearance_m is not None:
            return float(self.clearance_m)
        return float(self.geometry.radial_clearance_m or 0.0)

    @property
    def roller_mass_kg(self) -> float:
        """``M_r = π R_r² L_c ρ`` [kg] (docs/model.md §3.1); a ball: ``(4/3) π R_r³ ρ``."""
        if self.is_ball:
            return 4.0 / 3.0 * math.pi * self.roller_radius_m ** 3 * self.density_kg_m3
        return math.pi * self.roller_radius_m ** 2 * self.geometry.contact_length_m * self.density_kg_m3

    @property
    def roller_inertia_kg_m2(self) -> float:
        """``I_ry = ½ M_r R_r²`` [kg·m²]; a ball: ``(2/5) M_r R_r²``."""
        return (0.4 if self.is_ball else 0.5) * self.roller_mass_kg * self.roller_radius_m ** 2

    def _default_coefficient(self, race: str) -> float:
        if self.is_ball:
            rx, ry = self.contact_radii(race)
            return point_contact(rx, ry, effective_modulus(self.youngs_modulus_pa, self.poisson_ratio)).coefficient
        return palmgren_coefficient(self.geometry.contact_length_m)

    @property
    def k_inner_effective(self) -> float:
        """Inner-contact coefficient [N/m^n]: given, Palmgren (rollers) or Hertz (balls, docs/faults.md §4)."""
        return self.k_inner if self.k_inner is not None else self._default_coefficient("inner")

    @property
    def k_outer_effective(self) -> float:
        return self.k_outer if self.k_outer is not None else self._default_coefficient("outer")

    @property
    def k_equivalent(self) -> float:
        """``K_e`` [N/m^n] (docs/model.md §3.3)."""
        return series_coefficient(self.k_inner_effective, self.k_outer_effective, self.exponent)

    @property
    def compliance(self) -> float:
        """``C = (1 − ν²)/E`` [1/Pa] of roller and race."""
        return (1.0 - self.poisson_ratio ** 2) / self.youngs_modulus_pa

    # packing ----------------------------------------------------------------------------------------
    def pack(self) -> tuple[np.ndarray, np.ndarray]:
        """Kernel parameter arrays ``(fpar, ipar)`` in the layout of :mod:`simulator.core.bearing`: ``fpar`` is
        ``N_FPAR`` long plus a tail with the waviness tables and defect records (offsets in ``ipar``).

        Every use of the bearing kernels starts here, so the numba cache check of :mod:`simulator.core.jit`
        runs here too (once per process, before any kernel).
        """
        from racewave.simulator.core.jit import refresh_stale_caches
        from racewave.simulator.models.bearing.pack import pack_arrays

        refresh_stale_caches()
        return pack_arrays(self)

    @property
    def state_size(self) -> int:
        return state_size(self.n_rollers)

    def replace(self, **changes) -> "BearingModel":
        return replace(self, **changes)

    # dict round trip ----------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "geometry":
                v = v.name if CATALOGUE.get(v.name) == v else v.to_dict()
            elif f.name in ("inner_waviness", "outer_waviness"):
                if v is None:
                    continue
                v = v.to_dict()
            elif f.name == "defects":
                if not v:
                    continue
                v = [d.to_dict() for d in v]
            elif f.name in ("inner_conformity", "outer_conformity", "slip_seed") and v is None:
                continue
            out[f.name] = v
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "BearingModel":
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"unknown bearing-model keys {unknown}; allowed: {sorted(known)}")
        return cls(**{k: v for k, v in data.items() if v is not None or k in (
            "clearance_m", "k_inner", "k_outer", "stiffness_excitation", "inner_waviness", "outer_waviness",
            "inner_conformity", "outer_conformity", "slip_seed")})
