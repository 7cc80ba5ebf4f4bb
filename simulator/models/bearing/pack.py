"""Packing a :class:`BearingModel` into the kernel parameter arrays ``(fpar, ipar)`` of
:mod:`simulator.core.bearing` (layout, SI units and the meaning of every slot there; docs/model.md §3,
docs/faults.md §1–§2): the scalar parameters, the single-order waviness of the kernel's closed form and its
stiffness-excitation series, the orbit radii, the race and mode codes, then a tail with the waviness tables,
the defect records and the slip wander.
"""
from __future__ import annotations

import math

import numpy as np

from racewave.simulator.core import bearing as _cb
from racewave.simulator.core.bearing import (
    I_N_ROLLERS, I_RACE, I_STIFFNESS_MODE, I_WAVENUMBER, N_FPAR, N_IPAR, P_A_IN, P_A_OU, P_C_LUMPED, P_C_RC,
    P_CENTRIFUGAL, P_CLEARANCE, P_COMPL_RACE, P_COMPL_ROLLER, P_EXPONENT, P_GRAVITY, P_I_CAGE, P_I_ROLLER,
    P_INV_EXPONENT, P_K_E, P_K_IN, P_K_OU, P_K_RC, P_K_RIB, P_L_C, P_LOG_K_E, P_M_ROLLER, P_MU_A, P_MU_B, P_MU_C,
    P_MU_CAGE, P_MU_D, P_POCKET_GAP, P_Q_FLOOR, P_R_IN, P_R_M, P_R_OU, P_R_R, P_RW_CAP, P_ST_COEF, P_ST_GAIN,
    P_ST_NG, P_ST_NP, P_ST_U1, P_ST_U2, P_ST_UW, P_ST_WMAX, P_WAVE_AMP, P_WAVE_OFFSET, P_WAVE_PHASE, RACE_INNER,
    RACE_NONE, RACE_OUTER, ST_MAX_NP, STIFF_LITERAL, STIFF_OFF, STIFF_SIGNED, stiffness_series,
)
from racewave.simulator.models.faults import slip_wander_tables, table_points

#: race name -> kernel code (``I_RACE``, ``I_RACE2``)
RACES = {"none": RACE_NONE, "inner": RACE_INNER, "outer": RACE_OUTER}
#: stiffness-excitation mode -> kernel code (``I_STIFFNESS_MODE``)
STIFFNESS_MODES = {"off": STIFF_OFF, "signed": STIFF_SIGNED, "literal": STIFF_LITERAL}


def pack_arrays(model) -> tuple[np.ndarray, np.ndarray]:
    """``(fpar, ipar)`` of ``model`` (``BearingModel.pack``): ``fpar`` is ``N_FPAR`` long plus the tail, whose
    offsets are in ``ipar``."""
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    f = _scalar_parameters(model)
    # the single-order race of the kernel's closed form (I_RACE, P_WAVE_*, P_ST_*: the paper's): the order of
    # `race`, or a race whose spectrum is one order; a second single order (I_RACE2) and the tabulated spectra
    # come on top (docs/faults.md §1)
    specs = {race: model.race_spectrum(race) for race in ("inner", "outer")}
    singles = [race for race in ("inner", "outer") if specs[race] is not None and specs[race].is_single]
    classic, n_w = _single_order(model, f, specs, singles)
    _orbit_radii(model, f)
    i = np.zeros(N_IPAR, dtype=np.int64)
    i[I_N_ROLLERS] = model.n_rollers
    offset_only = (classic == "none" and model.race != "none" and model.wavenumber > 0
                   and model.wave_amplitude_m == 0 and model.wave_offset_m != 0 and specs[model.race] is None)
    wavy = classic != "none" or offset_only
    if offset_only:
        classic = model.race
    i[I_RACE] = RACES[classic] if wavy else RACE_NONE
    i[I_WAVENUMBER] = n_w if wavy else 0
    i[I_STIFFNESS_MODE] = STIFFNESS_MODES[model.stiffness_excitation]
    second = [race for race in singles if race != classic]
    if second:
        race = second[0]
        spec = specs[race]
        r_w = r_in if race == "inner" else r_ou
        i[_cb.I_RACE2] = RACES[race]
        f[_cb.P_W2_N] = float(spec.orders[0])
        f[_cb.P_W2_AMP] = spec.amplitudes_m[0]
        f[_cb.P_W2_PHASE] = spec.phases_rad[0]
        f[_cb.P_W2_GAIN] = spec.amplitudes_m[0] * (spec.orders[0] / r_w) ** 2
    tail, off = _waviness_tables(model, i, specs)
    _defect_records(model, f, i, tail, off)
    if tail:
        f = np.concatenate([f] + [np.asarray(t, dtype=float) for t in tail])
    return f, i


