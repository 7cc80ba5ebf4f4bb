"""numba kernels of the locomotive–track coupled system (docs/model.md §1, §2, §5).

Everything here is pure: float64 SI arrays and scalars in, arrays out; no I/O, no objects, no random
draws. The friendly API, validation and packing live in :mod:`simulator.models.locomotive`. One
responsibility per module, everything re-exported here:

==============  =========================================================================================
``layout``      state slots and bodies, ``par`` (``P_*``), ``ix`` (``I_*``), table columns, channels ``C_*``
``laws``        small force laws (Hertz, creep, TVMS, torque ramp) and point kinematics of a body
``bodies``      bushing elements, motors (torque, mesh, unbalance, gyroscopic), lumped motor bearings
``track``       the moving track window, rail beam and foundation, irregularity lookup, wheel–rail contacts
``de_station``  the DE bearing station of motor 1: outer ring, end-shield seat and ladder, ring kinematics
``forces``      all forces at one instant and ``A = M⁻¹(F + gravity)``
``step``        the time loop ``run_chunk`` (docs/model.md §5.3) and the per-step channel vector
``fir``         the output anti-aliasing filter and decimation (docs/model.md §5.5)
==============  =========================================================================================

State layout (one flat vector ``X``, same for velocities ``V`` and accelerations ``A``)
------------------------------------------------------------------------------------------
* Rigid bodies first, **six slots per body** in the order ``x, y, z, rx, ry, rz`` (small displacements
  from the nominal geometry moving at speed ``V``; rotations about ``+x, +y, +z``, ``z`` downward,
  docs/model.md §1.1).  Body ``b`` owns ``X[6b : 6b+6]``.  A slot is *inactive* when its inverse mass is 0
  (the planar default freezes ``y``, ``rx``, ``rz`` of all bodies except the rotor tilts); the spatial
  extension (lateral, roll, yaw) only has to give those slots masses and forces — nothing else moves.
  Bodies: 0 car body, 1–2 bogie frames, 3–6 wheelsets, 7–10 motor housings, 11–14 rotors, 15 the DE bearing
  seat of motor 1 (end-shield hub, x and z; frozen unless ``par[P_SEAT_ON]``). After the track DOFs, from
  ``ix[I_OFF_LAD]``, the internal displacements of the seat's loss-factor ladder (first-order states, updated
  exactly by :func:`update_ladder`, never by the Zhai predictor).
  For rotors ``rx`` is the tilt ``φ_r = dz/dy`` and ``rz = −ψ_r`` (``ψ_r = dx/dy``); ``ry`` is the spin
  deviation ``θ̃ = θ_rot − Ω_r t``. For wheelsets ``ry`` is the spin deviation about ``+y``, i.e.
  ``−φ̃_w`` (``φ_w`` is positive for forward rolling about ``−y``, docs/model.md §1.1).
* Then the rail (local form, see below): node ``i`` owns ``w_i`` (deflection, down) and ``θ_i = dw/dx``
  at ``X[off_rail + 2i]`` and ``X[off_rail + 2i + 1]``; then sleepers ``z_s,k`` and ballast blocks ``z_b,k``.

Track: local form instead of rail modes (deviation from docs/model.md §2.7, documented in docs/locomotive.md)
-----------------------------------------------------------------------------------------------------
The rail (both rails as one equivalent beam, ``EI`` and ``m`` doubled) is an Euler–Bernoulli beam of
Hermite-cubic elements, ``n_e`` per sleeper bay, with HRZ-lumped (diagonal) mass ``m h/2`` and rotary
inertia ``m h³/78`` per element end, so Zhai's explicit method needs no solve.  Sleepers sit on nodes; pads,
sleepers, ballast blocks with shear coupling and subgrade follow docs/model.md §2.7 (five-parameter model).
Cost per step is O(window) instead of the O(modes × sleepers) product of the modal form: only the nodes
and sleepers within ``W`` metres of the first/last wheel are integrated; nodes ahead are exactly at rest
until the window reaches them, nodes behind freeze.  The static foundation decay length
``1/β = (4EI/k)^{1/4}`` is ≈ 0.9 m here (pads, ballast and subgrade in series, k ≈ 9.4e7 N/m²), so freezing
the track ``W = 10 m`` away acts at the ``e^{-11}`` level statically (dynamic waves left behind the last
wheel: ≤ 0.6 % of the rear wheel–rail force fluctuation against a 25 m window, docs/locomotive.md).

Zhai's explicit method (docs/model.md §5.1, Zhai 1996): :mod:`simulator.core.zhai`, ``ψ = φ = ½`` (0 on the
first step).

Caches: the modules compile each other's kernels and constants, and those of :mod:`simulator.core.bearing`
and :mod:`simulator.core.zhai`, into their own numba cache entries; :mod:`simulator.core.jit` (``INLINES``)
empties them when one of those files changed, once per process at the first model build.
"""
from __future__ import annotations

