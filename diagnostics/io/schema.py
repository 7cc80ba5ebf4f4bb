"""The racewave HDF5 dataset schema: names, units and version, as pure constants.

Owned by the base layer: the reader (:mod:`racewave.diagnostics.io.dataset`) and the record reader
(:mod:`racewave.diagnostics.io.hdf5`) live beside it; the simulator's writer (:mod:`racewave.simulator.io.hdf5`)
imports it. This module imports
nothing but the standard library, so reading a dataset never pays for numba or the models.

Layout of one file (schema 1.x; datasets/README.md is the dataset card that explains every label)::

    /                       root attributes: ATTR_* below (schema, provenance, recipe, checksum, windows)
    /run        (run)       int64 dimension scale, 0 .. n_runs-1
    /channel    (channel)   str dimension scale, channel names
    /time       (time)      float64 dimension scale [s], simulated time of each stored sample
    /signals    (run, channel, time)   float64 or float32, chunked (1, 1, <=65536), gzip + shuffle
    /channel_units     (channel)  str, unit of each channel ("m/s^2", "N", "Hz", ...)
    /channel_long_name (channel)  str
    /channel_quantity  (channel)  str, role: what is measured (QUANTITIES; schema >= 1.1)
    /channel_axis      (channel)  str, role: direction (AXES; schema >= 1.1)
    /channel_station   (channel)  str, role: where on the machine ("de_housing", "rotor", ...; schema >= 1.1)
    /<condition>       (run)      one 1-D dataset per entry of CONDITIONS

Every dataset carries ``units`` and ``long_name`` attributes. Signals of a run whose ``status`` is
not ``"ok"`` are all zeros (the HDF5 fill value) and must be ignored; they are never NaN.

Minor versions (additive; a reader of 1.x reads every 1.y): 1.1 adds the channel roles
(``channel_quantity``, ``channel_axis``, ``channel_station``; one unit per quantity, :data:`QUANTITIES`) and
the condition variable ``pinion_teeth``; a 1.0 file has neither (the reader reports roles for the channel
names the 1.0 writers used, :data:`LEGACY_CHANNEL_ROLES`, and ``pinion_teeth`` as missing).
"""

#: Value of :data:`ATTR_SCHEMA` in every racewave dataset file.
SCHEMA_NAME = "racewave-dataset"
#: ``"major.minor"``; readers refuse another major, accept any minor (minor = additive changes only).
SCHEMA_VERSION = "1.2"  # 1.1: channel roles, pinion_teeth; 1.2: fault conditions (defect*, spectrum_*, kind, bearing, element_kind)
SCHEMA_MAJOR = 1

# --- root attributes -------------------------------------------------------------------------------
ATTR_SCHEMA = "racewave_schema"
ATTR_SCHEMA_VERSION = "racewave_schema_version"
ATTR_TITLE = "title"
ATTR_CODE_VERSION = "code_version"              # racewave distribution version
ATTR_GIT_COMMIT = "git_commit"                  # commit of the source tree that wrote the file ("unknown")
ATTR_SOFTWARE = "software_versions"             # JSON: python, numpy, h5py, numba, scipy versions
ATTR_CREATED = "created_utc"                    # ISO-8601 UTC time the file was finalised (provenance only)
ATTR_RECIPE = "recipe_toml"                     # the recipe text verbatim ("" for a single simulate run)
ATTR_RECIPE_SHA256 = "recipe_sha256"            # sha256 hex of the recipe bytes (UTF-8)
ATTR_RECIPE_NAME = "recipe_name"
ATTR_SEED = "seed"                              # root seed of every per-run random stream
ATTR_MODEL = "model"                            # "rig" or "locomotive"
ATTR_FS = "fs_hz"                               # output sampling rate [Hz]
ATTR_T0 = "t0_s"                                # simulated time of the first stored sample [s]
ATTR_N_RUNS = "n_runs"
ATTR_N_OK = "n_runs_ok"
ATTR_N_FAILED = "n_runs_failed"                 # diverged + failed
ATTR_COMPLETE = "complete"                      # 1 only when every run of the grid is stored
ATTR_CHECKSUM = "checksum"                      # sha256 over (run, status, per-run checksum) of all runs
ATTR_CHECKSUM_ALGORITHM = "checksum_algorithm"
ATTR_WINDOW_LENGTH = "window_length_s"          # ML window length [s] (0 = whole run)
ATTR_WINDOW_OVERLAP = "window_overlap"          # ML window overlap, fraction in [0, 1)
ATTR_SENSOR = "sensor_model"                    # JSON of the sensor model applied after simulation
ATTR_DTYPE = "signal_dtype"