def _scalar_parameters(model) -> np.ndarray:
    """The first ``N_FPAR`` slots: geometry, contact coefficients, masses, traction, cage, waviness defaults,
    compliances and the derived logarithm and inverse coefficients."""
    geo = model.geometry
    r_m = model.pitch_radius_m
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    n_exp = model.exponent
    f = np.zeros(N_FPAR)
    f[P_R_IN] = r_in
    f[P_R_OU] = r_ou
    f[P_R_R] = model.roller_radius_m
    f[P_R_M] = r_m
    f[P_L_C] = geo.contact_length_m if geo.contact_length_m is not None else geo.element_diameter_m
    f[P_CLEARANCE] = model.clearance
    f[P_K_IN] = model.k_inner_effective
    f[P_K_OU] = model.k_outer_effective
    f[P_K_E] = model.k_equivalent
    f[P_EXPONENT] = n_exp
    f[P_M_ROLLER] = model.roller_mass_kg
    f[P_I_ROLLER] = model.roller_inertia_kg_m2
    f[P_GRAVITY] = model.gravity_m_s2
    f[P_MU_A] = model.traction_a
    f[P_MU_B] = model.traction_b
    f[P_MU_C] = model.traction_c
    f[P_MU_D] = model.traction_d
    f[P_K_RC] = model.cage_pocket_stiffness_n_m * r_m
    f[P_C_RC] = model.cage_pocket_damping_ns_m * r_m
    f[P_MU_CAGE] = model.cage_friction
    f[P_I_CAGE] = model.cage_mass_kg * r_m ** 2
    f[P_POCKET_GAP] = model.pocket_clearance_m
    f[P_WAVE_AMP] = model.wave_amplitude_m
    f[P_WAVE_OFFSET] = model.wave_offset_m
    f[P_WAVE_PHASE] = model.wave_phase_rad
    f[P_COMPL_ROLLER] = model.compliance
    f[P_COMPL_RACE] = model.compliance
    f[P_Q_FLOOR] = model.load_floor_n
    f[P_RW_CAP] = model.wave_radius_cap_m
    f[P_C_LUMPED] = model.lumped_damping_ns_m
    f[P_CENTRIFUGAL] = 1.0 if model.centrifugal else 0.0
    f[P_LOG_K_E] = math.log(f[P_K_E])
    f[P_A_IN] = f[P_K_IN] ** (-1.0 / n_exp)
    f[P_A_OU] = f[P_K_OU] ** (-1.0 / n_exp)
    f[P_INV_EXPONENT] = 1.0 / n_exp
    f[P_K_RIB] = model.rib_stiffness_n_m
    return f


def _single_order(model, f, specs, singles):
    """The single-order race of the kernel's closed form and its stiffness-excitation series (docs/model.md
    §3.5); returns ``(classic, n_w)``: that race (``"none"`` if none) and its order."""
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    r_r = model.roller_radius_m
    n_exp = model.exponent
    classic = model.race if model.race in singles else (singles[0] if singles else "none")
    if classic != "none":
        spec = specs[classic]
        n_w, amp, phase = spec.orders[0], spec.amplitudes_m[0], spec.phases_rad[0]
    else:
        n_w, amp, phase = model.wavenumber, model.wave_amplitude_m, model.wave_phase_rad
    f[P_WAVE_AMP] = amp
    f[P_WAVE_PHASE] = phase
    st_race = classic if classic != "none" else model.race
    if st_race in ("inner", "outer"):
        inner = st_race == "inner"
        r_w = r_in if inner else r_ou
        f[P_ST_GAIN] = amp * (n_w / r_w) ** 2
        f[P_ST_U1] = 1.0 / (1.0 / r_r + (1.0 if inner else -1.0) / r_w)
        f[P_ST_U2] = r_w if inner else -r_w
        f[P_ST_UW] = (f[P_A_IN] if inner else f[P_A_OU]) / (f[P_A_IN] + f[P_A_OU])
        # power series of the signed stiffness excitation (simulator.core.bearing.stiffness_series)
        p, g, w_max = stiffness_series(f[P_ST_GAIN], f[P_ST_U1], f[P_ST_U2], f[P_COMPL_ROLLER], f[P_COMPL_RACE],
                                       n_exp, f[P_ST_UW])
        f[P_ST_NP] = p.size
        f[P_ST_COEF:P_ST_COEF + p.size] = p
        f[P_ST_NG] = g.size
        f[P_ST_COEF + ST_MAX_NP:P_ST_COEF + ST_MAX_NP + g.size] = g
        f[P_ST_WMAX] = w_max
    return classic, n_w