from racewave.simulator.core.vehicle.layout import (  # noqa: F401
    NSLOT, SX, SY, SZ, SRX, SRY, SRZ, B_CAR, B_BOGIE, B_WHEEL, B_HOUSING, B_ROTOR, B_SEAT, N_BODY, N_VEH, P_SPEED,
    P_DT, P_GRAV, P_TORQUE, P_RAMP, P_RW, P_GHERTZ, P_F11, P_PREF, P_MU, P_NWHEEL, P_EU, P_IP, P_ID, P_MROT, P_OMR,
    P_OMW, P_RBP, P_RBG, P_ZP, P_KBAR, P_CM, P_U0, P_EPS, P_EI, P_MRAIL, P_H, P_KP, P_CP, P_MS, P_MB, P_KB, P_CB,
    P_KF, P_CF, P_KW, P_CW, P_WINDOW, P_ETA_X0, P_ETA_DX, P_T0, P_TORQUE0, P_STE, P_MESH_ON, P_YDE, P_CDE, P_RHO,
    P_SEAT_ON, P_KSEAT, P_SEAT_NL, P_LAD, MAX_LADDER, N_PAR, I_NNODE, I_NSLP, I_OFF_RAIL, I_OFF_SLP, I_OFF_BAL,
    I_NE, I_NLB, I_NEL, I_NDOF, I_DE_LUMPED, I_NHARM, I_BSCHEME, I_OFF_LAD, N_IX, E_B1, E_B2, E_L1, E_L2, E_K, E_C,
    N_ECOL, L_ROT, L_HOU, L_Y, L_KE, L_HALFCLR, L_CB, L_Z, L_RIN, L_ROU, L_EXP, L_CD, L_SD, N_LCOL, M_WHEEL,
    M_HOUSING, M_ROTOR, M_NX, M_NZ, M_YP, M_S, N_MCOL, W_BODY, W_X0, C_HOUS_AX, C_HOUS_AZ, C_REL_X, C_REL_Z, C_MESH,
    C_WR, C_CREEP, C_WS_AX, C_WS_AZ, C_BG_AX, C_BG_AZ, C_CB_AX, C_CB_AZF, C_CB_AZR, C_DE_FX, C_DE_FZ, C_NIN1,
    C_NOU1, C_CAGE, C_ROT_SPD, C_ETA1, C_RAIL1, C_HOUS_AX2, C_HOUS_AZ2, C_SEAT_AX, C_SEAT_AZ, N_CH,
)
from racewave.simulator.core.vehicle.laws import (  # noqa: F401
    hertz_force, creep_force, mesh_stiffness, mesh_stiffness_cs, torque_at, _point_disp, _add_point_force,
)
from racewave.simulator.core.vehicle.bodies import (  # noqa: F401
    bushing_forces, motor_forces, lumped_bearing_force,
)
from racewave.simulator.core.vehicle.track import (  # noqa: F401
    rail_window, _eta_at, track_forces, wheel_rail_forces,
)
from racewave.simulator.core.vehicle.de_station import (  # noqa: F401
    de_outer_ring, seat_relative, seat_forces, update_ladder, de_kinematics,
)
from racewave.simulator.core.vehicle.forces import (  # noqa: F401
    vehicle_track_forces, accelerations, _scale,
)
from racewave.simulator.core.vehicle.step import (  # noqa: F401
    _store_channels, run_chunk,
)
from racewave.simulator.core.vehicle.fir import (  # noqa: F401
    fir_decimate,
)
