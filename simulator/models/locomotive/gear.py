"""Spur gear pair geometry and time-varying mesh stiffness coefficients (docs/model.md §2.4).

TVMS, two forms (``Gear.tvms``):

* ``"rectangular"`` (default) — docs/model.md §2.4 as written: ``k_d`` on the theoretical double-contact zone
  ``[0, ε − 1)`` of the mesh cycle, ``k_s`` elsewhere; the tooth-pair changes are steps.
* ``"ramped"`` — the same two levels with the load-dependent extension of contact of unmodified
  involutes: under load the loaded pair deflects by ``δ`` along the line of action, so the next pair touches
  before the theoretical start of contact A — where the gap between the gear's tip corner and the pinion
  flank, ``g(s)``, equals ``δ = F_m/k_s`` — and the outgoing pair keeps touching past the end E until the
  pinion's tip corner clears the gear flank by ``δ = F_m/k_d``. ``g(s)`` is computed from the involute
  geometry (:func:`corner_gap`, rigid teeth, no tip relief); it is second order in the roll distance ``s``
  (≈ 9.4 µm at 1 mm before A, 4.6 µm at 1 mm after E for the 23/120, module 8 pair), so at the default
  57.8 kN the double zone grows by 1.86 mm (0.079 mesh cycle) before A and 1.98 mm (0.084) after E. The
  kernel's force law is ``k(u)·δ_m`` (a secant stiffness), so the entering pair adds ``Δk (1 − g/δ)`` while
  ``g < δ``: with ``g ∝ s²`` the transition is the parabolic ramp ``k_s + Δk (1 − (s/w)²)`` of width ``w``.

Both are evaluated as a Fourier series about the centre of the theoretical double zone with cosine and sine
coefficients in closed form (:func:`tvms_coefficients`).
"""
from __future__ import annotations

import math

import numpy as np

from racewave.diagnostics.errors import InputError

from .sections import Gear

__all__ = ["gear_geometry", "corner_gap", "extended_contact", "tvms_coefficients"]


