"""The output channel table of the bearing rig, declared once (name, kernel column of :mod:`simulator.core.rig`,
unit, long name, role), and the selection of a run's channels by name.
"""
from __future__ import annotations

import math

from racewave.diagnostics.errors import InputError


def channel_table(n_rollers: int, roller_loads: str = "all") -> dict:
    """Output channels of the rig, declared once: name → :class:`simulator.channels.Channel` (column of the
    kernel record ``C_*`` of :mod:`simulator.core.rig`, unit, long name, role). Speeds in Hz (the kernel keeps
    rad/s). ``roller_loads`` ("all", "first", "none") says which roller loads ``roller_load_01 …`` follow."""
    from racewave.simulator.channels import Channel
    from racewave.simulator.channels import channel_table as table
    from racewave.simulator.core import rig as kr

    hz = 1.0 / (2.0 * math.pi)
    rows = [
        Channel("rel_disp_x", kr.C_X, "m", "inner-minus-outer ring displacement at the DE bearing, x (forward)",
                "displacement", "x", "de_bearing"),
        Channel("rel_disp_z", kr.C_Z, "m", "inner-minus-outer ring displacement at the DE bearing, z (down)",
                "displacement", "z", "de_bearing"),
        Channel("housing_acc_x", kr.C_AXH, "m/s^2", "housing acceleration at the DE bearing, x (forward)",
                "acceleration", "x", "de_housing"),
        Channel("housing_acc_z", kr.C_AZH, "m/s^2", "housing acceleration at the DE bearing, z (down)",
                "acceleration", "z", "de_housing"),
        Channel("housing_force_x", kr.C_FXH, "N", "force of the DE bearing on the housing, x (forward)", "force",
                "x", "de_bearing"),
        Channel("housing_force_z", kr.C_FZH, "N", "force of the DE bearing on the housing, z (down)", "force",
                "z", "de_bearing"),
        Channel("cage_speed", kr.C_CAGE, "Hz", "cage rotation frequency of the DE bearing", "rotation_frequency",
                "y", "de_cage", hz),
        Channel("shaft_speed", kr.C_SPIN, "Hz", "rotor rotation frequency", "rotation_frequency", "y", "rotor", hz),
    ]
    n_roll = {"all": n_rollers, "first": 1, "none": 0}[roller_loads]
    rows += [Channel(f"roller_load_{j + 1:02d}", kr.N_CH_FIXED + j, "N",
                     f"inner-race contact load of roller {j + 1} of the DE bearing", "force", "normal",
                     f"de_roller_{j + 1:02d}_inner") for j in range(n_roll)]
    return table(rows)


def _select(table: dict, channels, n_rollers: int) -> dict:
    """The channels of ``table`` named in ``channels`` (roller loads of any of the rig's rollers allowed)."""
    full = channel_table(n_rollers, "all")
    out = {}
    for name in channels:
        if name not in full:
            raise InputError(f"channel {name!r} is not an output of the rig; it has {list(full)}")
        out[name] = full[name]
    return out
