"""File writers of every format the readers take, and one small record written in each (shared by the
format, corruption and fuzz tests of tests/diagnostics)."""
import datetime
import struct

import h5py
import numpy as np


# ------------------------------------------------------------------------------------------ MAT v7.3

def _matlab_header() -> bytes:
    text = (f"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: "
            f"{datetime.datetime(2024, 5, 1, 12, 30):%a %b %d %H:%M:%S %Y} HDF5 schema 1.00 .").encode()
    head = text.ljust(116, b" ") + b"\x00" * 8 + struct.pack("<H", 0x0200) + b"IM"
    return head.ljust(512, b"\x00")


def write_mat73(path, variables: dict):
    """A file laid out as MATLAB's save -v7.3 does: 512-byte user block with the text header, every
    array stored column-major (the HDF5 shape is the MATLAB size reversed) with a MATLAB_class
    attribute; structs are groups; char arrays are uint16 codes."""
    def put(group, name, value):
        if isinstance(value, dict):
            g = group.create_group(name)
            g.attrs["MATLAB_class"] = np.bytes_("struct")
            for k, v in value.items():
                put(g, k, v)
        elif isinstance(value, str):
            codes = np.array([[ord(c) for c in value]], dtype=np.uint16)  # MATLAB 1 x n
            ds = group.create_dataset(name, data=codes.T)
            ds.attrs["MATLAB_class"] = np.bytes_("char")
            ds.attrs["MATLAB_int_decode"] = np.int32(2)
        else:
            a = np.asarray(value, dtype=np.float64)
            a = a.reshape(1, 1) if a.ndim == 0 else (a[:, None] if a.ndim == 1 else a)  # MATLAB size
            ds = group.create_dataset(name, data=a.T)  # column-major storage
            ds.attrs["MATLAB_class"] = np.bytes_("double")

    with h5py.File(path, "w", userblock_size=512) as f:
        for k, v in variables.items():
            put(f, k, v)
    with open(path, "r+b") as fh:
        fh.write(_matlab_header())


# ------------------------------------------------------------------------------------------ TDMS

def write_tdms(path, x, y, fs=12000.0):
    """A TDMS file with two vibration channels ``x`` [g] and ``y`` [m/s²] at ``fs`` [Hz], root and group
    properties, and a slower temperature channel."""
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    with TdmsWriter(str(path)) as w:
        w.write_segment([
            RootObject(properties={"rpm": 1797.0, "label": "outer_race"}),
            GroupObject("Vibration", properties={"load": 1.0}),
            ChannelObject("Vibration", "DE", x, properties={
                "wf_increment": 1 / fs, "unit_string": "g",
                "wf_start_time": np.datetime64("2024-05-01T12:30:00")}),
            ChannelObject("Vibration", "FE", y, properties={"wf_increment": 1 / fs, "unit_string": "m/s^2"}),
            ChannelObject("Slow", "temperature", np.linspace(20, 30, 50), properties={"wf_increment": 1.0}),
        ])


# ------------------------------------------------------------------------------------------ UFF 58

def write_uff(path, signals: dict, fs, func_type=1):
    """A UFF file of one type-58 set per signal (``func_type`` 1: time response) at ``fs`` [Hz]."""
    import pyuff

    sets = []
    for i, (name, x) in enumerate(signals.items()):
        sets.append(pyuff.prepare_58(
            binary=0, id1=name, id4="2024-05-01 12:30:00", func_type=func_type, rsp_node=i + 1, rsp_dir=3,
            ref_node=0, ref_dir=0, ord_data_type=4, num_pts=x.size, abscissa_spacing=1, abscissa_min=0.0,
            abscissa_inc=1.0 / fs, abscissa_spec_data_type=17, abscissa_axis_units_lab="s",
            ordinate_spec_data_type=12, ordinate_axis_units_lab="m/s^2", orddenom_spec_data_type=0,
            orddenom_axis_units_lab="", z_axis_spec_data_type=0, z_axis_axis_units_lab="", data=x,
            x=np.arange(x.size) / fs))
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")


# ------------------------------------------------------------------------------------------ one record in every format

#: the sample record: a 97 Hz tone in a little noise, 0.5 s at 8 kHz [g]
FS = 8000.0
X = 0.5 * np.sin(2 * np.pi * 97.0 * np.arange(4000) / FS) + 0.01 * np.random.default_rng(0).standard_normal(4000)


def make(fmt, path):
    """Write the sample record :data:`X` (at :data:`FS`) in format ``fmt`` to ``path``; returns the file's bytes."""
    if fmt == "npz":
        from racewave.diagnostics.io.npz import write_npz
        write_npz(path, X, FS, units="g", label="test")
    elif fmt == "mat5":
        import scipy.io
        scipy.io.savemat(path, {"X001_DE_time": X[:, None], "X001RPM": 1797.0}, do_compression=False)
    elif fmt == "mat5z":
        import scipy.io
        scipy.io.savemat(path, {"bearing": {"gs": X, "sr": FS, "rate": 25.0, "load": "50"}}, do_compression=True)
    elif fmt == "mat73":
        write_mat73(path, {"X001_DE_time": X, "X001RPM": 1797.0})
    elif fmt == "hdf5":
        import h5py
        with h5py.File(path, "w") as f:
            d = f.create_dataset("acc", data=X, compression="gzip", chunks=(512,))
            d.attrs["fs_hz"] = FS
            d.attrs["units"] = "g"
    elif fmt == "racewave":
        from racewave.simulator.io import write_run
        from _results import run_result as _run_result
        write_run(path, _run_result(), recipe="")
    elif fmt == "wav":
        from scipy.io import wavfile
        wavfile.write(path, int(FS), np.round(X * 20000).astype(np.int16))
    elif fmt == "tdms":
        write_tdms(path, X, 2 * X + 0.1, fs=FS)
    elif fmt == "uff":
        write_uff(path, {"DE": X[:1024]}, FS)
    elif fmt == "csv":
        path.write_text("t,a [g]\n" + "\n".join(f"{i / FS:.9f},{v:.6f}" for i, v in enumerate(X[:1500])))
    return path.read_bytes()


FORMATS = ["npz", "mat5", "mat5z", "mat73", "hdf5", "racewave", "wav", "tdms", "uff", "csv"]
EXT = {"mat5": ".mat", "mat5z": ".mat", "mat73": ".mat", "hdf5": ".h5", "racewave": ".h5", "npz": ".npz", "wav": ".wav",
       "tdms": ".tdms", "uff": ".uff", "csv": ".csv"}