CHECKSUM_ALGORITHM = "sha256 of the run's [channel, time] block, C order, little-endian stored dtype"

# --- datasets --------------------------------------------------------------------------------------
DIM_RUN = "run"
DIM_CHANNEL = "channel"
DIM_TIME = "time"
SIGNALS = "signals"
CHANNEL_UNITS = "channel_units"
CHANNEL_LONG_NAME = "channel_long_name"
CHANNEL_QUANTITY = "channel_quantity"
CHANNEL_AXIS = "channel_axis"
CHANNEL_STATION = "channel_station"
SIGNAL_CHUNK_SAMPLES = 65536
SIGNAL_COMPRESSION = "gzip"
SIGNAL_COMPRESSION_LEVEL = 1  # simulated floats barely compress: level 1 gives ~ the ratio of 4, faster

DIMENSION_ATTRS = {
    DIM_RUN: ("1", "run index"),
    DIM_CHANNEL: ("1", "output channel name"),
    DIM_TIME: ("s", "simulated time of the sample"),
}
SIGNALS_LONG_NAME = "simulated sensor signals (unit per channel in channel_units)"
SIGNALS_UNITS = "see channel_units"

# --- channel roles (schema >= 1.1) ------------------------------------------------------------------
#: quantity -> its one unit in every racewave model (a writer refuses a channel in another unit)
QUANTITIES = {
    "acceleration": "m/s^2",
    "displacement": "m",          # a relative displacement or a deflection
    "force": "N",
    "rotation_frequency": "Hz",   # shaft, rotor and cage speeds
    "irregularity": "m",          # track profile under a wheel (down positive)
}
#: axis values: x forward (longitudinal), z down (vertical), y lateral / about the spin axis, normal = along a
#: contact normal (roller-race loads, wheel-rail loads, the gear mesh line of action)
AXES = ("x", "y", "z", "normal")
CHANNEL_ROLE_DATASETS = {CHANNEL_QUANTITY: "what the channel measures (see QUANTITIES)",
                         CHANNEL_AXIS: "direction of the channel: x, y, z or normal",
                         CHANNEL_STATION: "where the channel is measured (de_housing, de_bearing, rotor, ...)"}

