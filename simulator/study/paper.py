"""Analysis of the paper's study: simulated sweeps (arrays + condition tables) → figure analogues of
P Figs. 6–17 and the claims table (docs/model.md §7.3–§7.4).

Input is plain data (:class:`Sweep`: a condition table and the signals of the runs), so this module
needs neither the simulator nor HDF5; :mod:`racewave.simulator.study.reproduce` fills the sweeps
from the datasets that the recipes produce.

Indicators follow docs/model.md §5.5: ``RMS = √mean((a − ā)²)``, ``PPV = max(a) − min(a)`` over the stored
window, of the housing acceleration at the drive-end (DE) bearing of motor 1, vertical (``z``) and
longitudinal (``x``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from racewave.diagnostics.errors import InputError
from racewave.diagnostics.kinematics import TRACTION_MOTOR_PINION_TEETH, bearing_frequencies, get_bearing, waviness_lines

from racewave.diagnostics.report.plots import Marker, SpectrumPlot
from racewave.diagnostics.report.reproduction import (
    Claim, component_spectra_figure, contact_force_figure, harmonic_markers,
    indicator_sweep_figure, motor_spectra_figure,
)

from .claims import (
    added_band_rms, check_dominant_line, check_even_harmonics, check_harmonics_dominate, check_increasing,
    check_line_present, check_local_maxima, check_not_below, check_sensitivity_order, peak_amplitude,
)

#: pinion teeth of the traction motor (P-Table 1; docs/model.md §6)
PINION_TEETH = TRACTION_MOTOR_PINION_TEETH
BEARING = "hx-traction-motor-de"
VERTICAL, LONGITUDINAL = "de_housing_acc_z", "de_housing_acc_x"
#: bodies of P Figs. 8–9 (vertical) and the channel of each
BODIES = {"car body": "carbody_acc_z_front", "bogie frame": "bogie1_acc_z", "motor": VERTICAL,
          "wheelset": "wheelset1_acc_z"}
#: the same bodies, longitudinal (docs/model.md §7.4 item 7: "especially longitudinally")
BODIES_X = {"car body": "carbody_acc_x", "bogie frame": "bogie1_acc_x", "motor": LONGITUDINAL,
            "wheelset": "wheelset1_acc_x"}
ROLLER_FORCE = "de_roller1_inner_force"
#: the high band of P §3.1–3.2 ("high-frequency region"): WPF harmonics 8–12 = 2.31–3.47 kHz
WPF_HARMONICS = (8, 9, 10, 11, 12)
#: RPFO harmonics spanning the same band (11 × 213.1 = 2.34 kHz … 16 × 213.1 = 3.41 kHz)
RPFO_HARMONICS = (11, 12, 13, 14, 15, 16)
#: relative search half-width for lines in simulated spectra: the simulation's cage slip is ~0.1–0.2 %
#: (mean cage 12.55 Hz vs 12.54 kinematic), and ±0.5 % keeps 5×GMF (3395 Hz) out of 12×WPF (3466 Hz)
LINE_TOLERANCE = 0.005


@dataclass
class Sweep:
    """The runs of one dataset.

    name : str                 recipe name
    conditions : pandas.DataFrame  one row per run (race, wavenumber, amplitude_um, shaft_hz, status, ...)
    channels, units : list[str]
    fs_hz : float              sampling rate [Hz]
    signals : ndarray          ``[run, channel, time]`` in channel units (runs in ``conditions`` order)
    """

    name: str
    conditions: object
    channels: list
    units: list
    fs_hz: float
    signals: np.ndarray

    def signal(self, run_pos: int, channel: str) -> np.ndarray:
        if channel not in self.channels:
            raise InputError(f"channel {channel!r} not in dataset {self.name}; it has {self.channels}")
        return self.signals[run_pos, self.channels.index(channel)]

    def unit(self, channel: str) -> str:
        return self.units[self.channels.index(channel)]

    def find(self, **cond) -> int | None:
        """Position (row number) of the first ok run matching every condition, or None."""
        c = self.conditions.reset_index(drop=True)
        mask = np.ones(len(c), dtype=bool)
        if "status" in c:
            mask &= (c["status"].astype(str) == "ok").to_numpy()
        for k, v in cond.items():
            col = c[k].to_numpy()
            mask &= np.isclose(col.astype(float), float(v)) if isinstance(v, (int, float)) else (col.astype(str) == v)
        idx = np.flatnonzero(mask)
        return int(idx[0]) if idx.size else None

    def shaft_hz(self) -> float:
        v = np.asarray(self.conditions["shaft_hz"], dtype=float)
        v = v[np.isfinite(v)]
        if not v.size:
            raise InputError(f"dataset {self.name} stores no shaft_hz")
        return float(np.median(v))


def rms(x):
    """RMS after removing the mean (docs/model.md §5.5) [unit of x]."""
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def ppv(x):
    """Peak-to-peak value ``max − min`` (docs/model.md §5.5) [unit of x]."""
    x = np.asarray(x, float)
    return float(x.max() - x.min())


def spectrum(x, fs):
    """Single-sided amplitude spectrum (Hann, coherent-gain corrected; :func:`diagnostics.spectra.amplitude_spectrum`)."""
    from racewave.diagnostics.spectra import amplitude_spectrum

    return amplitude_spectrum(np.asarray(x, float), fs)


def band_rms(f, amp, lo, hi):
    """RMS of the content of an amplitude spectrum in ``[lo, hi]`` Hz: ``√(Σ a²/2)`` [unit of amp]."""
    m = (f >= lo) & (f <= hi)
    return float(np.sqrt(0.5 * np.sum(amp[m] ** 2)))


def _gmf_lines(shaft_hz, f_max):
    g = PINION_TEETH * shaft_hz
    return [k * g for k in range(1, int(f_max // g) + 1)]


def _markers(race, shaft_hz, f_max):
    fr = bearing_frequencies(get_bearing(BEARING), shaft_hz)
    if race == "inner":
        ms = harmonic_markers(fr.bpfi_hz, [1, 2, *WPF_HARMONICS], "WPF", "WPF", labelled={1, 2, 8, 10, 12})
    else:
        ms = harmonic_markers(fr.bpfo_hz, [1, 2, *RPFO_HARMONICS], "RPFO", "RPFO", labelled={1, 2, 12, 14, 16})
    ms += [Marker(g, f"{k + 1}×GMF", "GMF", True) for k, g in enumerate(_gmf_lines(shaft_hz, f_max))]
    return [m for m in ms if m.frequency_hz <= f_max]


# ---------------------------------------------------------------------------------------------------
def wavenumber_sweep(sweep: Sweep, race: str, *, fig_stats: str, fig_spectra: str, fig_bodies: str,
                     fig_force: str):
    """Figures and claims of one wavenumber sweep (P §3.1 inner: Figs. 8, 10, 12, 13; P §3.2 outer:
    Figs. 9, 11, 14, 15)."""
    c = sweep.conditions.reset_index(drop=True)
    ok = (c["status"].astype(str) == "ok").to_numpy() if "status" in c else np.ones(len(c), bool)
    nws = sorted({int(w) for w, o in zip(c["wavenumber"], ok) if o})
    pos = {nw: sweep.find(wavenumber=nw) for nw in nws}
    units = sweep.unit(VERTICAL)
    shaft = sweep.shaft_hz()
    fr = bearing_frequencies(get_bearing(BEARING), shaft)
    z = get_bearing(BEARING).n_elements
    fs = sweep.fs_hz
    label = "inner" if race == "inner" else "outer"
    f_max = min(fs / 2, 4000.0)
    case = _SweepCase(sweep, race, label, nws, pos, units, shaft, fr, z, fs, f_max, _markers(race, shaft, f_max),
                      base=fr.bpfi_hz if race == "inner" else fr.bpfo_hz, name="WPF" if race == "inner" else "RPFO",
                      harm=WPF_HARMONICS if race == "inner" else RPFO_HARMONICS)
    figs, claims = [], []
    for step, number in ((_indicator_claims, fig_stats), (_spectrum_claims, fig_spectra),
                         (_body_claims, fig_bodies), (_force_claims, fig_force)):
        step_figs, step_claims = step(case, number)
        figs += step_figs
        claims += step_claims
    return figs, claims


@dataclass(frozen=True)
class _SweepCase:
    """What the steps of :func:`wavenumber_sweep` share: the sweep, its race, the ok wavenumbers and their run
    positions, the bearing frequencies [Hz] at the sweep's shaft speed, the spectrum markers and the waviness
    line family (``base`` [Hz], ``name``, ``harm``: the high-band harmonics)."""

    sweep: Sweep
    race: str
    label: str
    nws: list
    pos: dict
    units: str
    shaft: float
    fr: object
    z: int
    fs: float
    f_max: float
    markers: list
    base: float
    name: str
    harm: tuple


def _indicator_claims(case: _SweepCase, fig_stats: str):
    """RMS/PPV versus wavenumber (P Figs. 12, 14): the figure, the peaks at Z and 2Z, wavy above healthy."""
    sweep, race, label, nws, pos, units, z = case.sweep, case.race, case.label, case.nws, case.pos, case.units, case.z
    stats = {d: {"rms": [], "ppv": []} for d in ("vertical", "longitudinal")}
    for nw in nws:
        for d, ch in (("vertical", VERTICAL), ("longitudinal", LONGITUDINAL)):
            x = sweep.signal(pos[nw], ch)
            stats[d]["rms"].append(rms(x))
            stats[d]["ppv"].append(ppv(x))
    x_nw = np.array(nws, float)
    wavy = x_nw > 0
    healthy = None
    if 0 in nws:
        i0 = nws.index(0)
        healthy = {"rms": {d: stats[d]["rms"][i0] for d in stats}, "ppv": {d: stats[d]["ppv"][i0] for d in stats}}
    figs = [indicator_sweep_figure(
        fig_stats, x_nw, {d: stats[d]["rms"] for d in stats}, {d: stats[d]["ppv"] for d in stats},
        xlabel=f"{label}-race wavenumber N_w", units=units,
        title=f"RMS and PPV of the motor acceleration versus the {label}-race wavenumber (Δ_w = 4 µm)",
        highlight_x=[n for n in nws if n > 0 and n % z == 0], healthy=healthy)]
    claims = []
    src = "P §3.1, Fig. 12; docs/model.md §7.4 item 2" if race == "inner" else "P §3.2, Fig. 14; docs/model.md §7.4 item 4"
    peaks = [z, 2 * z]  # the paper's claim is about both; a missing case leaves it "not evaluated"
    for d, ind in (("vertical", "rms"), ("vertical", "ppv"), ("longitudinal", "rms")):
        ok_, text = check_local_maxima(x_nw, stats[d][ind], peaks, name=ind.upper())
        claims.append(Claim(f"{label}-peaks-{d}-{ind}", src,
                            f"{label.capitalize()} race: {ind.upper()} of the {d} motor acceleration peaks at "
                            f"N_w = {' and '.join(map(str, peaks))} (multiples of Z = {z})", text, ok_,
                            f"fig{fig_stats}"))
    if healthy is not None and wavy.any():
        ok_, text = check_not_below(np.array(stats["vertical"]["rms"])[wavy], healthy["rms"]["vertical"],
                                    labels=[f"N_w={n}" for n in x_nw[wavy].astype(int)])
        claims.append(Claim(f"{label}-above-healthy", "docs/model.md §7.4 item 2",
                            f"{label.capitalize()} race: every wavy case vibrates at least as much as the healthy "
                            "bearing (within 2 %)", text, ok_, f"fig{fig_stats}"))
    return figs, claims


def _spectrum_claims(case: _SweepCase, fig_spectra: str):
    """Motor spectra of the healthy and N_w = 12, Z, 2Z cases (P Figs. 13, 15) and their line claims."""
    sweep, race, label, pos, units, z, fs = case.sweep, case.race, case.label, case.pos, case.units, case.z, case.fs
    shaft, f_max, markers, base, name, harm = case.shaft, case.f_max, case.markers, case.base, case.name, case.harm
    figs, claims = [], []
    # spectra at 12 / 17 / 34 (P Figs. 13, 15; docs/model.md §3.10 item 14: 12/17/34)
    f_max = min(fs / 2, 4000.0)
    spec = {}
    for nw in (0, 12, z, 2 * z):
        if nw in pos and pos[nw] is not None:
            f, a = spectrum(sweep.signal(pos[nw], VERTICAL), fs)
            spec[nw] = (f, a)
    shown = {("healthy" if nw == 0 else f"N_w = {nw}"): spec[nw] for nw in spec}
    figs.append(motor_spectra_figure(fig_spectra, label, shown, units=units, f_max_hz=f_max,
                                     markers_by_case={k: markers for k in shown}))
    gmf = _gmf_lines(shaft, fs / 2)
    if z in spec:
        f, a = spec[z]
        ok_, text = check_harmonics_dominate(f, a, base, list(harm), gmf, name=name, tolerance=LINE_TOLERANCE)
        claims.append(Claim(f"{label}-{z}-high-band", ("P §3.1, Fig. 13; docs/model.md §7.4 item 3" if race == "inner"
                                                       else "P §3.2, Fig. 15; docs/model.md §7.4 item 4"),
                            f"{label.capitalize()} race, N_w = {z}: {name} harmonics {harm[0]}–{harm[-1]} dominate "
                            "the high band over the gear-mesh harmonics", text, ok_, f"fig{fig_spectra}"))
    if 2 * z in spec:
        f, a = spec[2 * z]
        ok_, text = check_even_harmonics(f, a, base, harm, name=name, tolerance=LINE_TOLERANCE)
        claims.append(Claim(f"{label}-{2 * z}-even", ("P §3.1; docs/model.md §7.3, §7.4 item 3" if race == "inner"
                                                      else "P §3.2; docs/model.md §7.3, §7.4 item 4"),
                            f"{label.capitalize()} race, N_w = {2 * z}: the even {name} harmonics dominate "
                            f"(the fundamental is 2·{name})", text, ok_, f"fig{fig_spectra}"))
    if 0 in spec:
        f, a = spec[0]
        ok_, text = check_dominant_harmonic(f, a, PINION_TEETH * shaft, f_min_hz=100.0)
        claims.append(Claim(f"{label}-healthy-gmf", "P §3.1 (Fig. 13); docs/model.md §7.4 item 1",
                            "Healthy bearing: the motor spectrum above 100 Hz is dominated by the gear mesh",
                            text, ok_, f"fig{fig_spectra}"))
    return figs, claims


def _body_claims(case: _SweepCase, fig_bodies: str):
    """Spectra of the bodies at N_w = Z (P Figs. 8, 9) and the sensitivity order of the added band RMS."""
    sweep, label, pos, units, z, fs, f_max = case.sweep, case.label, case.pos, case.units, case.z, case.fs, case.f_max
    markers, base, harm = case.markers, case.base, case.harm
    figs, claims = [], []
    # bodies (P Figs. 8, 9) and sensitivity (docs/model.md §7.4 item 7)
    if z in pos and pos[z] is not None:
        bodies = {}
        for body, ch in BODIES.items():
            if ch in sweep.channels:
                bodies[body] = spectrum(sweep.signal(pos[z], ch), fs)
        figs.append(component_spectra_figure(fig_bodies, label, bodies, units=units, markers=markers, f_max_hz=f_max))
        if 0 in pos and pos[0] is not None:
            # response to the waviness = wavy/healthy RMS of the band from the WPF (RPFO) fundamental up
            # to the top of the high band, where the waviness lines live (P §3.1–3.2)
            lo, hi = 0.97 * base, harm[-1] * base * 1.03
            for tag, table in (("vertical", BODIES), ("longitudinal", BODIES_X)):
                added = {}
                for body, ch in table.items():
                    if ch in sweep.channels:
                        fw, aw = spectrum(sweep.signal(pos[z], ch), fs)
                        fh, ah = spectrum(sweep.signal(pos[0], ch), fs)
                        added[body] = added_band_rms(band_rms(fw, aw, lo, hi), band_rms(fh, ah, lo, hi))
                ok_, text = check_sensitivity_order(added, ["motor", "wheelset"], ["bogie frame", "car body"],
                                                    unit=sweep.unit(VERTICAL))
                claims.append(Claim(f"{label}-bodies-{tag}", "P §3 (Figs. 8–9); docs/model.md §7.4 item 7",
                                    f"{label.capitalize()} race, N_w = {z}, {tag}: the waviness adds more vibration to "
                                    f"motor and wheelset than to bogie and car body (RMS added in {lo:.0f}–{hi:.0f} Hz)",
                                    text, ok_, f"fig{fig_bodies}"))
    return figs, claims


def _force_claims(case: _SweepCase, fig_force: str):
    """One roller's contact force at N_w = Z (P Figs. 10, 11): cage frequency and wave-meeting line."""
    sweep, race, label, pos, shaft, fr, z, fs = (case.sweep, case.race, case.label, case.pos, case.shaft, case.fr,
                                                 case.z, case.fs)
    name = case.name
    figs, claims = [], []
    if z in pos and pos[z] is not None and ROLLER_FORCE in sweep.channels:
        force = sweep.signal(pos[z], ROLLER_FORCE)
        t = np.arange(force.size) / fs
        wave_meet = z * (shaft - fr.ftf_hz) if race == "inner" else z * fr.ftf_hz  # docs/model.md §7.2
        fmarks = [Marker(fr.ftf_hz, "f_c", "FTF"), Marker(2 * fr.ftf_hz, "2f_c", "FTF", False),
                  Marker(wave_meet, name, "WPF" if race == "inner" else "RPFO")]
        figs.append(contact_force_figure(fig_force, label, t, force, fs_hz=fs, markers=fmarks, f_max_hz=800.0))
        fF, aF = spectrum(force, fs)
        ok_, text = check_dominant_line(fF, aF, fr.ftf_hz, f_min_hz=2.0, name="f_c")
        claims.append(Claim(f"{label}-force-cage", "P §3 (Figs. 10–11); docs/model.md §7.4 item 6",
                            f"{label.capitalize()} race: the cage frequency dominates the contact force of one roller",
                            text, ok_, f"fig{fig_force}"))
        ok_, text = check_line_present(fF, aF, wave_meet, name=name, tolerance=LINE_TOLERANCE)
        claims.append(Claim(f"{label}-force-wave", "P §3 (Figs. 10–11); docs/model.md §7.2, §7.4 item 6",
                            f"{label.capitalize()} race, N_w = {z}: the wave-meeting frequency {name} is superposed "
                            "on the roller force", text, ok_, f"fig{fig_force}"))
    return figs, claims