def _orbit_radii(model, f) -> None:
    """Contact angle, orbit radii of the sliding velocities and the per-race units of the stiffness
    excitation of spectra."""
    r_m = model.pitch_radius_m
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    r_r = model.roller_radius_m
    # contact angle and orbit radii of the sliding velocities (rollers: exactly R_m, docs/faults.md §4)
    ca = model.cos_alpha
    f[_cb.P_COS_ALPHA] = ca
    f[_cb.P_R_ORB_IN] = r_m if ca == 1.0 else r_in + r_r
    f[_cb.P_R_ORB_OU] = r_m if ca == 1.0 else r_ou - r_r
    for race, (u1, u2, uw) in (("inner", (_cb.P_STI_U1, _cb.P_STI_U2, _cb.P_STI_UW)),
                               ("outer", (_cb.P_STO_U1, _cb.P_STO_U2, _cb.P_STO_UW))):
        r_w = r_in if race == "inner" else r_ou
        f[u1] = 1.0 / (1.0 / r_r + (1.0 if race == "inner" else -1.0) / r_w)
        f[u2] = r_w if race == "inner" else -r_w
        f[uw] = (f[P_A_IN] if race == "inner" else f[P_A_OU]) / (f[P_A_IN] + f[P_A_OU])


def _waviness_tables(model, i, specs):
    """Periodic tables of the races whose spectrum has several orders; returns the tail and the next offset."""
    r_in, r_ou = model.inner_race_radius_m, model.outer_race_radius_m
    # spectra of several orders: periodic tables in the fpar tail
    tail = []
    off = N_FPAR
    tables = [race for race in ("inner", "outer") if specs[race] is not None and not specs[race].is_single]
    n_tab = max((table_points(specs[race].max_order) for race in tables), default=0)
    for race in tables:
        i[_cb.I_TAB_IN if race == "inner" else _cb.I_TAB_OU] = off
        tail.extend(specs[race].tabulate(n_tab, r_in if race == "inner" else r_ou))
        off += 3 * n_tab
    i[_cb.I_TAB_N] = n_tab
    return tail, off


def _defect_records(model, f, i, tail, off) -> None:
    """One record per active localized defect and, with random slip, the wander tables (appended to
    ``tail``)."""
    r_r = model.roller_radius_m
    defects = model.active_defects
    if defects:
        i[_cb.I_N_DEF] = len(defects)
        i[_cb.I_DEF_OFF] = off
        rx_in = model.contact_radii("inner")[0]
        rx_ou = model.contact_radii("outer")[0]
        codes = {"inner": _cb.DEFECT_INNER, "outer": _cb.DEFECT_OUTER, "element": _cb.DEFECT_ELEMENT}
        for d in defects:
            rb = model._body_radius(d.location)
            rec = np.zeros(_cb.D_FIELDS)
            rec[_cb.DF_LOC] = codes[d.location]
            rec[_cb.DF_ANGLE] = math.radians(d.angle_deg)
            rec[_cb.DF_HALF] = 0.5 * d.width_m / rb
            rec[_cb.DF_DEPTH] = d.depth_m
            rec[_cb.DF_COEF_IN] = rb * rb / (2.0 * rx_in)
            rec[_cb.DF_COEF_OU] = rb * rb / (2.0 * rx_ou)
            rec[_cb.DF_ELEMENT] = d.element
            tail.append(rec)
            off += _cb.D_FIELDS
        if model.random_slip > 0.0:
            # the wander of every element's orbit angle, seen by the defects (docs/faults.md §2.1)
            z = model.n_rollers
            rms = model.random_slip / math.sqrt(2.0) * 2.0 * math.pi / z
            vals, slopes, ppr = slip_wander_tables(z, rms, model.slip_bandwidth, model.slip_revolutions,
                                                   0 if model.slip_seed is None else model.slip_seed)
            i[_cb.I_SLIP_N] = vals.shape[1]
            i[_cb.I_SLIP_OFF] = off
            f[_cb.P_SLIP_SCALE] = ppr / (2.0 * math.pi)
            f[_cb.P_SLIP_SPIN] = 1.0 + f[_cb.P_R_ORB_OU] / r_r
            for j in range(z):
                tail.append(vals[j])
                tail.append(slopes[j])
            off += 2 * z * vals.shape[1]
