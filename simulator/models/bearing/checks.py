"""Normalisation and validation of a :class:`BearingModel` (its ``__post_init__``; docs/model.md §3, §6,
docs/faults.md): geometry, fault descriptions, material, traction and cage, waviness, numerics and slip, in
that order. Each step reads the fields in SI units, replaces defaults and edge forms (dicts, whole floats)
by their values on the frozen instance and raises :class:`diagnostics.errors.InputError` with one line
naming the field.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.diagnostics.errors import InputError, check_range
from racewave.diagnostics.kinematics import CATALOGUE, BearingGeometry, get_bearing
from racewave.simulator.models.bearing.pack import RACES, STIFFNESS_MODES
from racewave.simulator.models.faults import LocalizedDefect, WavinessSpectrum, table_points

#: largest accepted waviness amplitude + |offset| [m]: about twice the roller approach of this bearing at the
#: heaviest load of the spec (≈ 27 µm at 75 kN, docs/model.md §7.5 T4); beyond it the waviness is no longer a
#: perturbation of the contact but a different geometry.
MAX_AMPLITUDE_M = 50e-6


def _reference_element_mass() -> float:
    """Roller mass of the paper's bearing (docs/model.md §3.1) with the default steel density [kg]."""
    geo = CATALOGUE["hx-traction-motor-de"]
    return math.pi * (0.5 * geo.element_diameter_m) ** 2 * geo.contact_length_m * 7850.0


def _geometry(value) -> BearingGeometry:
    if isinstance(value, BearingGeometry):
        return value
    if isinstance(value, dict):
        return BearingGeometry.from_dict(value)
    return get_bearing(value)


def check_model(model) -> None:
    """Normalise and validate ``model`` in place (``BearingModel.__post_init__``); the steps in order."""
    _check_geometry(model)
    _normalise_faults(model)
    _check_material_and_cage(model)
    _check_waviness(model)
    _check_numerics_and_slip(model)


def _check_geometry(model) -> None:
    """The geometry object, the roller bearing's race radii and contact angle, the stiffness-excitation default
    and the ball bearing's conformities."""
    geo = _geometry(model.geometry)
    object.__setattr__(model, "geometry", geo)
    ball = geo.element_kind == "ball"
    if not ball:
        if geo.inner_race_radius_m is None or geo.contact_length_m is None:
            raise InputError(f"geometry {geo.name!r} lacks race radii or contact length, needed by the detailed "
                             "roller bearing")
        if geo.contact_angle_rad != 0.0:
            raise InputError(f"geometry {geo.name!r}: a cylindrical roller bearing has contact angle 0, got "
                             f"{geo.contact_angle_deg:g} deg")
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    r_r = 0.5 * geo.element_diameter_m
    if not ball and abs(r_in + 2.0 * r_r - r_ou) > 1e-3 * r_ou:
        raise InputError(
            f"inconsistent radii: need R_in + 2 R_r = R_ou, got {r_in * 1e3:g} + 2*{r_r * 1e3:g} != {r_ou * 1e3:g} mm")
    if model.stiffness_excitation is None:
        object.__setattr__(model, "stiffness_excitation", "off" if ball else "signed")
    if ball and model.stiffness_excitation != "off":
        raise InputError(f"stiffness_excitation {model.stiffness_excitation!r} is the line-contact formula of "
                         f"docs/model.md 3.5; a ball bearing ({geo.name}) takes 'off'")
    for key in ("inner_conformity", "outer_conformity"):
        v = getattr(model, key)
        if v is not None:
            if not ball:
                raise InputError(f"{key} applies to ball bearings only")
            check_range(key, v, 0.5, 1.0, low_open=True, high_open=True)


def _normalise_faults(model) -> None:
    """Waviness spectra and localized defects from their tables; defects that fit on their body."""
    geo = model.geometry
    for key in ("inner_waviness", "outer_waviness"):
        v = getattr(model, key)
        if v is not None and not isinstance(v, WavinessSpectrum):
            object.__setattr__(model, key, WavinessSpectrum.from_dict(v))
    defects = model.defects
    if isinstance(defects, (LocalizedDefect, dict)):
        defects = (defects,)
    try:
        defects = tuple(LocalizedDefect.from_dict(d) for d in defects)
    except TypeError:
        raise InputError(f"defects must be a list of defect tables, got {model.defects!r}") from None
    for d in defects:
        if d.location == "element" and d.element >= geo.n_elements:
            raise InputError(f"defect element {d.element} does not exist: the bearing has {geo.n_elements}")
        if d.width_m >= 0.25 * 2.0 * math.pi * model._body_radius(d.location):
            raise InputError(f"defect width {d.width_m * 1e3:g} mm is more than a quarter of its body's "
                             "circumference")
    object.__setattr__(model, "defects", defects)


