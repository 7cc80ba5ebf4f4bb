"""read_record on WAV, MAT v7.3, generic HDF5, racewave HDF5, TDMS and UFF 58 files written here with each
format's own writer, plus format detection and truncated/corrupt files."""
import struct

import h5py
import numpy as np
import pytest

from racewave.diagnostics.errors import InputError, SchemaError
from racewave.diagnostics.io import detect_format, read_record
from _formats import write_mat73, write_tdms, write_uff
from _results import run_result as _run_result

FS = 12000.0


def tone(n=6000, fs=FS, f=157.0, amp=0.8, seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    return amp * np.sin(2 * np.pi * f * t) + 0.02 * rng.standard_normal(n)


# ------------------------------------------------------------------------------------------ WAV

def test_wav_int16_with_counts_sensitivity(tmp_path):
    from scipy.io import wavfile

    x_g = tone()
    counts = np.round(x_g * 3276.8).astype(np.int16)  # 3276.8 counts per g: +-10 g full scale
    wavfile.write(tmp_path / "r.wav", int(FS), counts)
    raw = read_record(tmp_path / "r.wav")
    assert raw.units == "counts" and raw.fs_hz == FS and raw.channels == ["ch0"]
    np.testing.assert_array_equal(raw.data[0], counts)
    rec = read_record(tmp_path / "r.wav", sensitivity="3276.8 counts/g")
    assert rec.units == "g"
    np.testing.assert_allclose(rec.data[0], x_g, atol=0.5 / 3276.8)
    ms2 = read_record(tmp_path / "r.wav", sensitivity="3276.8 counts/g", units="m/s^2")
    np.testing.assert_allclose(ms2.data[0], rec.data[0] * 9.80665, rtol=1e-12)
    same = read_record(tmp_path / "r.wav", sensitivity=3276.8, units="g")
    np.testing.assert_allclose(same.data, rec.data, rtol=1e-12)


def test_wav_volts_sensitivity_needs_full_scale(tmp_path):
    from scipy.io import wavfile

    x_g = tone()
    volts = 0.1 * x_g  # 100 mV/g accelerometer
    counts = np.round(volts / 5.0 * 32768).astype(np.int16)  # +-5 V converter
    wavfile.write(tmp_path / "r.wav", int(FS), counts)
    with pytest.raises(InputError, match="full_scale_v"):
        read_record(tmp_path / "r.wav", sensitivity="100 mV/g")
    rec = read_record(tmp_path / "r.wav", sensitivity="100 mV/g", full_scale_v=5.0)
    assert rec.units == "g"
    np.testing.assert_allclose(rec.data[0], x_g, atol=5.0 / 32768 / 0.1)


def test_wav_stereo_float_and_clipping(tmp_path):
    from scipy.io import wavfile

    x = tone()
    y = np.clip(3 * tone(seed=2), -1, 1)  # saturated at digital full scale
    wavfile.write(tmp_path / "r.wav", int(FS), np.stack([x, y], axis=1).astype(np.float32))
    rec = read_record(tmp_path / "r.wav", units="g")
    assert rec.channels == ["ch0", "ch1"] and rec.units == "g"
    assert any(w.startswith("clipping: channel 'ch1'") for w in rec.warnings)
    assert not any("'ch0'" in w for w in rec.warnings)


def test_wav_int16_clipped_at_full_scale(tmp_path):
    from scipy.io import wavfile

    counts = np.clip(np.round(tone() * 60000), -32768, 32767).astype(np.int16)
    wavfile.write(tmp_path / "r.wav", int(FS), counts)
    rec = read_record(tmp_path / "r.wav")
    assert any("full scale" in w for w in rec.warnings)


def _add_chunk(raw: bytes, cid: bytes, body: bytes) -> bytes:
    chunk = cid + struct.pack("<I", len(body)) + body + (b"\x00" if len(body) % 2 else b"")
    out = raw[:12] + chunk + raw[12:]  # before fmt/data: readers must walk the chunks
    return out[:4] + struct.pack("<I", len(out) - 8) + out[8:]


def test_wav_recording_time_from_bext_or_info(tmp_path):
    from scipy.io import wavfile

    wavfile.write(tmp_path / "r.wav", int(FS), np.round(tone() * 1000).astype(np.int16))
    raw = (tmp_path / "r.wav").read_bytes()
    bext = b"motor 3 DE".ljust(256, b"\x00") + b"recorder".ljust(64, b"\x00") + b"2024-05-01" + b"12:30:05"
    (tmp_path / "bwf.wav").write_bytes(_add_chunk(raw, b"bext", bext.ljust(602, b"\x00")))
    rec = read_record(tmp_path / "bwf.wav")
    assert rec.metadata["timestamp"] == "2024-05-01T12:30:05" and "timestamp_source" not in rec.metadata
    np.testing.assert_array_equal(rec.data, read_record(tmp_path / "r.wav").data)
    info = b"INFO" + b"ICRD" + struct.pack("<I", 11) + b"2023-11-02\x00" + b"\x00"
    (tmp_path / "info.wav").write_bytes(_add_chunk(raw, b"LIST", info))
    assert read_record(tmp_path / "info.wav").metadata["timestamp"] == "2023-11-02"


def test_wav_truncated(tmp_path):
    from scipy.io import wavfile

    wavfile.write(tmp_path / "r.wav", int(FS), np.round(tone() * 1000).astype(np.int16))
    raw = (tmp_path / "r.wav").read_bytes()
    (tmp_path / "cut.wav").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match=r"^cut.wav: truncated WAV file: data chunk declares 12000 bytes"):
        read_record(tmp_path / "cut.wav")


