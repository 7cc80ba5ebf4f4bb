"""Training recipe for one target machine (simulator.build.target) and the path-invariant feature set of the
machine models: the recipe simulates the target's own bearing with its contact law and localized defects of the
given sizes around its operating point; the features a machine model reads do not depend on the path's shape."""
import math
from collections import Counter

import numpy as np
import pytest

from racewave.diagnostics.errors import InputError
from racewave.diagnostics.features import WavinessFeatures, window_table
from racewave.diagnostics.kinematics import bearing_frequencies, get_bearing
from racewave.simulator.build.recipe import parse_recipe
from racewave.simulator.build.target import (CWRU_PIT_WIDTHS_MM, ROTATING_LOADS, SMALL_MACHINE,
                                             rotating_load_fields, target_recipe)
from racewave.simulator.core import rig as kr
from racewave.simulator.build.tasks import simulate_arguments, task_payload
from racewave.diagnostics.envelope import squared_envelope_spectrum
from racewave.diagnostics.harmonics import line_prominence
from racewave.simulator.models.rig import STEPS_PER_DEFECT, RigModel, _resolve, rig_options, simulate_rig

CWRU_HZ = 1797.0 / 60.0


def _rigs(recipe):
    out = []
    for task in recipe.tasks:
        config, overrides = simulate_arguments(task_payload(recipe, task))
        out.append((task.conditions, rig_options(_resolve(config), **overrides)))
    return out


def test_cwru_recipe_is_the_ball_bearing_with_its_pits_around_the_operating_point():
    recipe = parse_recipe(target_recipe("skf-6205", CWRU_HZ, 12000.0, seeds=(1, 2)))
    # 3 speeds x 3 loads x 4 rotating loads x (healthy + inner and outer pits of the four CWRU diameters x 2 slip
    # seeds)
    n_rot = len(ROTATING_LOADS)
    assert recipe.n_tasks == 3 * 3 * n_rot * (1 + 2 * 2 * len(CWRU_PIT_WIDTHS_MM)) == 612
    kinds = Counter(t.conditions.get("defect", "none") for t in recipe.tasks)
    assert kinds == {"none": 9 * n_rot, "inner": 72 * n_rot, "outer": 72 * n_rot}
    seeds = {k: sorted({t.conditions["seed"] for t in recipe.tasks if t.conditions.get("defect", "none") == k})
             for k in kinds}
    assert seeds == {"none": [1], "inner": [1, 2], "outer": [1, 2]}  # a healthy run has no slip to draw
    assert parse_recipe(target_recipe("skf-6205", CWRU_HZ, 12000.0)).n_tasks == 612 // 2 + 9 * n_rot // 2
    speeds = sorted({t.conditions["shaft_hz"] for t in recipe.tasks})
    assert speeds == pytest.approx([CWRU_HZ * 0.98, CWRU_HZ, CWRU_HZ * 1.02], abs=1e-4)
    widths = sorted({t.conditions["defect_width_mm"] for t in recipe.tasks if "defect_width_mm" in t.conditions})
    assert widths == pytest.approx([0.007 * 25.4, 0.014 * 25.4, 0.021 * 25.4, 0.028 * 25.4], rel=1e-4)
    geo = get_bearing("skf-6205")
    for cond, rig in _rigs(recipe):
        b = rig.bearing
        # the target's own bearing: 9 balls with the Hertz point-contact law, at the machine's output rate
        assert b.is_ball and b.exponent == 1.5 and b.n_rollers == geo.n_elements
        assert b.geometry.element_diameter_m == pytest.approx(geo.element_diameter_m)
        assert rig.output_rate_hz == 12000.0
        if cond.get("defect", "none") != "none":
            # the automatic step resolves the shortest passage over the pit (docs/faults.md §2)
            assert rig.shortest_defect_passage_s() / rig.macro_step_s >= STEPS_PER_DEFECT - 1e-9
            assert rig.radial_load_n == pytest.approx(1e3 * cond["load_kn"])
            assert b.random_slip == 0.01 and rig.seed == cond["seed"]  # docs/faults.md §2.1
        # the rotating loads: unbalance force M e_u Ω² and 2x misalignment force as fractions of the static load
        omega = 2 * math.pi * CWRU_HZ
        u = rig.rotor_mass_kg * rig.unbalance_eccentricity_m * omega ** 2 / rig.radial_load_n
        m = rig.misalignment_force_n / rig.radial_load_n
        assert min(abs(u - a) + abs(m - b) for a, b in ROTATING_LOADS) < 1e-6
        assert rig.pack()[kr.G_UNBALANCE] == pytest.approx(rig.rotor_mass_kg * rig.unbalance_eccentricity_m)
        assert cond["unbalance_um"] == pytest.approx(1e6 * rig.unbalance_eccentricity_m)
    pairs = Counter((round(t.conditions["unbalance_um"] * 1e-6 * 5.0 * (2 * math.pi * CWRU_HZ) ** 2
                           / (1e3 * t.conditions["load_kn"]), 6), round(t.conditions["misalignment_n"]
                                                                       / (1e3 * t.conditions["load_kn"]), 6))
                    for t in recipe.tasks)
    assert set(pairs) == set(ROTATING_LOADS) and len(set(pairs.values())) == 1  # every run at every rotating load