#: roles ``(quantity, axis, station)`` of the channels written by schema 1.0 files, which stored none; rad/s
#: speed channels of 1.0 locomotive files are left without a role (their unit differs from the quantity's)
LEGACY_CHANNEL_ROLES = {
    # bearing rig
    "rel_disp_x": ("displacement", "x", "de_bearing"), "rel_disp_z": ("displacement", "z", "de_bearing"),
    "housing_acc_x": ("acceleration", "x", "de_housing"), "housing_acc_z": ("acceleration", "z", "de_housing"),
    "housing_force_x": ("force", "x", "de_bearing"), "housing_force_z": ("force", "z", "de_bearing"),
    "cage_speed": ("rotation_frequency", "y", "de_cage"), "shaft_speed": ("rotation_frequency", "y", "rotor"),
    # locomotive
    "de_housing_acc_x": ("acceleration", "x", "de_housing"), "de_housing_acc_z": ("acceleration", "z", "de_housing"),
    "de_rotor_rel_x": ("displacement", "x", "de_bearing"), "de_rotor_rel_z": ("displacement", "z", "de_bearing"),
    "de_bearing_force_x": ("force", "x", "de_bearing"), "de_bearing_force_z": ("force", "z", "de_bearing"),
    "de_roller1_inner_force": ("force", "normal", "de_roller_01_inner"),
    "de_roller1_outer_force": ("force", "normal", "de_roller_01_outer"),
    "wheelset1_acc_x": ("acceleration", "x", "wheelset1"), "wheelset1_acc_z": ("acceleration", "z", "wheelset1"),
    "bogie1_acc_x": ("acceleration", "x", "bogie1"), "bogie1_acc_z": ("acceleration", "z", "bogie1"),
    "carbody_acc_x": ("acceleration", "x", "carbody"),
    "carbody_acc_z_front": ("acceleration", "z", "carbody_front"),
    "carbody_acc_z_rear": ("acceleration", "z", "carbody_rear"),
    "motor2_housing_acc_x": ("acceleration", "x", "motor2_de_housing"),
    "motor2_housing_acc_z": ("acceleration", "z", "motor2_de_housing"),
    "irregularity_wheel1": ("irregularity", "z", "wheelset1_contact"),
    "rail_deflection_wheel1": ("displacement", "z", "rail_wheelset1"),
    **{f"mesh_force_{i}": ("force", "normal", f"mesh{i}") for i in range(1, 5)},
    **{f"wheel_rail_force_{i}": ("force", "normal", f"wheelset{i}_contact") for i in range(1, 5)},
    **{f"creep_force_{i}": ("force", "x", f"wheelset{i}_contact") for i in range(1, 5)},
    **{f"roller_load_{j:02d}": ("force", "normal", f"de_roller_{j:02d}_inner") for j in range(1, 100)},
}

# --- run status --------------------------------------------------------------------------------------
STATUS_OK = "ok"
STATUS_DIVERGED = "diverged"      # the integration blew up (SimulationDiverged)
STATUS_FAILED = "failed"          # any other error; failure_reason says which
STATUSES = (STATUS_OK, STATUS_DIVERGED, STATUS_FAILED)

RACES = ("none", "inner", "outer")
#: locations of a localized defect (docs/faults.md §2); ``element`` = one rolling element
DEFECT_LOCATIONS = ("none", "inner", "outer", "element")
#: fault kinds (the ``kind`` condition): no fault, race waviness (single order and/or spectrum), a localized
#: defect, or both at once
FAULT_KINDS = ("healthy", "waviness", "localized", "combined")
#: classification labels: the location of the fault (a defect's location wins over a waviness race)
LABELS = ("healthy", "inner", "outer", "element")

#: wavenumber_class values: the waviness order relative to the roller count Z (docs/model.md §7.3)
WAVENUMBER_CLASSES = ("none", "qZ", "qZ+-1", "other")