# ------------------------------------------------------------------------------------------ MAT v5, generic

def test_mat5_plain_variables_with_time_vector(tmp_path):
    import scipy.io

    x = tone()
    t = np.arange(x.size) / FS
    scipy.io.savemat(tmp_path / "r.mat", {"acc": x[:, None], "t": t[None, :], "rpm": 1480.0, "note": "pump 3"})
    rec = read_record(tmp_path / "r.mat")
    assert rec.channels == ["acc"] and rec.fs_hz == pytest.approx(FS, rel=1e-12)
    assert rec.metadata["fs_source"] == "t" and rec.metadata["rpm"] == 1480.0 and rec.metadata["note"] == "pump 3"
    np.testing.assert_array_equal(rec.data[0], x)


def test_mat5_struct_with_fs_and_matrix(tmp_path):
    import scipy.io

    a = np.stack([tone(), tone(seed=2, f=33.0), tone(seed=3, f=71.0)], axis=1)  # samples x 3
    scipy.io.savemat(tmp_path / "r.mat", {"run": {"data": a, "Fs": FS, "units": "m/s^2",
                                                  "timestamp": "2024-05-01 12:30:00"}})
    rec = read_record(tmp_path / "r.mat")
    assert rec.channels == ["run.data[:, 0]", "run.data[:, 1]", "run.data[:, 2]"]
    assert rec.fs_hz == FS and rec.units == "m/s^2"
    assert rec.metadata["timestamp"] == "2024-05-01T12:30:00"
    np.testing.assert_array_equal(rec.data, a.T)
    assert read_record(tmp_path / "r.mat", channel=2).channels == ["run.data[:, 2]"]


def test_mat5_without_signal_or_rate(tmp_path):
    import scipy.io

    scipy.io.savemat(tmp_path / "none.mat", {"a": 3.0, "b": np.ones(5)})
    with pytest.raises(InputError, match=r"no signal found .* variables: a, b"):
        read_record(tmp_path / "none.mat")
    scipy.io.savemat(tmp_path / "nofs.mat", {"acc": tone()})
    with pytest.raises(InputError, match=r"nofs.mat: no sampling rate in the file: pass fs="):
        read_record(tmp_path / "nofs.mat")
    assert read_record(tmp_path / "nofs.mat", fs=FS).fs_hz == FS


