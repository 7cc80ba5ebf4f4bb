"""Frozen, validated configuration of the detailed cylindrical roller bearing (docs/model.md §3, §6).

:class:`BearingModel` holds geometry, contact stiffness, traction, cage and waviness parameters in SI units,
checks them in ``__post_init__`` and packs them into the flat kernel arrays of
:mod:`simulator.core.bearing` (``fpar``/``ipar``; the index constants ``P_*``/``I_*`` are re-exported here).
One responsibility per module, the public names re-exported here:

===========  ==============================================================================================
``config``   :class:`BearingModel` (fields, defaults, derived quantities, dict round trip), the contact
             coefficients of Palmgren and of two contacts in series, :data:`PAPER_EMULATION`
``checks``   normalisation and validation of a model (``__post_init__``), :data:`MAX_AMPLITUDE_M`
``pack``     the kernel arrays ``(fpar, ipar)`` (``BearingModel.pack``)
``profile``  race radius and stiffness variation versus angle (P-Figs. 6–7), the log-type contact P-Eq.(20)
===========  ==============================================================================================

Defaults (docs/model.md §6 "Bearing" and "Waviness" rows): geometry ``hx-traction-motor-de`` (Z = 17,
R_r = 9.5 mm, R_in = 53.5 mm, R_ou = 72.5 mm, L_c = 40 mm, e = 1 µm); steel E = 2.08e11 Pa, ν = 0.3,
ρ = 7850 kg/m³; Palmgren line-contact coefficient ``K = 8.06e10 · L_c^{8/9}`` N/m^{10/9} for each contact
(Harris & Kotzalas 2007; docs/model.md §3.3) → ``K_in = K_ou = 4.61e9``, ``K_e = [K_in^{−0.9} + K_ou^{−0.9}]^{−10/9}
= 2.13e9`` N/m^{10/9}; traction a, b, c, d = −0.03, 0.3 s/m, 2.0 s/m, 0.03 (illustrative, docs/model.md §3.6);
cage pocket 1e7 N/m and 50 N·s/m (→ ``K_rc = k R_m``, ``C_rc = c R_m`` in angular form), μ_c = 0.1, cage
mass 0.8 kg (``I_c = m R_m²``), docs/model.md §3.7. Waviness is off unless ``race`` is ``"inner"``/``"outer"``.

Edge units: :meth:`BearingModel.to_dict` writes the SI fields under their names (suffix = unit); the
geometry is written with :meth:`diagnostics.kinematics.BearingGeometry.to_dict` (mm) or by catalogue name.
"""
from __future__ import annotations

from racewave.simulator.core.bearing import (  # noqa: F401  (re-exported layout constants)
    I_N_ROLLERS, I_RACE, I_STIFFNESS_MODE, I_WAVENUMBER, N_FPAR, N_IPAR, P_C_LUMPED, P_C_RC, P_CENTRIFUGAL,
    P_A_IN, P_A_OU, P_CLEARANCE, P_COMPL_RACE, P_INV_EXPONENT, P_K_RIB, P_LOG_K_E, P_ST_GAIN, P_ST_U1, P_ST_U2,
    P_ST_UW, P_COMPL_ROLLER, P_EXPONENT, P_GRAVITY, P_I_CAGE, P_I_ROLLER, P_K_E, P_K_IN, P_K_OU, P_K_RC, P_L_C,
    P_M_ROLLER, P_MU_A, P_MU_B, P_MU_C, P_MU_CAGE, P_MU_D, P_POCKET_GAP, P_Q_FLOOR, P_R_IN, P_R_M, P_R_OU, P_R_R,
    P_RW_CAP, P_WAVE_AMP, P_WAVE_OFFSET, P_WAVE_PHASE, RACE_INNER, RACE_NONE, RACE_OUTER, STIFF_LITERAL,
    STIFF_OFF, STIFF_SIGNED, P_ST_COEF, P_ST_NG, P_ST_NP, P_ST_WMAX, ST_MAX_NP, state_size,
)
from racewave.simulator.models.bearing.checks import MAX_AMPLITUDE_M  # noqa: F401
from racewave.simulator.models.bearing.config import (  # noqa: F401
    DEFAULT_CONFORMITY, LOAD_EXPONENT, PAPER_EMULATION, POINT_EXPONENT, BearingModel, palmgren_coefficient,
    series_coefficient,
)
from racewave.simulator.models.bearing.profile import (  # noqa: F401
    WavinessProfile, log_contact_deflection, log_contact_stiffness, waviness_profile,
)

__all__ = ["BearingModel", "palmgren_coefficient", "series_coefficient", "LOAD_EXPONENT", "MAX_AMPLITUDE_M", "PAPER_EMULATION",
           "WavinessProfile", "waviness_profile", "log_contact_deflection", "log_contact_stiffness"]
