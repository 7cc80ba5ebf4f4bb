"""Bearing test rig: a rotor on the detailed drive-end bearing and a lumped non-drive-end bearing.

The rig is the smallest outer model that exercises the detailed bearing exactly as the locomotive does
(same kernels, same macro-step coupling, docs/model.md §5.3):

* rotor: translation ``x_r, z_r`` [m] and spin ``θ = Ω t + θ̃`` [rad]; mass ``M`` [kg], polar inertia ``I_p``
  [kg·m²]; driven at the given shaft speed ``Ω`` through a torsional coupling (stiffness ``k_d`` [N·m/rad],
  damping ``c_d`` [N·m·s/rad]) from a constant-speed drive; constant radial force ``P`` in the direction
  ``load_angle`` (measured like σ: from +z, downward, toward +x), an optional rotating unbalance force
  ``M e_u θ̇² e_r(θ)`` (docs/model.md §2.5, ``e_r(θ) = (sin θ, cos θ)``) and an optional misalignment force
  ``F_m e_r(2θ)``: the twice-per-revolution reaction of a flexible coupling to a misaligned shaft, the
  dominant 2× harmonic of misalignment (Sekhar & Prabhu 1995, J. Sound Vib. 185(4) 655–671; review: Kumar,
  Sathujoda & Ranjan 2021, J. Vibroeng.) [CHOICE: one harmonic of constant amplitude]. The rotor weight is part of ``P`` (no separate gravity on the rotor). The rotor has
  no tilt, so both bearings see the same relative displacement and the DE bearing carries about half of
  ``P`` (the NDE bearing has the same geometry);
* DE bearing: :mod:`simulator.core.bearing` detailed model (:class:`~simulator.models.bearing.BearingModel`:
  any catalogue or TOML geometry, cylindrical rollers or balls, with waviness spectra and localized defects,
  docs/faults.md; the fault options of :func:`rig_options` set them in edge units),
  with a viscous support damper ``c_s`` between rotor and housing in parallel (rig choice [CHOICE]: the
  detailed bearing has no contact damping (P §2.2) and the lumped one only 2e3 N·s/m of numerical damping
  (docs/model.md §2.9), which leaves the rotor–bearing mode with ζ ≈ 0.1 %: the start-up transient then rings
  through the whole run and the RMS depends on it; the default 6e4 N·s/m gives ζ ≈ 2 %);
* NDE bearing: the lumped "kinematic" law of docs/model.md §2.9 with the same geometry and ``K_e``;
* housing: fixed, or rigid body ``x_h, z_h, β_h`` on springs (defaults: motor-suspension values of docs/model.md §6,
  ``k = 1e9`` N/m, ``c = 2e4`` N·s/m in x and z; pitch ``1e7`` N·m/rad, ``2e4`` N·m·s/rad; mass 2100 kg,
  pitch inertia 250 kg·m²); both bearings act on it at its centre (on the rotor axis).

Integration: Zhai's explicit two-step method for the 6 outer DOFs with macro step ``Δt`` (docs/model.md §5.1);
the bearing states by ``min_substeps`` (default 1) linearly implicit ROS2 sub-steps per macro step
(``bearing_scheme = "semi-implicit"``, default; :func:`simulator.core.bearing.advance_bearing_semi`: the stiff
traction relaxation of the roller rates is linearised and solved implicitly, so it no longer limits the step)
or by classical RK4 sub-steps (``"rk4"``, the reference of docs/model.md §5.3), ``n_sub = max(min_substeps,
ceil(Δt λ/ρ))`` chosen per macro step from the traction relaxation rate λ
(:func:`simulator.core.bearing.bearing_stiff_rate`). The two agree to ≤ 1e-4 in housing RMS on the cases of
``tests/validation/test_rig_convergence.py`` (healthy, inner/outer 17, inner 34 at 40 kN, 150 kN). Start from the static
equilibrium with the rollers at their kinematic positions (docs/model.md §5.4); the first ``transient_s`` are
discarded.

Outputs (:class:`simulator.result.RunResult`), computed every macro step and anti-aliased to
``output_rate_hz`` with a polyphase FIR (``scipy.signal.resample_poly``): relative displacement, housing
acceleration, DE force on the housing, cage and shaft speed, per-roller inner contact loads; see
:data:`CHANNELS`.

One responsibility per module, the public names re-exported here: ``config`` (:class:`RigModel`, the
edge-unit options :func:`rig_options`), ``channels`` (the output channel table), ``static`` (the static
equilibrium, docs/model.md §5.4), ``simulate`` (the time loop :func:`integrate_rig`, :func:`simulate_rig` and
the run's condition variables), ``reference`` (the whole rig by ``solve_ivp``, the check of the scheme).

Step size (``benchmarks/bearing_rig.py --quick`` prints the convergence check and the real-time factors;
figures in the README): the default macro step 2.5e-5 s (40 kHz; one semi-implicit sub-step at any load;
the RK4 reference needs one sub-step up to ≈ 15 kN on the DE bearing and more above) changes the
housing-acceleration RMS by < 1 % when halved (0.04–0.61 %). The wavy cases cost more per step, for the
stiffness excitation's logarithms (docs/model.md §3.5).
"""
from __future__ import annotations

from racewave.simulator.models.rig.channels import channel_table  # noqa: F401
from racewave.simulator.models.rig.config import (  # noqa: F401
    MAX_COMPUTE_RATE_HZ, MIN_COMPUTE_RATE_HZ, STEPS_PER_DEFECT, RigModel, _resolve, rig_options,
)
from racewave.simulator.models.rig.simulate import (  # noqa: F401
    integrate_rig, rig_conditions, run_conditions, simulate_rig,
)
from racewave.simulator.models.rig.static import static_equilibrium  # noqa: F401

__all__ = ["RigModel", "simulate_rig", "static_equilibrium", "CHANNELS", "channel_table", "rig_options",
           "run_conditions", "rig_conditions"]

#: bearing rig channels without the per-roller loads (``channel_table(Z, "none")``), as a lazy module
#: attribute ``CHANNELS`` (building the table imports the rig kernels)


def __getattr__(name):
    if name == "CHANNELS":
        return channel_table(0, "none")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