def check_dominant_harmonic(f, amp, base_hz, *, f_min_hz=100.0, tolerance=0.01, name="GMF"):
    """True when the largest line above ``f_min_hz`` lies within ``tolerance`` of a harmonic of ``base_hz``."""
    f, amp = np.asarray(f, float), np.asarray(amp, float)
    i = int(np.argmax(np.where(f >= f_min_hz, amp, -np.inf)))
    k = max(1, round(f[i] / base_hz))
    ok = abs(f[i] - k * base_hz) <= tolerance * k * base_hz
    return bool(ok), f"largest line above {f_min_hz:g} Hz at {f[i]:.1f} Hz; {k}×{name} = {k * base_hz:.1f} Hz"


def amplitude_sweep(sweep: Sweep, *, figures=(("inner", "16"), ("outer", "17"))):
    """Figs. 16–17 and the monotonic-increase claims (P §3.3; docs/model.md §7.4 item 5)."""
    figs, claims = [], []
    units = sweep.unit(VERTICAL)
    c = sweep.conditions.reset_index(drop=True)
    for race, number in figures:
        rows = [(float(a), i) for i, (r, a) in enumerate(zip(c["race"].astype(str), c["amplitude_um"]))
                if r == race and sweep.find(race=race, amplitude_um=float(a)) == i]
        if not rows:
            continue
        rows.sort()
        amps = np.array([a for a, _ in rows])
        stats = {d: {"rms": [rms(sweep.signal(i, ch)) for _, i in rows], "ppv": [ppv(sweep.signal(i, ch)) for _, i in rows]}
                 for d, ch in (("vertical", VERTICAL), ("longitudinal", LONGITUDINAL))}
        figs.append(indicator_sweep_figure(
            number, amps, {d: stats[d]["rms"] for d in stats}, {d: stats[d]["ppv"] for d in stats},
            xlabel=f"{race}-race waviness amplitude Δ_w [µm]", units=units,
            title=f"RMS and PPV of the motor acceleration versus the {race}-race waviness amplitude (N_w = 17)"))
        ok_r, t_r = check_increasing(amps, stats["vertical"]["rms"], name="RMS")
        ok_p, t_p = check_increasing(amps, stats["vertical"]["ppv"], name="PPV")
        claims.append(Claim(f"{race}-amplitude", f"P §3.3, Fig. {number}; docs/model.md §7.4 item 5",
                            f"{race.capitalize()} race, N_w = 17: RMS and PPV of the vertical motor acceleration increase "
                            "monotonically with the waviness amplitude", f"{t_r}; {t_p}", bool(ok_r and ok_p),
                            f"fig{number}"))
    return figs, claims


