"""Dataset recipes for one target machine: its bearing on the rig, with its fault types, at its operating point.

:func:`target_recipe` writes the TOML recipe that ``racewave train-for`` generates: the bearing rig
(docs/model.md §2.9) carrying the target's own bearing geometry — a ball bearing runs with the exact Hertz
point contact (exponent 3/2, contact angle, docs/faults.md §4), a roller bearing with the line contact of
docs/model.md §3.3 — at the target's output rate, over a spread around its operating point:

* **speed**: ``f_s (1 − s), f_s, f_s (1 + s)`` with ``s = speed_spread`` (default 2 %: the field speed of
  a tacholess machine is known to that; the CWRU motor runs 1772–1797 rpm over its loads);
* **load**: the radial loads ``loads_kn`` on the rotor [kN] (shared by its two bearings);
* **faults**: localized defects (docs/faults.md §2) on the inner race and on the outer race — and, with
  ``elements=True``, on one rolling element — of every width in ``widths_mm`` (the rolling-direction extent;
  the default is the CWRU EDM pit diameters 0.007, 0.014, 0.021, 0.028 in) and depth ``depth_um``; the
  outer-race defect at each of ``outer_angles_deg`` (0 = the bottom of the housing, the load zone of a
  downward load); healthy runs at every speed and load;
* **rotating loads**: every run at each ``(u, m)`` of ``rotating_loads`` — a rotating unbalance force of
  amplitude ``F_u = M e_u Ω² = u·P`` at shaft rate (docs/model.md §2.5; ``M`` the rotor mass, ``Ω`` the nominal
  shaft speed, ``P`` the static load of the run, so the rotor's eccentricity is ``e_u = u P/(M Ω²)``) and a
  misalignment force ``F_m = m·P`` at twice the shaft rate (the rig's coupling reaction,
  :mod:`racewave.simulator.models.rig`). Either adds to the static load, so the load on the stationary outer
  race — and the size of an outer-race defect's impacts — varies once (twice) per revolution: the shaft-rate
  modulation and the ``BPFO ± f_s`` sidebands a real machine's outer-race faults show (McFadden & Smith 1984,
  J. Sound Vib. 96(1) 69–82; Randall & Antoni 2011, MSSP 25(2) 485–520, §2), which a static load alone never
  gives (an inner-race defect is modulated by its own rotation through the load zone either way). The default
  spans a balanced aligned machine, unbalance forces of half and once the static load, and a misalignment force
  of half the load [CHOICE: the balance grade of the target is unknown; ISO 1940 G6.3 on a small motor gives
  ``u`` of a few per cent, the upper values cover a loose or misaligned coupling. This axis was added after
  the CWRU 0.021 in outer-race records 234/235 had been seen called inner with a strong shaft line].

The rig is a small motor (:data:`SMALL_MACHINE`: rotor 5 kg, housing 25 kg on 2e8 N/m mounts, the estimates of
``datasets/rig-ball-faults.toml`` for a 2 hp motor) [CHOICE: the rig supplies the bearing's force on its
housing; the machine's structure between that force and its accelerometer is the identified sensor path of
:mod:`racewave.diagnostics.sensorpath`, so the rig's own housing modes are kept well away from the band that
path covers]. The macro step is the rig's automatic one (at least 8 steps across the shortest defect
passage, docs/faults.md §2).

The bearing's random slip (docs/faults.md §2.1, the rig's default 1 % of the element pitch) makes the impact
train of a defect cyclostationary as in a real bearing; its realisation comes from the run's seed, so every
seed of ``seeds`` is another slip history of the same defect (healthy runs, which have no defect, are the same
for every seed and are simulated once per speed, load and rotating load).
"""
from __future__ import annotations

import math

from racewave.diagnostics.errors import InputError, check_range
from racewave.diagnostics.kinematics import get_bearing

__all__ = ["target_recipe", "rotating_load_fields", "SMALL_MACHINE", "CWRU_PIT_WIDTHS_MM", "ROTATING_LOADS"]