# --- condition variables, one value per run ----------------------------------------------------------
#: name -> (kind, units, long_name). kind: "str", "int" (int64), "flag" (int8 0/1), "float" (float64).
#: Missing floats are NaN (not applicable, e.g. speed_kmh on the rig), missing ints -1, strings "".
CONDITIONS = {
    "model": ("str", "1", "simulated system: rig (bearing test rig) or locomotive"),
    "preset": ("str", "1", "configuration preset the run started from"),
    "race": ("str", "1", "race carrying the waviness: none, inner or outer"),
    "wavenumber": ("int", "1", "number of waves around the race N_w (0 = no waviness)"),
    "amplitude_um": ("float", "um", "waviness amplitude Delta_w (0 = no waviness)"),
    "n_rollers": ("int", "1", "number of rollers Z of the bearing carrying the waviness"),
    "pinion_teeth": ("int", "1", "teeth of the pinion on the monitored shaft (-1: no gear, e.g. the rig)"),
    "is_multiple_of_Z": ("flag", "1", "1 if N_w is a positive multiple of Z (N_w = qZ)"),
    "wavenumber_class": ("str", "1", "N_w relative to Z: none, qZ, qZ+-1 or other (docs/model.md 7.3)"),
    "spectrum_rms_um": ("float", "um", "RMS of the waviness spectrum on race beyond the single order (0 = none)"),
    "spectrum_decay": ("float", "1", "power-law exponent of the sampled waviness spectrum (A_n ~ n^-decay)"),
    "defect": ("str", "1", "localized defect (spall, pit): none, inner, outer or element"),
    "defect_width_mm": ("float", "mm", "defect extent along the rolling direction (0 = none)"),
    "defect_depth_um": ("float", "um", "defect depth (0 = none)"),
    "defect_angle_deg": ("float", "deg", "defect centre on its race (outer: fixed, 0 = bottom; inner: at t = 0)"),
    "faulty": ("flag", "1", "1 if the run has a fault: waviness (race != none with N_w > 0 and Delta_w > 0, or a "
                            "spectrum) or a localized defect"),
    "kind": ("str", "1", "fault kind: healthy, waviness, localized or combined (waviness and a defect)"),
    "label": ("str", "1", "classification label, the fault location: healthy, inner, outer or element (a "
                          "defect's location wins over a waviness race)"),
    "bearing": ("str", "1", "bearing geometry of the detailed bearing (catalogue name or file stem)"),
    "element_kind": ("str", "1", "rolling elements of the detailed bearing: roller or ball"),
    "speed_kmh": ("float", "km/h", "vehicle speed (locomotive; NaN for the rig)"),
    "shaft_hz": ("float", "Hz", "motor shaft rotation frequency"),
    "load_kn": ("float", "kN", "radial bearing load (rig; NaN for the locomotive)"),
    "unbalance_um": ("float", "um", "rotor mass eccentricity of the rotating unbalance force (rig; NaN for the locomotive)"),
    "misalignment_n": ("float", "N", "amplitude of the 2x misalignment force on the rotor (rig; NaN for the locomotive)"),
    "torque_knm": ("float", "kN m", "motor torque (NaN when the model default was used)"),
    "track_class": ("str", "1", "track irregularity spectrum (locomotive; '' for the rig)"),
    "seed": ("int", "1", "seed of the simulation (track irregularity and other model randomness)"),
    "replicate": ("int", "1", "replicate index: independent sensor-noise realisation of one simulation"),
    "group_id": ("int", "1", "index of the simulation the run comes from; windows of one group are never split"),
    "duration_s": ("float", "s", "stored duration of the run"),
    "status": ("str", "1", "ok, diverged or failed; non-ok runs have all-zero signals to be ignored"),
    "failure_reason": ("str", "1", "one line saying why a run is not ok"),
    "checksum": ("str", "1", "sha256 hex of the run's stored signal block"),
    "run_config": ("str", "1", "JSON of the complete configuration of the run"),
    "run_scalars": ("str", "1", "JSON of run-level numbers (mean cage speed, step sizes, ...)"),
}

MISSING = {"str": "", "int": -1, "flag": 0, "float": float("nan")}


def parse_schema_version(text):
    """``"1.0"`` -> ``(1, 0)``; raises ``ValueError`` for anything else."""
    parts = str(text).strip().split(".")
    if len(parts) != 2 or not all(p.isdigit() for p in parts):
        raise ValueError(f"schema version must look like 'major.minor', got {text!r}")
    return int(parts[0]), int(parts[1])


def classify_wavenumber(wavenumber, n_rollers):
    """Class of the waviness order N_w relative to the roller count Z (docs/model.md §7.3).

    Returns ``"none"`` (N_w = 0), ``"qZ"`` (N_w = qZ, q ≥ 1), ``"qZ+-1"`` (N_w = qZ ± 1) or ``"other"``.
    """
    n = int(wavenumber)
    z = int(n_rollers)
    if n <= 0:
        return "none"
    if z <= 0:
        return "other"
    r = n % z
    if r == 0:
        return "qZ"
    if (r == 1 and n > z) or r == z - 1:  # q >= 1 only: N_w = 1 is an eccentricity, not qZ + 1
        return "qZ+-1"
    return "other"