def test_cwru_file_holding_two_records(tmp_path):
    import scipy.io

    x, y = tone(), tone(seed=5)
    scipy.io.savemat(tmp_path / "99.mat", {"X098_DE_time": x[:, None], "X099_DE_time": y[:, None],
                                           "X099RPM": 1772.0, "X098RPM": 1797.0})
    rec = read_record(tmp_path / "99.mat", fs=FS)
    assert rec.channels == ["X099_DE_time"] and rec.metadata["rpm"] == 1772.0
    assert any("also holds CWRU record(s) X098" in w for w in rec.warnings)
    np.testing.assert_array_equal(rec.data[0], y)
    assert read_record(tmp_path / "99.mat", fs=FS, channel="X098_DE_time").channels == ["X098_DE_time"]
    (tmp_path / "99.mat").rename(tmp_path / "both.mat")
    with pytest.raises(InputError, match="several records .* pick one with channel="):
        read_record(tmp_path / "both.mat", fs=FS)
    rec = read_record(tmp_path / "both.mat", fs=FS, channel="X098_DE_time")
    assert rec.channels == ["X098_DE_time"] and rec.metadata["rpm"] == 1797.0


# ------------------------------------------------------------------------------------------ MAT v7.3

def test_mat73_cwru_layout(tmp_path):
    de, fe = tone(), tone(seed=5, f=90.0)
    write_mat73(tmp_path / "130.mat", {"X130RPM": 1796.0, "X130_FE_time": fe, "X130_DE_time": de})
    assert (tmp_path / "130.mat").read_bytes()[:19] == b"MATLAB 7.3 MAT-file"
    assert detect_format(tmp_path / "130.mat") == "mat73"
    with h5py.File(tmp_path / "130.mat", "r") as f:
        assert f["X130_DE_time"].shape == (1, de.size)  # what MATLAB writes for an n x 1 column
    rec = read_record(tmp_path / "130.mat", fs=FS)
    assert rec.channels == ["X130_DE_time", "X130_FE_time"]
    np.testing.assert_array_equal(rec.data, np.stack([de, fe]))
    assert rec.metadata["rpm"] == 1796.0 and rec.metadata["format"] == "mat73"
    assert rec.metadata["file_created"] == "2024-05-01T12:30:00"


def test_mat73_struct_and_matrix_transposed(tmp_path):
    gs = tone(n=4000, fs=48828.0)
    a = np.stack([tone(n=3000, seed=7), -0.5 * tone(n=3000, seed=8) + 0.3 * tone(n=3000, seed=9)], axis=1)  # 3000 x 2
    write_mat73(tmp_path / "m.mat", {"bearing": {"gs": gs, "sr": 48828.0, "rate": 25.0, "load": "150"},
                                     "acc": a, "fs": 2560.0})
    rec = read_record(tmp_path / "m.mat")
    assert rec.channels == ["bearing.gs"] and rec.fs_hz == 48828.0
    np.testing.assert_array_equal(rec.data[0], gs)
    assert rec.metadata["shaft_hz"] == 25.0 and rec.metadata["load"] == 150.0
    rec = read_record(tmp_path / "m.mat", dataset="acc", fs=2560.0)
    assert rec.channels == ["acc[:, 0]", "acc[:, 1]"]
    np.testing.assert_array_equal(rec.data, a.T)  # columns are channels, rows are samples
    rec = read_record(f"{tmp_path / 'm.mat'}:/bearing/gs")
    assert rec.fs_hz == 48828.0  # sr found beside gs in the struct
    np.testing.assert_array_equal(rec.data[0], gs)