def test_outer_pit_angles_elements_and_a_roller_bearing_target():
    text = target_recipe("mfpt-nice", 25.0, 48828.0, loads_kn=(0.7,), widths_mm=(0.5,), outer_angles_deg=(0.0, 30.0),
                         elements=True)
    recipe = parse_recipe(text)
    kinds = Counter(t.conditions.get("defect", "none") for t in recipe.tasks)
    assert kinds == {"none": 3 * 4, "inner": 3 * 4, "outer": 6 * 4, "element": 3 * 4}
    assert sorted({t.conditions.get("defect_angle_deg") for t in recipe.tasks if t.conditions.get("defect") == "outer"}) \
        == [0.0, 30.0]
    # the rig's output rate is the machine's, and the step an integer fraction of it
    for _, rig in _rigs(recipe)[:4]:
        assert rig.output_rate_hz == 48828.0 and rig.decimation >= 1
        assert 1.0 / (rig.macro_step_s * rig.decimation) == pytest.approx(48828.0)
    # a roller bearing keeps its line contact (P-Eq.(1), n = 10/9); a traction motor's rotor and housing replace
    # the small machine's (the rig's own defaults, docs/model.md §6)
    big = {"rotor_mass_kg": 700.0, "rotor_inertia_kg_m2": 15.0, "housing_mass_kg": 2100.0,
           "housing_inertia_kg_m2": 250.0, "housing_stiffness_n_m": 1.0e9, "support_damping_ns_m": 6.0e4}
    rec = parse_recipe(target_recipe("hx-traction-motor-de", 29.5, 20000.0, loads_kn=(5.0,), widths_mm=(1.0,),
                                     machine=big))
    _, rig = _rigs(rec)[0]
    assert not rig.bearing.is_ball and rig.bearing.exponent == pytest.approx(10.0 / 9.0)
    assert "line contact" in target_recipe("hx-traction-motor-de", 29.5, 20000.0)


@pytest.mark.parametrize("kw, match", [({"widths_mm": (0.0,)}, "widths_mm"), ({"loads_kn": ()}, "loads_kn"),
                                       ({"speed_spread": 0.5}, "speed_spread"), ({"depth_um": 0.0}, "depth_um"),
                                       ({"rotating_loads": ()}, "rotating_loads"),
                                       ({"rotating_loads": ((0.5,),)}, "rotating_loads"),
                                       ({"rotating_loads": ((3.0, 0.0),)}, "unbalance")])
def test_recipe_bad_input(kw, match):
    with pytest.raises(InputError, match=match):
        target_recipe("skf-6205", CWRU_HZ, 12000.0, **kw)
    with pytest.raises(InputError):
        target_recipe("no-such-bearing", CWRU_HZ, 12000.0)


def _impulse_train(fs, f_imp, n, res_hz, gain, rng):
    """Decaying resonance bursts at rate ``f_imp`` [Hz] plus white noise; ``gain`` scales the whole signal."""
    t = np.arange(n) / fs
    x = 0.3 * rng.standard_normal(n)
    for t0 in np.arange(0.0, n / fs, 1.0 / f_imp):
        m = t >= t0
        x[m] += np.exp(-(t[m] - t0) * 600.0) * np.sin(2 * np.pi * res_hz * (t[m] - t0))
    return gain * x


