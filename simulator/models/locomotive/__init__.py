"""The locomotive–track coupled model with the traction power path (docs/model.md §1, §2, §4, §5, §6).

One responsibility per module:

* ``sections`` — the frozen, validated configuration sections (one per topic)
* ``config`` — :class:`LocomotiveConfig` (one of each section and the DE bearing), presets, TOML loading
* ``contact`` — wheel–rail contact mechanics: Hertz constant, contact ellipse, Kalker C11 (docs/model.md §2.2, §2.3)
* ``gear`` — spur gear geometry and mesh-stiffness Fourier coefficients (docs/model.md §2.4)
* ``channels`` — the output channel table (name, kernel index, unit, long name, role), declared once
* ``pack`` — packing a configuration into the kernel arrays of :mod:`simulator.core.vehicle`
* ``static`` — static (steady-traction) initialisation by damped Newton (docs/model.md §5.4)
* ``simulate`` — the time loop, anti-alias FIR and decimation, :func:`simulate_locomotive` (docs/model.md §5.1–§5.5)
* ``modes`` — undamped small-oscillation modes about a static state (docs/model.md §7.5)

Physics notes, DOF layout and deviations: ``docs/locomotive.md``. Importing this package does not import
numba (the kernels load on first use).
"""
from __future__ import annotations

from .channels import DETAILED_ONLY, channel_table
from .config import (
    BEARING_SCHEMES, GRAVITY, PRESETS, Bodies, Contact, Gear, Irregularity, Layout, LocomotiveConfig,
    LumpedBearings, Numerics, Operation, Seat, Suspension, Track, Waviness, get_preset, load_config,
)
from .contact import contact_ellipse, hertz_constant, kalker_c11, static_wheel_load
from .gear import gear_geometry
from .modes import linear_modes
from .pack import Model, build_model
from .simulate import locomotive_conditions, run_conditions, simulate_locomotive
from .static import static_state

__all__ = [
    "LocomotiveConfig", "PRESETS", "CHANNELS", "get_preset", "load_config", "simulate_locomotive",
    "contact_ellipse", "kalker_c11", "hertz_constant", "gear_geometry", "build_model", "static_state",
    "linear_modes", "Model", "GRAVITY", "BEARING_SCHEMES", "static_wheel_load", "Operation", "Bodies", "Layout",
    "Suspension", "Gear", "Contact", "Track", "Irregularity", "Waviness", "Numerics", "LumpedBearings", "Seat",
    "channel_table", "DETAILED_ONLY", "locomotive_conditions", "run_conditions",
]


def _V():
    """The kernel module (imports numba); for layout constants in tests and tools."""
    from racewave.simulator.core import vehicle

    return vehicle


def __getattr__(name):
    if name == "CHANNELS":  # built on first access (imports numba): channels.channel_table()
        return channel_table()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
