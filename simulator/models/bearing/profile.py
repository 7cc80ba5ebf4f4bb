"""The paper's Figs. 6–7 — race radius and contact-stiffness variation of a wavy race versus angle — and the
log-type line contact of P-Eq.(20) with its tangent stiffness P-Eq.(22) (docs/model.md §3.4, §3.5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from racewave.diagnostics.errors import InputError, check_range
from racewave.simulator.core.bearing import I_STIFFNESS_MODE, P_COMPL_RACE, P_COMPL_ROLLER, P_L_C
from racewave.simulator.models.bearing.config import BearingModel


@dataclass(frozen=True)
class WavinessProfile:
    """Race radius and contact-stiffness variation of a wavy race versus angle (P-Figs. 6–7 analogue).

    Attributes: ``angle_rad`` (angle on the race σ_r), ``radius_m`` (raceway radius including the waviness:
    ``R_in + Δ`` inner, ``R_ou − Δ`` outer, docs/model.md §3.4 sign: material toward the roller),
    ``curvature_ratio`` (signed curvature over the smooth race's, docs/model.md §3.5 item 1),
    ``stiffness_ratio`` (``K_rw(wavy)/K_rw(smooth)`` at ``load_n``, mode of the model), ``race``, ``load_n``.
    """

    angle_rad: np.ndarray
    radius_m: np.ndarray
    curvature_ratio: np.ndarray
    stiffness_ratio: np.ndarray
    race: str
    load_n: float

    def plot(self, ax_radius, ax_stiffness=None):
        """Draw radius [mm] and stiffness variation [%] versus angle [deg] on the given axes."""
        deg = np.degrees(self.angle_rad)
        ax_radius.plot(deg, self.radius_m * 1e3)
        ax_radius.set_xlabel("angle on the race [deg]")
        ax_radius.set_ylabel(f"{self.race} race radius [mm]")
        if ax_stiffness is not None:
            ax_stiffness.plot(deg, (self.stiffness_ratio - 1.0) * 100.0)
            ax_stiffness.set_xlabel("angle on the race [deg]")
            ax_stiffness.set_ylabel("contact stiffness change [%]")


def waviness_profile(model: BearingModel, load_n: float = 5000.0, n_points: int = 3601) -> WavinessProfile:
    """Race radius and contact-stiffness ratio around the wavy race of ``model`` at contact load ``load_n`` [N].

    Uses the same kernel as the integrator (:func:`simulator.core.bearing.wavy_stiffness_ratio`).
    """
    from racewave.simulator.core import bearing as cb

    if model.race == "none" or model.wavenumber == 0:
        raise InputError("waviness_profile needs a model with race 'inner' or 'outer' and wavenumber > 0")
    check_range("load_n", load_n, 0.0, 1e6, low_open=True, unit="N")
    fpar, ipar = model.pack()
    inner = model.race == "inner"
    r0 = model.geometry.inner_race_radius_m if inner else model.geometry.outer_race_radius_m
    ang = np.linspace(0.0, 2.0 * math.pi, int(n_points))
    phase = model.wavenumber * ang + model.wave_phase_rad
    delta = model.wave_offset_m + model.wave_amplitude_m * np.sin(phase)
    radius = r0 + delta if inner else r0 - delta
    sgn = 1.0 if inner else -1.0
    curv = 1.0 + sgn * model.wave_amplitude_m * model.wavenumber ** 2 / r0 * np.sin(phase)
    mode = int(ipar[I_STIFFNESS_MODE])
    ratio = np.array([cb.wavy_stiffness_ratio(p, load_n, inner, fpar, mode, model.wavenumber) for p in phase])
    return WavinessProfile(angle_rad=ang, radius_m=radius, curvature_ratio=curv, stiffness_ratio=ratio,
                           race=model.race, load_n=float(load_n))


def _smooth_contact(model: BearingModel, race: str) -> tuple[float, float, float]:
    """Roller radius, smooth race radius and their equivalent radius ``(1/R_r ± 1/R_0)^{-1}`` [m] of ``race``'s
    line contact (+ inner, − outer)."""
    r_r = model.roller_radius_m
    if race == "inner":
        r0 = model.geometry.inner_race_radius_m
        req = 1.0 / (1.0 / r_r + 1.0 / r0)
    else:
        r0 = model.geometry.outer_race_radius_m
        req = 1.0 / (1.0 / r_r - 1.0 / r0)
    return r_r, r0, req


def log_contact_deflection(model: BearingModel, load_n: float, race: str = "inner") -> float:
    """Roller–smooth-race approach of the log-type line contact, P-Eq.(20) [m] (docs/model.md §3.5 check value)."""
    c = model.compliance
    r_r, r0, req = _smooth_contact(model, race)
    l_c = model.geometry.contact_length_m
    b = math.sqrt(4.0 * load_n * req * 2.0 * c / (math.pi * l_c))  # P-Eq.(21)
    return 2.0 * load_n / (math.pi * l_c) * (c * (math.log(2 * r_r / b) + 0.407) + c * (math.log(2 * r0 / b) + 0.407))


def log_contact_stiffness(model: BearingModel, load_n: float, race: str = "inner") -> float:
    """Tangent stiffness ``dQ/dδ`` of P-Eq.(20), closed form P-Eq.(22) (docs/model.md §3.5 item 3) [N/m]."""
    from racewave.simulator.core import bearing as cb

    fpar, _ = model.pack()
    r_r, r0, req = _smooth_contact(model, race)
    s = cb._log_compliance_sum(fpar[P_COMPL_ROLLER], fpar[P_COMPL_RACE], r_r, r0, req, load_n, fpar[P_L_C])
    return math.pi * fpar[P_L_C] / (2.0 * s)