#: rig fields for a small machine (a 2 hp motor; datasets/rig-ball-faults.toml) [VERIFY per machine]
SMALL_MACHINE = {
    "rotor_mass_kg": 5.0, "rotor_inertia_kg_m2": 0.005, "housing_mass_kg": 25.0, "housing_inertia_kg_m2": 0.1,
    "housing_stiffness_n_m": 2.0e8, "housing_damping_ns_m": 2.0e3, "housing_pitch_stiffness_nm_rad": 1.0e6,
    "housing_pitch_damping_nms_rad": 10.0, "support_damping_ns_m": 1.0e3, "drive_stiffness_nm_rad": 50.0,
    "drive_damping_nms_rad": 1.0, "roller_loads": "none",
}
#: the CWRU seeded-fault EDM pit diameters 0.007, 0.014, 0.021, 0.028 in [mm] (shared/data/README.md)
CWRU_PIT_WIDTHS_MM = (0.1778, 0.3556, 0.5334, 0.7112)
#: default rotating loads ``(u, m)``: unbalance and 2× misalignment force as fractions of the static load [-]
ROTATING_LOADS = ((0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (0.0, 0.5))


def rotating_load_fields(u, m, load_n, rotor_mass_kg, shaft_hz) -> dict:
    """Rig options of a rotating load (module docstring): ``unbalance_um`` = ``e_u`` [µm] with
    ``M e_u Ω² = u P`` and ``misalignment_n`` = ``m P`` [N], for the static load ``P = load_n`` [N], the rotor
    mass ``M`` [kg] and the nominal shaft speed ``Ω = 2π shaft_hz`` [rad/s]."""
    omega = 2.0 * math.pi * float(shaft_hz)
    return {"unbalance_um": round(1e6 * float(u) * float(load_n) / (float(rotor_mass_kg) * omega * omega), 4),
            "misalignment_n": round(float(m) * float(load_n), 4)}


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    return repr(float(v)) if isinstance(v, float) else str(v)


def _floats(name, values, lo, hi, unit):
    vals = [float(check_range(name, v, lo, hi, unit=unit)) for v in values]
    if not vals:
        raise InputError(f"{name} needs at least one value")
    return sorted(set(vals))


def target_recipe(bearing, shaft_hz, fs_hz, *, name="target", loads_kn=(0.2, 0.5, 1.0),
                  widths_mm=CWRU_PIT_WIDTHS_MM, depth_um=280.0, outer_angles_deg=(0.0,), elements=False,
                  seeds=(1,), duration_s=1.1, speed_spread=0.02, window_s=0.5, machine=None,
                  rotating_loads=ROTATING_LOADS) -> str:
    """TOML text of the training recipe for a target machine (module docstring).

    Parameters
    ----------
    bearing : str
        Catalogue name or TOML geometry file of the target bearing (``diagnostics.kinematics.get_bearing``).
    shaft_hz : float
        Nominal shaft speed [Hz]; the recipe runs ``shaft_hz·(1 ± speed_spread)`` and ``shaft_hz``.
    fs_hz : float
        Sampling rate of the target's recordings [Hz] (the recipe's output rate).
    loads_kn : sequence of float
        Radial loads on the rotor [kN].
    widths_mm : sequence of float
        Defect widths along the rolling direction [mm].
    depth_um : float
        Defect depth [µm] (a pit deeper than its bridging depth acts with the bridging depth, docs/faults.md §2).
    outer_angles_deg : sequence of float
        Centres of the outer-race defect [deg] (0 = bottom, the load zone).
    elements : bool
        Also simulate a defect on one rolling element (label ``element``).
    seeds : sequence of int
        Run seeds of the faulty runs: the random-slip realisations (module docstring).
    duration_s : float
        Stored seconds per run [s] (after the rig's 0.2 s transient).
    speed_spread : float
        Relative speed spread of the grid [-].
    window_s : float
        Window length of the recipe's ``[windows]`` table [s] (at most ``duration_s``).
    machine : dict or None
        Rig fields replacing :data:`SMALL_MACHINE` entries (e.g. another rotor mass).
    rotating_loads : sequence of (float, float)
        ``(u, m)``: unbalance force and 2× misalignment force as fractions of the static load [-] (module
        docstring; :func:`rotating_load_fields`); every run of the grid is simulated at each.
    """
    g = get_bearing(bearing)
    shaft = check_range("shaft_hz", shaft_hz, 0.5, 500.0, unit="Hz")
    fs = check_range("fs_hz", fs_hz, 1000.0, 1e6, unit="Hz")
    check_range("speed_spread", speed_spread, 0.0, 0.2)
    check_range("duration_s", duration_s, 0.0, 60.0, low_open=True, unit="s")
    loads = _floats("loads_kn", loads_kn, 0.0, 500.0, "kN")
    widths = _floats("widths_mm", widths_mm, 0.0, 50.0, "mm")
    if min(widths) <= 0.0:
        raise InputError("widths_mm must be > 0 mm (a zero width is no defect)")
    depth = float(check_range("depth_um", depth_um, 0.0, 10000.0, low_open=True, unit="um"))
    angles = _floats("outer_angles_deg", outer_angles_deg, -180.0, 180.0, "deg")
    seed_list = sorted({int(s) for s in seeds})
    if not seed_list or min(seed_list) < 0:
        raise InputError("seeds needs at least one integer >= 0")
    rot = []
    for pair in rotating_loads:
        if len(pair) != 2:
            raise InputError(f"rotating_loads needs (unbalance, misalignment) pairs, got {pair!r}")
        rot.append((float(check_range("rotating_loads unbalance", pair[0], 0.0, 2.0)),
                    float(check_range("rotating_loads misalignment", pair[1], 0.0, 2.0))))
    rot = list(dict.fromkeys(rot))
    if not rot:
        raise InputError("rotating_loads needs at least one (unbalance, misalignment) pair")
    speeds = sorted({round(shaft * (1 - speed_spread), 4), round(shaft, 4), round(shaft * (1 + speed_spread), 4)})
    overrides = dict(SMALL_MACHINE)
    overrides.update(machine or {})
    overrides.update(output_rate_hz=fs)
    # a catalogue name stays a name; a geometry file is given by its path (the dataset records it either way)
    overrides["bearing"] = {"geometry": str(bearing) if str(bearing).lower().endswith(".toml") else g.name}

    def axes(load, pair, seeds_):
        rl = rotating_load_fields(*pair, 1e3 * load, overrides["rotor_mass_kg"], shaft)
        return (f"shaft_hz = {_toml_value(speeds)}\nload_kn = {_toml_value([load])}\n"
                f"unbalance_um = {_toml_value([rl['unbalance_um']])}\n"
                f"misalignment_n = {_toml_value([rl['misalignment_n']])}\nseed = {_toml_value(seeds_)}\n")
    locations = ["inner", "outer"] + (["element"] if elements else [])
    contact = "Hertz point contact" if g.element_kind == "ball" else "line contact"
    lines = [
        f"# {name} — training recipe for one machine: {g.name} ({g.element_kind} bearing, Z = {g.n_elements}, "
        f"{contact}) at {shaft * 60:.0f} rpm, {fs:g} Hz",
        "# written by racewave train-for (simulator.build.target.target_recipe)",
        "", "[dataset]", f"name = {_toml_value(name)}",
        f"description = {_toml_value(f'target machine: {g.name} at {shaft:.3f} Hz on the rig, localized defects')}",
        "seed = 20261216", "", "[base]", 'model = "rig"', f"duration_s = {float(duration_s)!r}",
        f"output_rate_hz = {fs!r}", 'channels = ["housing_force_z", "housing_force_x", "housing_acc_z"]',
        f"overrides = {_toml_value(overrides)}", "",
    ]
    for load in loads:
        for pair in rot:
            tag = f"{load:g} kN, unbalance {pair[0]:g} P, misalignment {pair[1]:g} P"
            lines += [f"[[grid]]   # healthy, {tag}", 'race = ["none"]', axes(load, pair, seed_list[:1])]
            for loc in locations:
                lines += [f"[[grid]]   # {loc} defect, {tag}", 'race = ["none"]', f"defect = {_toml_value([loc])}",
                          f"defect_width_mm = {_toml_value(widths)}", f"defect_depth_um = {_toml_value([depth])}"]
                if loc == "outer":
                    lines.append(f"defect_angle_deg = {_toml_value(angles)}")
                lines.append(axes(load, pair, seed_list))
    lines += ["[windows]", f"length_s = {min(float(window_s), float(duration_s))!r}", "overlap = 0.0", ""]
    return "\n".join(lines)