def test_path_invariant_features_ignore_the_path_and_keep_the_envelope_lines():
    fs, n = 12000.0, 6000
    fe = WavinessFeatures(bearing="skf-6205", pinion_teeth=None, feature_set="path-invariant")
    bpfo = bearing_frequencies("skf-6205", CWRU_HZ).bpfo_hz
    rng = np.random.default_rng(5)
    a = _impulse_train(fs, bpfo, n, 3000.0, 1.0, rng)
    b = _impulse_train(fs, bpfo, n, 3000.0, 1.0, np.random.default_rng(5))
    b = 50.0 * b  # another sensor gain
    table = window_table(np.stack([a, b]), fs, CWRU_HZ)
    F = fe.fit(table).transform(table)
    names = set(F.columns)
    assert {"kurtosis", "crest", "ses_rpfo_h1_prom_db", "rpfo_h01_prom_db", "ses_kurtosis"} <= names
    assert not any(c.startswith(("band_", "rms_")) or c.endswith(("_level_db", "_energy_db")) for c in names)
    full = WavinessFeatures(bearing="skf-6205", pinion_teeth=None).fit(table).transform(table)
    assert set(F.columns) < set(full.columns) and np.array_equal(F.to_numpy(), full[F.columns].to_numpy())
    # gain-free: the same signal at 50x the gain has the same features (to rounding)
    np.testing.assert_allclose(F.iloc[0].to_numpy(), F.iloc[1].to_numpy(), rtol=1e-9, atol=1e-9)
    # the outer-race impact rate stands out of the envelope spectrum
    assert F["ses_rpfo_h1_prom_db"].iloc[0] > 10.0
    with pytest.raises(InputError, match="feature_set"):
        WavinessFeatures(bearing="skf-6205", feature_set="some").fit(table)
    assert math.isfinite(F["kurtosis"].iloc[0])


def _small_rig(**kw):
    return RigModel.from_dict({**SMALL_MACHINE, "output_rate_hz": 12000.0, "bearing": {"geometry": "skf-6205"},
                               "duration_s": 1.0, **kw})


def _line(x, fs, f_hz):
    """Complex amplitude of ``x`` at ``f_hz`` over whole periods [units of x]."""
    n = int(round(int(f_hz * x.size / fs) / f_hz * fs))
    t = np.arange(n) / fs
    return 2.0 * np.mean(x[:n] * np.exp(-2j * np.pi * f_hz * t))


@pytest.mark.parametrize("u, m", [(0.5, 0.0), (0.0, 0.5)])
def test_rotating_loads_are_the_closed_form_forces(u, m):
    """The unbalance force M e_u Ω² (docs/model.md §2.5) at shaft rate and the misalignment force F_m at twice it,
    circular (same amplitude in x and z): below the rotor–bearing resonance the DE bearing carries half of each
    (the NDE bearing has the same geometry), to the dynamic amplification 1/(1 − (kΩ)²/ω_n²) of the k-th
    harmonic (rotor–bearing mode near 0.56 kHz: 0.3 % at Ω, 1.1 % at 2Ω)."""
    P = 500.0
    fields_ = rotating_load_fields(u, m, P, SMALL_MACHINE["rotor_mass_kg"], CWRU_HZ)
    assert fields_["unbalance_um"] * 1e-6 * 5.0 * (2 * math.pi * CWRU_HZ) ** 2 == pytest.approx(u * P, rel=1e-6)
    assert fields_["misalignment_n"] == pytest.approx(m * P)
    res = simulate_rig(_small_rig(), shaft_hz=CWRU_HZ, load_kn=P * 1e-3, channels=["housing_force_z", "housing_force_x"],
                       **fields_)
    for k, F in ((1, u * P), (2, m * P)):
        for ch in ("housing_force_z", "housing_force_x"):
            a = abs(_line(res.signals[ch], 12000.0, k * CWRU_HZ))
            # the other harmonic: only the nonlinear contact law's distortion, below 1 % of the static load
            assert a == pytest.approx(F / 2, rel=0.02, abs=0.01 * P), (k, ch, a)


