"""The paper's study, end to end: dataset recipes → HDF5 datasets → sweeps → figures and claims → report.

:func:`reproduce_paper` generates the study through the dataset recipes (``datasets/paper-inner-wavenumber.toml``,
``paper-outer-wavenumber.toml``, ``paper-amplitude.toml`` and the bearing-rig ``quick.toml``) with
:func:`racewave.simulator.build.generate` into ``OUT/data/*.h5`` (re-used when complete and generated from
the same recipe), reads them back with :func:`racewave.diagnostics.io.dataset.open_dataset`, and writes
``OUT/index.html`` (+ ``index.json``): analogues of P Figs. 6–17 and the claims table
(:mod:`racewave.simulator.study.paper`), rendered by :mod:`racewave.diagnostics.report.reproduction`.

``quick=True`` runs the same sweeps with shorter runs (0.8 s simulated, 0.3 s transient, 0.5 s analysed)
and without the N_w = 7 case (not needed by any claim). The default is the full study as the recipes state
it (3 s runs, 21 distinct simulations).

Two modes, side by side (docs/locomotive.md, "Two stiffness-excitation modes"). ``default`` is racewave's
physics: the contact-stiffness excitation from the signed total curvature of the wavy race (docs/model.md
§3.5 items 1–4). ``paper-emulation`` re-runs the three paper sweeps with P-Eqs.(18)–(21) read literally —
the curvature of the wave alone, ``R_w = 1/ρ_w``, with the wave-radius cap at 1000 m, where it no longer
hides the twice-per-wave blow-up of ``R_w`` (the locomotive preset :data:`EMULATION_PRESET`). The emulation is the paper's
formula, not a physical model: it is there to show which of the paper's claims follow from it. The
bearing-rig signatures are checked in the default mode only, and so are the faults of docs/faults.md (figures
F1–F3 and the score on simulated records of every fault type, :mod:`racewave.simulator.study.faults`: direct rig
runs, the same in ``--quick`` and in the full study).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from racewave.diagnostics.errors import InputError

__all__ = ["reproduce_paper", "ReproductionResult", "recipes_folder", "quick_recipe", "emulation_recipe", "dump_toml",
           "geometry_figures", "PAPER_RECIPES", "RIG_RECIPE", "MODES", "EMULATION", "EMULATION_PRESET"]

PAPER_RECIPES = ("paper-inner-wavenumber", "paper-outer-wavenumber", "paper-amplitude")
RIG_RECIPE = "quick"
#: --quick: simulated seconds, transient [s] and the wavenumbers kept (every claim's cases and neighbours)
QUICK_DURATION_S = 0.8
QUICK_TRANSIENT_S = 0.3
QUICK_WAVENUMBERS = [0, 12, 17, 22, 29, 34, 39]
QUICK_AMPLITUDES_UM = [0.0, 4.0, 8.0, 16.0]
#: --quick: the torques kept of the load sweep (DE load ≈ 15, 45, 90 kN)
QUICK_TORQUES_KNM = [1.0, 3.0, 6.3]
#: the operating-point sweep (figure L1); optional: a recipes folder without it skips the figure
LOAD_RECIPE = "paper-load-sweep"
#: contact load for the stiffness curves of Figs. 6–7 [N] (docs/model.md §3.5 check value)
FIG67_LOAD_N = 5000.0
#: the study's modes: racewave's physics, and the paper's stiffness-excitation formula read literally
DEFAULT, EMULATION = "default", "paper-emulation"
MODES = (DEFAULT, EMULATION)
#: locomotive preset of the paper emulation (P-Eqs.(18)–(21) as printed, docs/model.md §3.5 literal mode): the
#: wave-only curvature radius with its cap at 1000 m, i.e. within 2 % (inner) / 5 % (outer) of the uncapped
#: formula in the high band (simulator.models.bearing.PAPER_EMULATION; tests/validation/test_paper_emulation.py)
EMULATION_PRESET = "hx-paper-emulation"


def recipes_folder(folder=None) -> Path:
    """The folder holding the study's recipes: ``folder`` when given, else ``datasets/`` of the source tree
    this package runs from (an editable install or a checkout). Raises ``InputError`` naming what is missing."""
    d = Path(folder) if folder else Path(__file__).resolve().parents[2] / "datasets"
    missing = [n for n in (*PAPER_RECIPES, RIG_RECIPE) if not (d / f"{n}.toml").is_file()]
    if missing:
        raise InputError(f"recipes {', '.join(m + '.toml' for m in missing)} not found in {d}; "
                         "give the folder with --recipes")
    return d


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dump_toml(data: dict, header: str = "") -> str:
    """A small TOML writer for recipe-shaped data (tables of scalars, lists and inline tables)."""
    lines = [f"# {h}" for h in header.splitlines()] + ([""] if header else [])
    for table, body in data.items():
        blocks = body if isinstance(body, list) else [body]
        for block in blocks:
            lines.append(f"[[{table}]]" if isinstance(body, list) else f"[{table}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in block.items()]
            lines.append("")
    return "\n".join(lines)


def quick_recipe(text: str) -> str:
    """The ``--quick`` variant of a paper recipe: shorter runs, shorter transient, reduced grid."""
    import tomllib

    data = tomllib.loads(text)
    data["dataset"]["name"] = data["dataset"]["name"] + "-quick"
    data["dataset"]["description"] = "quick variant (racewave reproduce --quick) of: " + data["dataset"].get(
        "description", "")
    base = data["base"]
    base["duration_s"] = QUICK_DURATION_S
    overrides = dict(base.get("overrides", {}))
    operation = dict(overrides.get("operation", {}))
    operation["transient_s"] = QUICK_TRANSIENT_S
    overrides["operation"] = operation
    base["overrides"] = overrides
    grids = data["grid"] if isinstance(data["grid"], list) else [data["grid"]]
    for g in grids:
        if isinstance(g.get("wavenumber"), list) and len(g["wavenumber"]) > 2:
            g["wavenumber"] = [w for w in g["wavenumber"] if w in QUICK_WAVENUMBERS]
        if isinstance(g.get("amplitude_um"), list) and len(g["amplitude_um"]) > 2:
            g["amplitude_um"] = [a for a in g["amplitude_um"] if a in QUICK_AMPLITUDES_UM]
        if isinstance(g.get("torque_knm"), list) and len(g["torque_knm"]) > 3:
            g["torque_knm"] = [q for q in g["torque_knm"] if q in QUICK_TORQUES_KNM] or g["torque_knm"][:: 2]
    if "windows" in data:
        data["windows"]["length_s"] = 0.0
    return dump_toml(data, f"derived by racewave reproduce --quick from {data['dataset']['name'][:-6]}.toml")


def emulation_recipe(text: str) -> str:
    """The paper-emulation variant of a paper recipe: the same grid, seeds, overrides and runs from the preset
    :data:`EMULATION_PRESET` instead of ``hx-locomotive``, ``-emulation`` appended to the name."""
    import tomllib

    data = tomllib.loads(text)
    name = data["dataset"]["name"]
    data["dataset"]["name"] = name + "-emulation"
    data["dataset"]["description"] = ("paper emulation (P-Eqs.(18)-(21) as printed, racewave reproduce) of: "
                                      + data["dataset"].get("description", ""))
    base = data["base"]
    if base.get("preset", "hx-locomotive") != "hx-locomotive":
        raise InputError(f"the paper emulation replaces the preset hx-locomotive, got {base.get('preset')!r}")
    base["preset"] = EMULATION_PRESET
    return dump_toml(data, f"derived by racewave reproduce (mode {EMULATION}) from {name}.toml")


def _read_recipes(folder, quick, modes=(DEFAULT,)):
    """``{(name, mode): recipe text}`` of the study (the ``--quick`` variants when asked; the paper recipes
    once per mode, the rig recipe in the default mode), each parsed and validated with
    :func:`simulator.build.load_recipe`; a bad file raises ``InputError`` naming it."""
    import tomllib

    from racewave.simulator.build import load_recipe

    texts = {}
    optional = [LOAD_RECIPE] if (folder / f"{LOAD_RECIPE}.toml").is_file() else []
    for name in (*PAPER_RECIPES, *optional, RIG_RECIPE):
        path = folder / f"{name}.toml"
        for mode in modes:
            if name == RIG_RECIPE and mode != DEFAULT:
                continue
            try:
                text = path.read_text(encoding="utf-8")
                if quick and name != RIG_RECIPE:
                    text = quick_recipe(text)
                if mode == EMULATION:
                    text = emulation_recipe(text)
                load_recipe(text)
            except (tomllib.TOMLDecodeError, UnicodeDecodeError, KeyError, TypeError, ValueError) as exc:
                detail = f"lacks {exc}" if isinstance(exc, KeyError) else str(exc)
                raise InputError(f"recipe {path}: {' '.join(detail.split())}") from None
            texts[(name, mode)] = text
    return texts


def _existing(text, path):
    """``(same recipe, complete)`` of the dataset already at ``path``, or None when there is none."""
    from racewave.simulator.build import load_recipe
    from racewave.diagnostics.io.dataset import open_dataset

    if not path.exists():
        return None
    try:
        with open_dataset(path) as ds:
            return ds.attrs.get("recipe_sha256") == load_recipe(text).sha256, bool(ds.complete)
    except ValueError:
        return False, False


def _generate(text, path, workers, scheduler, log):
    from racewave.simulator.build import generate, load_recipe

    recipe = load_recipe(text)
    overwrite = resume = False
    state = _existing(text, path)
    if state is not None:
        same, complete = state
        if same and complete:
            log(f"  {path.name}: complete, re-used")
            return path
        overwrite, resume = (not same), same
    else:
        from racewave.diagnostics.io.dataset import journal_dir

        resume = journal_dir(path).is_dir()  # an interrupted generation: complete it
    t0 = time.perf_counter()
    summary = generate(recipe, path, workers=workers, scheduler=scheduler, resume=resume,
                       overwrite=overwrite)
    log(f"  {path.name}: {getattr(summary, 'n_runs', '?')} runs in {time.perf_counter() - t0:.0f} s")
    return path


def _load_sweep(path, channels=None):
    import numpy as np

    from .paper import Sweep
    from racewave.diagnostics.io.dataset import open_dataset

    with open_dataset(path) as ds:
        cond = ds.conditions
        ok = np.flatnonzero(cond["status"].astype(str).to_numpy() == "ok")
        chans = [c for c in (channels or ds.channels) if c in ds.channels]
        sig = ds.signals(ok, chans) if ok.size else np.empty((0, len(chans), ds.n_samples))
        units = [ds.units(c) for c in chans]
        attrs = {k: ds.attrs.get(k) for k in ("recipe_name", "recipe_sha256", "git_commit", "code_version", "seed")}
        return Sweep(name=str(attrs.get("recipe_name") or path.stem), conditions=cond.iloc[ok].reset_index(),
                     channels=chans, units=units, fs_hz=ds.fs_hz, signals=sig), attrs, int(len(cond) - ok.size)


def geometry_figures(mode=DEFAULT):
    """Figs. 6–7: race radius (docs/model.md §3.4) and the roller–race contact-stiffness ratio of the
    simulator's contact model (:func:`simulator.core.bearing.wavy_stiffness_ratio`, docs/model.md §3.5) at
    N_w = 17, Δ_w = 4 µm and a contact load of 5 kN; ``mode`` = :data:`EMULATION` draws the paper's formula
    read literally (figures 6E, 7E)."""
    import numpy as np

    from .paper import waviness_geometry
    from racewave.simulator.core.bearing import STIFF_LITERAL, STIFF_SIGNED, wavy_stiffness_ratio
    from racewave.simulator.models.bearing import BearingModel

    emulate = mode == EMULATION
    from racewave.simulator.models.bearing import PAPER_EMULATION

    options = PAPER_EMULATION if emulate else {}
    figs = []
    sigma = np.linspace(0.0, 2 * math.pi, 1441 if not emulate else 12241)  # the emulation's dips are narrow
    for race, number in (("inner", "6"), ("outer", "7")):
        model = BearingModel(race=race, wavenumber=17, wave_amplitude_m=4e-6, **options)
        fpar, _ = model.pack()
        geo = model.geometry
        r0 = geo.inner_race_radius_m if race == "inner" else geo.outer_race_radius_m
        # material toward the roller is positive (docs/model.md §3.4): the inner radius grows, the outer shrinks
        sign = 1.0 if race == "inner" else -1.0
        radius = r0 + sign * 4e-6 * np.sin(17 * sigma)
        stiff = STIFF_LITERAL if emulate else STIFF_SIGNED
        ratio = np.array([wavy_stiffness_ratio(17 * s, FIG67_LOAD_N, race == "inner", fpar, stiff, 17)
                          for s in sigma])
        fig = waviness_geometry(race, number, angle_rad=sigma, radius_m=radius, stiffness_ratio=ratio,
                                nominal_radius_m=r0, wavenumber=17, amplitude_um=4.0, load_n=FIG67_LOAD_N)
        figs.append(_as_emulation(fig) if emulate else fig)
    return figs


def _as_emulation(fig):
    """Relabel a figure of the emulation mode: number ``nE``, title and caption say what it is."""
    fig.number = f"{fig.number}E"
    fig.key = f"{fig.key}E"
    fig.title = f"Paper emulation — {fig.title}"
    fig.caption = ("Paper emulation: the contact-stiffness excitation of P-Eqs.(18)–(21) read literally (the "
                   "curvature of the wave alone, wave radius capped at 1000 m), not racewave's physics. "
                   + fig.caption)
    return fig


def _figure_order(fig):
    num = str(fig.number)
    base, emu = (num[:-1], 1) if num.endswith("E") else (num, 0)
    try:
        return (int(base), emu, "")
    except ValueError:
        return (100, emu, num)


@dataclass(frozen=True)
class ReproductionResult:
    """What :func:`reproduce_paper` produced.

    report : Path        the written ``index.html``
    claims : list        :class:`racewave.diagnostics.report.Claim` of the default mode, in report order
    provenance : dict    recipe, dataset and code identification shown on the page
    emulation_claims : list   the same claims in the paper-emulation mode (empty when it was not run)
    load_points : dict   ``{"physics" | "emulation": [LoadPoint, ...]}`` of the operating-point sweep (figure L1)
    """

    report: Path
    claims: list = field(default_factory=list)
    provenance: dict = field(default_factory=dict)
    emulation_claims: list = field(default_factory=list)
    load_points: dict = field(default_factory=dict)

    @property
    def n_pass(self) -> int:
        return sum(c.passed is True for c in self.claims)

    @property
    def n_fail(self) -> int:
        return sum(c.passed is False for c in self.claims)

    @property
    def n_not_evaluated(self) -> int:
        return len(self.claims) - self.n_pass - self.n_fail

    def to_dict(self) -> dict:
        out = {"report": str(self.report), "claims": [c.to_dict() for c in self.claims], "pass": self.n_pass,
               "fail": self.n_fail, "not_evaluated": self.n_not_evaluated}
        if self.load_points:
            out["load_sweep"] = {m: [p.to_dict() for p in pts] for m, pts in self.load_points.items()}
        if self.emulation_claims:
            e = self.emulation_claims
            out["emulation"] = {"claims": [c.to_dict() for c in e], "pass": sum(c.passed is True for c in e),
                                "fail": sum(c.passed is False for c in e),
                                "not_evaluated": sum(c.passed is None for c in e)}
        return out


def reproduce_paper(output, *, quick=False, recipes=None, workers=None, scheduler=None, log=print, modes=MODES,
                    overwrite=False):
    """Run the paper's study and write its report into the folder ``output``; returns a :class:`ReproductionResult`.

    Parameters
    ----------
    output : path
        Report folder (created); datasets go to ``output/data``.
    quick : bool
        Shorter runs and a reduced grid (see the module docstring).
    recipes : path, optional
        Folder with the recipes (default :func:`recipes_folder`).
    workers, scheduler
        As :func:`racewave.simulator.build.generate` (local processes, or a Dask ``tcp://`` address).
    log : callable
        Receives one progress line at a time.
    modes : sequence of str
        :data:`MODES` to run (default both; the default mode always runs).
    overwrite : bool
        Replace an existing report (``index.html``/``index.json``) and datasets of other recipes in
        ``output/data``. Without it such an ``output`` is refused (``InputError``) before anything runs;
        datasets of the same recipes are re-used (complete) or completed (interrupted) either way.
    """
    from racewave import __version__
    from racewave.diagnostics.report import write_reproduction_report

    unknown = sorted(set(modes) - set(MODES))
    if unknown:
        raise InputError(f"modes must be among {list(MODES)}, got {unknown}")
    modes = tuple(m for m in MODES if m in modes or m == DEFAULT)
    t_start = time.perf_counter()
    out = Path(output)
    if out.exists() and not out.is_dir():
        raise InputError(f"output must be a folder, got the file {out}")
    texts = _read_recipes(recipes_folder(recipes), quick, modes)  # every recipe checked before anything is created
    data_dir = out / "data"
    targets = _dataset_targets(out, data_dir, texts, quick, overwrite)
    data_dir.mkdir(parents=True, exist_ok=True)
    log(f"racewave reproduce{' --quick' if quick else ''} ({', '.join(modes)}): generating into {data_dir}")
    paths, provenance = {}, {"mode": "quick" if quick else "full", "racewave": __version__,
                             "stiffness-excitation modes": ", ".join(modes)}
    for key, text in texts.items():
        paths[key] = _generate(text, targets[key], workers, scheduler, log)

    figures, claims_by_mode = [], {}
    failed_runs = 0
    for mode in modes:
        f, c, nfail = _mode_results(mode, paths, provenance, log)
        figures += f
        claims_by_mode[mode] = c
        failed_runs += nfail
    load_points_by_mode, fig, nfail = _load_results(modes, paths, provenance)
    failed_runs += nfail
    if fig is not None:
        figures.append(fig)
    figures.sort(key=_figure_order)
    if failed_runs:
        provenance["runs not ok"] = str(failed_runs)
    provenance["wall time"] = f"{time.perf_counter() - t_start:.0f} s"
    emulation = claims_by_mode.get(EMULATION, [])
    index = write_reproduction_report(figures, claims_by_mode[DEFAULT], out / "index.html", provenance=provenance,
                                      quick=quick, emulation_claims=emulation or None)
    return ReproductionResult(report=Path(index), claims=list(claims_by_mode[DEFAULT]), provenance=provenance,
                              emulation_claims=list(emulation), load_points=load_points_by_mode)


def _dataset_targets(out: Path, data_dir: Path, texts: dict, quick: bool, overwrite: bool) -> dict:
    """The dataset file of every (recipe, mode) of ``texts`` in ``data_dir``; without ``overwrite``, an
    ``InputError`` naming the first existing report file or dataset of another recipe (before anything runs)."""
    targets = {}
    for (name, mode), text in texts.items():
        stem = name + ("-quick" if quick and name != RIG_RECIPE else "") + ("-emulation" if mode == EMULATION else "")
        targets[(name, mode)] = data_dir / f"{stem}.h5"
    if not overwrite:  # refuse before anything runs: nothing existing is replaced without --overwrite
        clash = [out / f for f in ("index.html", "index.json") if (out / f).exists()]
        clash += [p for (key, p) in targets.items()
                  if (state := _existing(texts[key], p)) is not None and not state[0]]
        if clash:
            more = f" (and {len(clash) - 1} more)" if len(clash) > 1 else ""
            raise InputError(f"-o: {clash[0]} exists{more}; pass --overwrite to replace it")
    return targets


def _mode_results(mode: str, paths: dict, provenance: dict, log):
    """Figures, claims and the number of runs not ok of one stiffness-excitation ``mode``: the wavenumber and
    amplitude sweeps, and in the default mode the rig signatures and the fault figures; the datasets used go
    into ``provenance``."""
    from .paper import amplitude_sweep, rig_signatures, wavenumber_sweep

    figures, claims, failed_runs = [], [], 0
    emulate = mode == EMULATION
    figures += geometry_figures(mode)
    tag = " (paper emulation)" if emulate else ""
    for name, race, numbers in (("paper-inner-wavenumber", "inner", ("12", "13", "8", "10")),
                                ("paper-outer-wavenumber", "outer", ("14", "15", "9", "11"))):
        sweep, attrs, nfail = _load_sweep(paths[(name, mode)])
        failed_runs += nfail
        provenance[f"{name}{tag}"] = f"{paths[(name, mode)]} (recipe sha256 {str(attrs.get('recipe_sha256'))[:12]}, " \
                                     f"{len(sweep.conditions)} ok runs, {nfail} not ok)"
        f, c = wavenumber_sweep(sweep, race, fig_stats=numbers[0], fig_spectra=numbers[1], fig_bodies=numbers[2],
                                fig_force=numbers[3])
        # the emulation adds the indicator sweep and the spectra (what its claims are about)
        figures += [_as_emulation(x) for x in f if x.number in numbers[:2]] if emulate else f
        claims += c
        provenance.setdefault("git commit", str(attrs.get("git_commit")))
    sweep, attrs, nfail = _load_sweep(paths[("paper-amplitude", mode)])
    failed_runs += nfail
    provenance[f"paper-amplitude{tag}"] = f"{paths[('paper-amplitude', mode)]} (recipe sha256 " \
                                          f"{str(attrs.get('recipe_sha256'))[:12]}, {len(sweep.conditions)} ok runs, " \
                                          f"{nfail} not ok)"
    f, c = amplitude_sweep(sweep)
    figures += [] if emulate else f
    claims += c
    if not emulate:
        rig, attrs, nfail = _load_sweep(paths[(RIG_RECIPE, DEFAULT)])
        provenance[RIG_RECIPE] = f"{paths[(RIG_RECIPE, DEFAULT)]} (recipe sha256 {str(attrs.get('recipe_sha256'))[:12]})"
        f, c = rig_signatures(rig)
        figures += f
        claims += c
        from .faults import fault_figures

        f, c = fault_figures(log)
        figures += f
        claims += c
        provenance["faults (figures F1-F3, claims rig-fault-*)"] = (
            "direct bearing-rig runs with fixed seeds, default random slip (simulator/study/faults.py)")
    return figures, claims, failed_runs


def _load_results(modes, paths: dict, provenance: dict):
    """Points of the load sweep per mode (``physics``/``emulation``), its figure (or None) and the number of
    runs not ok; the datasets used go into ``provenance``."""
    failed_runs = 0
    load_points_by_mode = {}
    for mode in modes:
        if (LOAD_RECIPE, mode) in paths:
            from .load import load_points

            sweep, attrs, nfail = _load_sweep(paths[(LOAD_RECIPE, mode)])
            failed_runs += nfail
            tag = " (paper emulation)" if mode == EMULATION else ""
            provenance[f"{LOAD_RECIPE}{tag}"] = f"{paths[(LOAD_RECIPE, mode)]} (recipe sha256 " \
                                                f"{str(attrs.get('recipe_sha256'))[:12]}, {len(sweep.conditions)} ok runs)"
            load_points_by_mode["physics" if mode == DEFAULT else "emulation"] = load_points(sweep)
    fig = None
    if load_points_by_mode:
        from .load import load_sweep_figure

        fig = load_sweep_figure(load_points_by_mode)
    return load_points_by_mode, fig, failed_runs