def test_mat73_cell_array_is_dereferenced(tmp_path):
    # MATLAB keeps cell contents in /#refs# and stores an array of object references
    x = tone()
    write_mat73(tmp_path / "c.mat", {"acc": x, "fs": FS})
    with h5py.File(tmp_path / "c.mat", "r+") as f:
        refs = f.create_group("#refs#")
        a = refs.create_dataset("a", data=np.array([[ord(c)] for c in "DE sensor"], dtype=np.uint16))
        a.attrs["MATLAB_class"] = np.bytes_("char")
        b = refs.create_dataset("b", data=np.arange(3.0)[None, :])
        b.attrs["MATLAB_class"] = np.bytes_("double")
        cell = f.create_dataset("notes", data=np.array([[a.ref], [b.ref]], dtype=h5py.ref_dtype))
        cell.attrs["MATLAB_class"] = np.bytes_("cell")
    from racewave.diagnostics.io.matlab import load_mat73

    tree = load_mat73(tmp_path / "c.mat")
    assert tree["notes"][0] == "DE sensor"
    np.testing.assert_array_equal(tree["notes"][1], [0.0, 1.0, 2.0])
    rec = read_record(tmp_path / "c.mat")
    assert rec.channels == ["acc"] and rec.fs_hz == FS


def test_mat73_truncated(tmp_path):
    write_mat73(tmp_path / "m.mat", {"X001_DE_time": tone(n=40000)})
    raw = (tmp_path / "m.mat").read_bytes()
    (tmp_path / "cut.mat").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match=r"^cut.mat: truncated or corrupt MAT v7.3 \(HDF5\) file"):
        read_record(tmp_path / "cut.mat", fs=FS)


# ------------------------------------------------------------------------------------------ generic HDF5

def test_hdf5_dataset_path_and_attributes(tmp_path):
    x = tone()
    path = tmp_path / "plant_2024-06-02T08-15-00.h5"
    with h5py.File(path, "w") as f:
        g = f.create_group("motor3/de")
        d = g.create_dataset("acc", data=x)
        d.attrs["units"] = "m/s^2"
        g.attrs["sample_rate"] = FS
        g.attrs["rpm"] = 1480.0
        f.create_dataset("motor3/de/temperature", data=np.full(100, 60.0))
        f.create_dataset("other", data=np.zeros((3, 200)))
    with pytest.raises(InputError, match=r"several signal datasets; pick one as FILE:/path or dataset=: "
                                         r"/motor3/de/acc, /motor3/de/temperature, /other"):
        read_record(path)
    rec = read_record(f"{path}:/motor3/de/acc")
    assert rec.fs_hz == FS and rec.units == "m/s^2" and rec.channels == ["motor3/de/acc"]
    assert rec.metadata["rpm"] == 1480.0
    assert rec.metadata["timestamp"] == "2024-06-02T08:15:00"
    np.testing.assert_array_equal(rec.data[0], x)
    assert read_record(path, dataset="motor3/de/acc", units="g").data[0] == pytest.approx(x / 9.80665)
    with pytest.raises(InputError, match="dataset '/motor3/xx' not found"):
        read_record(path, dataset="/motor3/xx")


def test_hdf5_2d_with_time_scale_and_channel_names(tmp_path):
    x = np.stack([tone(), tone(seed=3, f=311.0)], axis=1)  # (time, channel)
    with h5py.File(tmp_path / "r.h5", "w") as f:
        t = f.create_dataset("time", data=np.arange(x.shape[0]) / FS)
        t.make_scale("time")
        d = f.create_dataset("acc", data=x)
        d.dims[0].attach_scale(t)
        d.attrs["channels"] = np.array([b"DE", b"NDE"])
        d.attrs["units"] = "g"
    rec = read_record(tmp_path / "r.h5")
    assert rec.channels == ["DE", "NDE"] and rec.fs_hz == pytest.approx(FS, rel=1e-12) and rec.units == "g"
    np.testing.assert_array_equal(rec.data, x.T)
    assert read_record(tmp_path / "r.h5", channel="NDE").channels == ["NDE"]