def _check_material_and_cage(model) -> None:
    """Clearance, material, contact coefficients, traction curve; the cage defaults scaled from the paper's
    bearing and their ranges."""
    geo = model.geometry
    if model.clearance_m is not None:
        check_range("clearance_m", model.clearance_m, -50e-6, 1e-3, unit="m")
    check_range("youngs_modulus_pa", model.youngs_modulus_pa, 1e9, 1e13, unit="Pa")
    check_range("poisson_ratio", model.poisson_ratio, 0.0, 0.5, high_open=True)
    check_range("density_kg_m3", model.density_kg_m3, 100.0, 3e4, unit="kg/m^3")
    for name in ("k_inner", "k_outer"):
        v = getattr(model, name)
        if v is not None:
            check_range(name, v, 1e6, 1e13, unit="N/m^n")
    check_range("traction_b", model.traction_b, 0.0, 100.0, unit="s/m")
    check_range("traction_c", model.traction_c, 0.0, 1e3, low_open=True, unit="s/m")
    check_range("traction_d", model.traction_d, 0.0, 1.0)
    if abs(model.traction_a + model.traction_d) > 1e-12:
        raise InputError(
            f"traction_a must equal -traction_d so that mu(0) = 0 (docs/model.md 3.6), got a={model.traction_a!r}, "
            f"d={model.traction_d!r}")
    # cage defaults scaled from the paper's bearing by the element mass (same pocket frequency, damping ratio
    # and cage-to-elements mass ratio; docs/faults.md §4): exactly 1e7 N/m, 50 N s/m, 0.8 kg for that bearing
    scale = model.roller_mass_kg / _reference_element_mass()
    if model.cage_pocket_stiffness_n_m is None:
        object.__setattr__(model, "cage_pocket_stiffness_n_m", 1.0e7 * scale)
    if model.cage_pocket_damping_ns_m is None:
        object.__setattr__(model, "cage_pocket_damping_ns_m", 50.0 * scale)
    if model.cage_mass_kg is None:
        object.__setattr__(model, "cage_mass_kg", 0.8 * scale * (geo.n_elements / 17.0))
    check_range("cage_pocket_stiffness_n_m", model.cage_pocket_stiffness_n_m, 0.0, 1e11, low_open=True, unit="N/m")
    check_range("cage_pocket_damping_ns_m", model.cage_pocket_damping_ns_m, 0.0, 1e6, unit="N s/m")
    check_range("cage_friction", model.cage_friction, 0.0, 1.0)
    check_range("cage_mass_kg", model.cage_mass_kg, 0.0, 100.0, low_open=True, unit="kg")
    check_range("pocket_clearance_m", model.pocket_clearance_m, 0.0, 2e-3, unit="m")