def _rotate(v, phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _involute_coordinate(p, centre, r_base):
    """Position of point ``p`` across the involute family of the base circle (``centre``, ``r_base``) that the
    line of action generates, measured along the line of action [m]: ``l + r_b(∠(p − c) − arccos(r_b/|p − c|))``,
    ``l = √(|p − c|² − r_b²)``. Constant along each involute; its gradient on the line of action is the line's
    unit vector, so differences are gaps along the tooth normal."""
    d = p - centre
    r = math.hypot(d[0], d[1])
    return math.sqrt(r * r - r_base * r_base) + r_base * (math.atan2(d[1], d[0]) - math.acos(r_base / r))


def corner_gap(geometry: dict, s: float, end: str) -> float:
    """Gap [m] between a tip corner and the mating flank a roll distance ``s`` [m] outside the theoretical
    path of contact (rigid, unmodified involutes), measured along the line of action.

    ``end = "entry"``: the gear's tip corner, ``s`` before the start of contact A; ``"exit"``: the pinion's tip
    corner, ``s`` after the end of contact E. ``geometry`` is :func:`gear_geometry`'s dict. ``g(0) = 0`` and
    ``g'(0) = 0`` (conjugate action at the tip); ``g ≈ s²/(2ρ)``.
    """
    rb1, rb2, a, alpha = (geometry["r_base_pinion"], geometry["r_base_gear"], geometry["centre_distance"],
                          geometry["alpha"])
    ra1, ra2 = geometry["r_tip_pinion"], geometry["r_tip_gear"]
    o2 = np.array([0.0, a])
    t1 = rb1 * np.array([math.sin(alpha), math.cos(alpha)])          # tangent point on the pinion base circle
    u = np.array([-math.cos(alpha), math.sin(alpha)])                 # line of action, from T1 towards T2
    if end == "entry":
        pa = t1 + (a * math.sin(alpha) - math.sqrt(ra2 ** 2 - rb2 ** 2)) * u   # A: gear tip circle on the line
        corner = o2 + _rotate(pa - o2, s / rb2)
        return _involute_coordinate(corner, np.zeros(2), rb1) - (_involute_coordinate(pa, np.zeros(2), rb1) - s)
    if end == "exit":
        pe = t1 + math.sqrt(ra1 ** 2 - rb1 ** 2) * u                            # E: pinion tip circle on the line
        corner = _rotate(pe, s / rb1)
        return _involute_coordinate(corner, o2, rb2) - (_involute_coordinate(pe, o2, rb2) - s)
    raise ValueError(f"end must be 'entry' or 'exit', got {end!r}")


def extended_contact(geometry: dict, mesh_force_n: float, k_single: float, k_double: float) -> tuple:
    """Extension of the double-contact zone ``(before A, after E)`` in mesh cycles at the mesh force
    ``mesh_force_n`` [N]: the roll distance where :func:`corner_gap` equals the loaded deflection
    (``F/k_s`` at entry, ``F/k_d`` at exit), over the base pitch. Zero force gives ``(0, 0)``."""
    from scipy.optimize import brentq

    if mesh_force_n <= 0.0:
        return 0.0, 0.0
    p_b = geometry["base_pitch"]
    out = []
    for end, k in (("entry", k_single), ("exit", k_double)):
        delta = mesh_force_n / k
        hi = 0.02 * p_b
        while corner_gap(geometry, hi, end) < delta and hi < 0.5 * p_b:
            hi *= 2.0
        out.append(brentq(lambda s: corner_gap(geometry, s, end) - delta, 0.0, min(hi, 0.5 * p_b), xtol=1e-12) / p_b)
    return tuple(out)


def _ramp_integral(w, omega):
    """``∫_0^w (1 − x²/w²) e^{iωx} dx`` in closed form (ω ≠ 0, array)."""
    e = np.exp(1j * omega * w)
    q = e * (w * w / (1j * omega) + 2 * w / omega ** 2 + 2j / omega ** 3) - 2j / omega ** 3
    return (e - 1.0) / (1j * omega) - q / (w * w)


def tvms_coefficients(k_single, k_double, contact_ratio, n_harmonics, ramp_in=0.0, ramp_out=0.0):
    """Mean and Fourier coefficients of the two-level TVMS with parabolic extended-contact ramps.

    Mesh phase ``u`` in cycles, ``u = 0`` at the theoretical start of double contact; the series is about the
    centre of the theoretical double zone, ``v = u − (ε − 1)/2``: ``k = k̄ + Σ_h a_h cos(2πhv) + b_h sin(2πhv)``.
    ``ramp_in``/``ramp_out`` [cycles] extend the double zone before its start / after its end with
    ``k_s + Δk (1 − (x/w)²)`` (``x`` = distance from the theoretical point). Zero ramps give the rectangular
    wave, ``a_h = 2Δk sin(πh(ε−1))/(πh)``, ``b_h = 0`` (docs/model.md §2.4). Returns ``(k_mean, a, b)`` [N/m].
    """
    d = contact_ratio - 1.0
    dk = k_double - k_single
    if ramp_in < 0 or ramp_out < 0 or d + ramp_in + ramp_out >= 1.0:
        raise InputError(f"TVMS ramps must be >= 0 and leave a single-contact zone, got {ramp_in:g}, {ramp_out:g} "
                         f"mesh cycles with eps - 1 = {d:.3f}")
    h = np.arange(1, n_harmonics + 1)
    om = 2 * np.pi * h
    c = dk * np.sin(np.pi * h * d) / (np.pi * h) + 0j
    if ramp_out > 0:
        c = c + dk * np.exp(-1j * om * d / 2) * _ramp_integral(ramp_out, -om)
    if ramp_in > 0:
        c = c + dk * np.exp(1j * om * d / 2) * _ramp_integral(ramp_in, om)
    k_mean = k_single + dk * (d + 2.0 / 3.0 * (ramp_in + ramp_out))
    return k_mean, 2 * c.real, -2 * c.imag


def gear_geometry(gear: Gear, mesh_force_n: float = 0.0) -> dict:
    """Base radii [m], centre distance [m], contact ratio ε, TVMS mean and Fourier coefficients (docs/model.md §2.4).

    ``mesh_force_n`` [N] sets the extended contact of the ``"ramped"`` TVMS (0: none, i.e. the rectangular
    wave); ``gear.ramp_in_cycles``/``ramp_out_cycles`` override the computed extensions. ``coef``/``coef_sin``:
    cosine/sine coefficients about the centre of the theoretical double zone [N/m]; ``ramp_cycles``: the
    extensions used (before A, after E) [mesh cycles].
    """
    m = gear.module_m
    alpha = math.radians(gear.pressure_angle_deg)
    rp, rg = 0.5 * m * gear.pinion_teeth, 0.5 * m * gear.gear_teeth
    rbp, rbg = rp * math.cos(alpha), rg * math.cos(alpha)
    a = rp + rg
    rap, rag = rp + m, rg + m
    eps = (math.sqrt(rap**2 - rbp**2) + math.sqrt(rag**2 - rbg**2) - a * math.sin(alpha)) / (math.pi * m * math.cos(alpha))
    if not 1.0 < eps < 2.0:
        raise InputError(f"gear contact ratio must be in (1, 2) for the two-level TVMS, got {eps:.3f}")
    geo = {"r_pinion": rp, "r_gear": rg, "r_base_pinion": rbp, "r_base_gear": rbg, "centre_distance": a,
           "r_tip_pinion": rap, "r_tip_gear": rag, "base_pitch": math.pi * m * math.cos(alpha),
           "contact_ratio": eps, "alpha": alpha}
    ramps = (0.0, 0.0)
    if gear.tvms == "ramped":
        ramps = extended_contact(geo, mesh_force_n, gear.k_single_n_m, gear.k_double_n_m)
        ramps = (ramps[0] if gear.ramp_in_cycles is None else gear.ramp_in_cycles,
                 ramps[1] if gear.ramp_out_cycles is None else gear.ramp_out_cycles)
    kbar, ca, cb = tvms_coefficients(gear.k_single_n_m, gear.k_double_n_m, eps, gear.n_harmonics, *ramps)
    return {**geo, "k_mean": kbar, "coef": ca, "coef_sin": cb, "ramp_cycles": ramps}