def test_hdf5_truncated_and_not_hdf5(tmp_path):
    with h5py.File(tmp_path / "r.h5", "w") as f:
        f.create_dataset("acc", data=tone(n=50000))
        f["acc"].attrs["fs"] = FS
    raw = (tmp_path / "r.h5").read_bytes()
    (tmp_path / "cut.h5").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match=r"^cut.h5: truncated or corrupt HDF5 file"):
        read_record(tmp_path / "cut.h5")
    (tmp_path / "pic.h5").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4)
    with pytest.raises(InputError, match="unrecognised file format"):
        read_record(tmp_path / "pic.h5")


# ------------------------------------------------------------------------------------------ racewave HDF5

def test_racewave_run_file(tmp_path):
    from racewave.simulator.io import write_run

    res = _run_result()
    write_run(tmp_path / "run.h5", res, recipe="")
    rec = read_record(tmp_path / "run.h5")
    assert rec.metadata["format"] == "racewave-hdf5"
    assert rec.channels == ["housing_acc_x", "housing_acc_z"]  # the acceleration channels
    assert rec.units == "m/s^2" and rec.fs_hz == 20000.0
    np.testing.assert_allclose(rec.data, np.stack([res.signals["housing_acc_x"], res.signals["housing_acc_z"]]))
    assert rec.metadata["shaft_hz"] == pytest.approx(29.524) and rec.metadata["rpm"] == pytest.approx(29.524 * 60)
    assert rec.metadata["racewave_conditions"]["wavenumber"] == 17
    assert rec.metadata["race"] == "inner"
    assert read_record(tmp_path / "run.h5", channel="cage_speed").units == "Hz"
    assert read_record(f"{tmp_path / 'run.h5'}:run=0", channel="housing_acc_z").channels == ["housing_acc_z"]
    with pytest.raises(InputError, match="run must be in"):
        read_record(tmp_path / "run.h5", dataset="run=3")


def test_racewave_failed_run_and_schema_version(tmp_path):
    from racewave.simulator.io import write_run

    write_run(tmp_path / "bad.h5", _run_result("diverged"), recipe="")
    with pytest.raises(InputError, match="run 0 has status 'diverged'"):
        read_record(tmp_path / "bad.h5")
    write_run(tmp_path / "run.h5", _run_result(), recipe="")
    with h5py.File(tmp_path / "run.h5", "r+") as f:
        f.attrs["racewave_schema_version"] = "9.0"
    with pytest.raises(SchemaError, match="schema version must be 1.x, got 9.0"):
        read_record(tmp_path / "run.h5")


def test_racewave_dataset_of_several_runs(tmp_path):
    from racewave.simulator.io import DatasetWriter

    res = _run_result()
    names = list(res.signals)
    w = DatasetWriter(tmp_path / "ds.h5", n_runs=3, channels=names, channel_units=[res.units[n] for n in names],
                      channel_long_names=names, n_samples=4000, fs_hz=20000.0)
    block = np.stack([res.signals[n] for n in names])
    for run, race in enumerate(("none", "inner", "outer")):
        w.write(run, block * (run + 1), dict(res.conditions, race=race, wavenumber=17 * (run > 0)))
    w.finish()
    with pytest.raises(InputError, match=r"racewave dataset has 3 runs; pick one with dataset='run=K'"):
        read_record(tmp_path / "ds.h5")
    rec = read_record(tmp_path / "ds.h5", dataset="run=2")
    assert rec.metadata["race"] == "outer" and rec.metadata["racewave_run"] == 2
    np.testing.assert_allclose(rec.data, 3 * block[:2])
    with h5py.File(tmp_path / "ds.h5", "r+") as f:  # silently altered data must not be read as real
        f["signals"][1, 0, 10] += 1.0
    with pytest.raises(InputError, match="run 1 does not match its stored checksum"):
        read_record(tmp_path / "ds.h5", dataset="1")
    assert read_record(tmp_path / "ds.h5", dataset="0").n_samples == 4000