def _check_waviness(model) -> None:
    """Race and order of the single waviness, its amplitude, offset and phase, the stiffness mode; every wavy
    race stays convex (inner) or less curved than the element (outer)."""
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    r_r = 0.5 * model.geometry.element_diameter_m
    if model.race not in RACES:
        raise InputError(f"race must be one of {sorted(RACES)}, got {model.race!r}")
    n_w = model.wavenumber
    if isinstance(n_w, float) and n_w.is_integer():
        n_w = int(n_w)
        object.__setattr__(model, "wavenumber", n_w)
    if not isinstance(n_w, (int, np.integer)) or isinstance(n_w, bool) or n_w < 0 or n_w > 500:
        raise InputError(f"wavenumber must be an integer in [0, 500], got {model.wavenumber!r}")
    object.__setattr__(model, "wavenumber", int(n_w))
    amp = check_range("wave_amplitude_m", model.wave_amplitude_m, 0.0, MAX_AMPLITUDE_M, unit="m")
    off = check_range("wave_offset_m", model.wave_offset_m, -MAX_AMPLITUDE_M, MAX_AMPLITUDE_M, unit="m")
    if amp + abs(off) > MAX_AMPLITUDE_M:
        raise InputError(
            f"wave_amplitude_m + |wave_offset_m| must be <= {MAX_AMPLITUDE_M:g} m (about twice the roller "
            f"approach at the heaviest load), got {amp + abs(off):g}")
    check_range("wave_phase_rad", model.wave_phase_rad, -1e3, 1e3, unit="rad")
    if model.stiffness_excitation not in STIFFNESS_MODES:
        raise InputError(f"stiffness_excitation must be one of {sorted(STIFFNESS_MODES)}, got {model.stiffness_excitation!r}")
    # the wavy race must stay convex (inner) / the contact stay conformal-free (outer) for §3.5
    if model.race != "none" and n_w > 0 and amp > 0:
        if model.race == "inner" and amp * (n_w / r_in) ** 2 >= 1.0 / r_in:
            raise InputError(
                f"waviness too sharp: Delta_w (N_w/R_in)^2 = {amp * (n_w / r_in) ** 2:.4g} 1/m must stay below "
                f"1/R_in = {1 / r_in:.4g} 1/m (race curvature changes sign)")
        if model.race == "outer" and 1.0 / r_ou + amp * (n_w / r_ou) ** 2 >= 1.0 / r_r:
            raise InputError("waviness too sharp: the outer race would become more curved than the roller")
    for race in ("inner", "outer"):
        spec = model.race_spectrum(race)
        if spec is None or spec.is_single:
            continue
        r0 = r_in if race == "inner" else r_ou
        d, _dd, e = spec.tabulate(table_points(spec.max_order), r0)
        if float(np.max(np.abs(d))) + abs(off) > MAX_AMPLITUDE_M:
            raise InputError(f"{race} waviness peaks at {np.max(np.abs(d)) * 1e6:.3g} um; with |wave_offset_m| "
                             f"it must stay <= {MAX_AMPLITUDE_M * 1e6:g} um")
        if race == "inner" and float(np.max(-e)) >= 1.0 / r_in:
            raise InputError("inner waviness spectrum too sharp: the race curvature changes sign")
        if race == "outer" and 1.0 / r_ou + float(np.max(e)) >= 1.0 / r_r:
            raise InputError("outer waviness spectrum too sharp: the race becomes more curved than the element")


def _check_numerics_and_slip(model) -> None:
    """Gravity, lumped damping, load floor, wave-radius cap, rib stiffness; the random slip and its table."""
    check_range("gravity_m_s2", model.gravity_m_s2, -100.0, 100.0, unit="m/s^2")
    check_range("lumped_damping_ns_m", model.lumped_damping_ns_m, 0.0, 1e7, unit="N s/m")
    check_range("load_floor_n", model.load_floor_n, 0.0, 1e5, low_open=True, unit="N")
    check_range("wave_radius_cap_m", model.wave_radius_cap_m, 0.0, 1e3, low_open=True, unit="m")
    check_range("rib_stiffness_n_m", model.rib_stiffness_n_m, 0.0, 1e12, low_open=True, unit="N/m")
    check_range("random_slip", model.random_slip, 0.0, 0.1)
    check_range("slip_bandwidth", model.slip_bandwidth, 0.0, 8.0, low_open=True, unit="cycles/revolution")
    for key, lo, hi in (("slip_revolutions", 8, 4096), ("slip_seed", 0, 2 ** 63 - 1)):
        v = getattr(model, key)
        if v is None and key == "slip_seed":
            continue
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi:
            raise InputError(f"{key} must be an integer in [{lo}, {hi}], got {getattr(model, key)!r}")
        object.__setattr__(model, key, int(v))
    if model.slip_revolutions & (model.slip_revolutions - 1):
        raise InputError(f"slip_revolutions must be a power of two, got {model.slip_revolutions}")
    if round(model.slip_bandwidth * model.slip_revolutions) < 1:
        raise InputError(f"slip_bandwidth x slip_revolutions must be >= 1, got {model.slip_bandwidth:g} x "
                         f"{model.slip_revolutions}")