def rig_signatures(sweep: Sweep, *, figure_number="R1"):
    """docs/model.md §7.3 frequency/direction signatures on the bearing rig (``quick`` recipe: healthy and
    inner/outer waviness at N_w = qZ and qZ + 1): each wavy run shows the line
    :func:`diagnostics.kinematics.waviness_lines` predicts, stronger than in the healthy run."""
    geometry = get_bearing(BEARING)
    c = sweep.conditions.reset_index(drop=True)
    shaft = sweep.shaft_hz()
    h = sweep.find(race="none")
    claims, spectra, markers = [], {}, {}
    fs = sweep.fs_hz
    chans = [ch for ch in ("housing_acc_z", "housing_acc_x") if ch in sweep.channels]
    if not chans:
        return [], []
    healthy = {ch: spectrum(sweep.signal(h, ch), fs) for ch in chans} if h is not None else {}
    done = set()
    for i, (race, nw) in enumerate(zip(c["race"].astype(str), c["wavenumber"])):
        nw = int(nw)
        if race == "none" or (race, nw) in done or sweep.find(race=race, wavenumber=nw) != i:
            continue
        done.add((race, nw))
        lines = waviness_lines(geometry, shaft, race, nw, n_max=1)
        if not lines:
            continue
        line = lines[0]
        rotating = "rotating" in line["mechanism"]
        dirs = chans if rotating else chans[:1]  # load line = z
        parts, ok = [], True
        for ch in dirs:
            f, a = spectrum(sweep.signal(i, ch), fs)
            present, text = check_line_present(f, a, line["frequency_hz"], name=line["label"])
            ratio_ok = True
            if ch in healthy:
                fh, ah = healthy[ch]
                r = peak_amplitude(f, a, line["frequency_hz"]) / peak_amplitude(fh, ah, line["frequency_hz"])
                ratio_ok = r > 2.0
                text += f", ×{r:.3g} the healthy run"
            ok = ok and bool(present) and ratio_ok
            parts.append(f"{ch}: {text}")
            if ch == "housing_acc_z":
                spectra[f"{race} N_w = {nw}"] = (f, a)
                markers[f"{race} N_w = {nw}"] = [Marker(line["frequency_hz"], line["label"], "WPF" if race == "inner" else "RPFO")]
        claims.append(Claim(f"rig-{race}-{nw}", "docs/model.md §7.3",
                            f"Bearing rig, {race} race, N_w = {nw}: a {line['mechanism']} force line at "
                            f"{line['label']} = {line['frequency_hz']:.1f} Hz"
                            + (" in both directions" if rotating else " along the load line"),
                            "; ".join(parts), ok, f"fig{figure_number}"))
    figs = []
    if spectra:
        if "housing_acc_z" in healthy:
            spectra = {"healthy": healthy["housing_acc_z"], **spectra}
        fig = motor_spectra_figure(figure_number, "inner", spectra, units=sweep.unit("housing_acc_z"),
                                   markers_by_case=markers, f_max_hz=min(fs / 2, 1500.0))
        fig.title = "Bearing rig: waviness force lines (docs/model.md §7.3)"
        fig.caption = ("Housing acceleration (vertical = load line) of the bearing rig for the quick recipe; dashed: "
                       "the line docs/model.md §7.3 predicts for each wavenumber (q·WPF along the load line for N_w = qZ, "
                       "q·WPF ± f_s rotating for N_w = qZ ± 1, q·RPFO for the outer race).")
        figs.append(fig)
    return figs, claims


def waviness_geometry(race, number, *, angle_rad, radius_m, stiffness_ratio, nominal_radius_m, wavenumber,
                      amplitude_um, load_n=None):
    """Figs. 6/7 from arrays computed with the simulator's contact model (see the reproduce CLI)."""
    from racewave.diagnostics.report.reproduction import waviness_geometry_figure

    return waviness_geometry_figure(number, race, angle_rad, radius_m, np.asarray(stiffness_ratio, float),
                                    nominal_radius_m=nominal_radius_m, nominal_stiffness=1.0,
                                    wavenumber=wavenumber, amplitude_um=amplitude_um, load_n=load_n)


__all__ = ["Sweep", "rms", "ppv", "spectrum", "band_rms", "wavenumber_sweep", "amplitude_sweep", "rig_signatures",
           "waviness_geometry", "check_dominant_harmonic", "SpectrumPlot"]