# ------------------------------------------------------------------------------------------ TDMS

def test_tdms(tmp_path):
    x, y = tone(), tone(seed=4, f=61.0)
    write_tdms(tmp_path / "r.tdms", x, y)
    rec = read_record(tmp_path / "r.tdms")
    assert rec.channels == ["Vibration/DE", "Vibration/FE"] and rec.fs_hz == pytest.approx(FS)
    assert rec.units == "g"
    np.testing.assert_allclose(rec.data[1], y / 9.80665, rtol=1e-12)  # FE converted to the record's unit
    assert rec.metadata["timestamp"] == "2024-05-01T12:30:00"
    assert rec.metadata["rpm"] == 1797.0 and rec.metadata["label"] == "outer_race"
    de = read_record(tmp_path / "r.tdms", channel="DE", units="m/s^2")
    np.testing.assert_allclose(de.data[0], x * 9.80665, rtol=1e-12)
    with pytest.raises(InputError, match="different sampling rates"):
        read_record(tmp_path / "r.tdms", channel=["DE", "temperature"])
    with pytest.raises(InputError, match="group 'Nope' not found; available: Vibration, Slow"):
        read_record(tmp_path / "r.tdms", dataset="Nope")


def test_tdms_truncated(tmp_path):
    write_tdms(tmp_path / "r.tdms", tone(), tone(seed=4))
    raw = (tmp_path / "r.tdms").read_bytes()
    (tmp_path / "cut.tdms").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match=r"^cut.tdms: truncated"):
        read_record(tmp_path / "cut.tdms")


# ------------------------------------------------------------------------------------------ UFF 58

def test_uff58(tmp_path):
    # ASCII only: pyuff 2.5's binary (58b) writer produces a file of the delimiter line alone
    fs = 51200.0  # 1/fs = 1.953125e-5 is printed as 1.95313e-05 in ASCII files
    x, y = tone(n=4096, fs=fs), tone(n=4096, fs=fs, f=800.0, seed=9)
    write_uff(tmp_path / "r.uff", {"DE": x, "NDE": y}, fs)
    rec = read_record(tmp_path / "r.uff")
    assert rec.channels == ["DE", "NDE"] and rec.fs_hz == fs and rec.units == "m/s^2"
    np.testing.assert_allclose(rec.data, np.stack([x, y]), rtol=1e-6, atol=1e-6)
    assert rec.metadata["timestamp"] == "2024-05-01T12:30:00"
    assert rec.metadata["uff_quantity"] == "acceleration"


def test_uff58_frf_is_refused(tmp_path):
    write_uff(tmp_path / "frf.uff", {"H": tone(n=256)}, 1000.0, func_type=4)
    with pytest.raises(InputError, match=r"no time-response data-set 58 \(function type 1\); found function types \[4\]"):
        read_record(tmp_path / "frf.uff")


# ------------------------------------------------------------------------------------------ detection

def test_format_detected_from_bytes_not_extension(tmp_path):
    from scipy.io import wavfile

    wavfile.write(tmp_path / "looks_like.csv", int(FS), np.round(tone() * 1000).astype(np.int16))
    assert detect_format(tmp_path / "looks_like.csv") == "wav"
    assert read_record(tmp_path / "looks_like.csv").metadata["format"] == "wav"
    (tmp_path / "empty.mat").write_bytes(b"")
    with pytest.raises(InputError, match="empty.mat: empty file"):
        read_record(tmp_path / "empty.mat")
    with pytest.raises(InputError, match="file not found"):
        read_record(tmp_path / "missing.mat")
    with pytest.raises(InputError, match="is a directory"):
        read_record(tmp_path)