def test_unbalance_modulates_outer_race_impacts_at_shaft_rate():
    """An outer-race pit in the load zone under a static load gives BPFO in the squared envelope spectrum without
    shaft-rate sidebands; an unbalance force of half the load adds the line at f_s and the sidebands BPFO ± f_s,
    spaced by f_s (McFadden & Smith 1984); a 2x misalignment force gives the line at 2 f_s instead."""
    fs = 12000.0
    f = bearing_frequencies("skf-6205", CWRU_HZ)
    P = 500.0
    found = {}
    for name, (u, m) in {"static": (0.0, 0.0), "unbalance": (0.5, 0.0), "misaligned": (0.0, 0.5)}.items():
        res = simulate_rig(_small_rig(), shaft_hz=CWRU_HZ, load_kn=P * 1e-3, defect="outer", defect_width_mm=0.5334,
                           defect_depth_um=280.0, channels=["housing_force_z"],
                           **rotating_load_fields(u, m, P, 5.0, CWRU_HZ))
        x = res.signals["housing_force_z"]
        freq, ses = squared_envelope_spectrum(x - x.mean(), fs, band=(0.15 * fs, 0.45 * fs))[:2]
        lines = np.array([CWRU_HZ, 2 * CWRU_HZ, f.bpfo_hz, f.bpfo_hz - CWRU_HZ, f.bpfo_hz + CWRU_HZ])
        r = line_prominence(freq, ses[None, :], lines, tolerance=0.02, floor_width=4.0, min_bins=2)
        found[name] = (r["prominence_db"][0], r["found_hz"][0])
    for name in found:
        assert found[name][0][2] > 30.0  # BPFO itself, every time
    static, unb, mis = found["static"][0], found["unbalance"][0], found["misaligned"][0]
    assert max(static[0], static[3], static[4]) < 12.0
    assert min(unb[0], unb[3], unb[4]) > 25.0
    assert mis[1] > 25.0 and mis[0] < 12.0
    hz = found["unbalance"][1]
    df = 12000.0 / (x.size - x.size % 2)  # bin spacing of the SES [Hz]
    assert hz[4] - hz[2] == pytest.approx(CWRU_HZ, abs=1.5 * df) and hz[2] - hz[3] == pytest.approx(CWRU_HZ, abs=1.5 * df)
    assert hz[0] == pytest.approx(CWRU_HZ, abs=1.5 * df)


def test_envelope_feature_set_is_the_shape_and_squared_envelope_part_of_the_path_invariant_one():
    fs, n = 12000.0, 6000
    bpfo = bearing_frequencies("skf-6205", CWRU_HZ).bpfo_hz
    a = _impulse_train(fs, bpfo, n, 3000.0, 1.0, np.random.default_rng(7))
    table = window_table(np.stack([a, 20.0 * a]), fs, CWRU_HZ)
    env = WavinessFeatures(bearing="skf-6205", pinion_teeth=None, feature_set="envelope").fit(table)
    inv = WavinessFeatures(bearing="skf-6205", pinion_teeth=None, feature_set="path-invariant").fit(table)
    E, P = env.transform(table), inv.transform(table)
    names = set(E.columns)
    assert names < set(P.columns)
    assert names == {"crest", "kurtosis", "skewness", "ppv_over_rms", "ses_kurtosis"} | {
        c for c in P.columns if c.startswith("ses_") and c.endswith("_prom_db")}
    assert {"ses_shaft_h1_prom_db", "ses_rpfo_h1_prom_db", "ses_wpf_h1_prom_db"} <= names
    assert not any(c.startswith(("rpfo_", "wpf_", "shaft_")) for c in names)  # no raw-spectrum line
    np.testing.assert_allclose(E.iloc[0].to_numpy(), E.iloc[1].to_numpy(), rtol=1e-9, atol=1e-9)  # gain-free
    np.testing.assert_array_equal(E.to_numpy(), P[E.columns].to_numpy())
    assert E["ses_rpfo_h1_prom_db"].iloc[0] > 10.0 and E["ses_wpf_h1_prom_db"].iloc[0] < 6.0
