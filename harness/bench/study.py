"""`raymarch bench`: what accuracy costs in time, for every marcher of common/march.glsl and the clouds.

For each scene (harness/bench/sweep.py) the reference picture is built first (closed form in
float64, harness/bench/reference.py, or a very-high-step render), then every setting of the sweep
is rendered (harness/bench/run.py) and measured against it (harness/bench/metrics.py). The run
stores each scene's results under out/bench/scenes/ (harness/bench/store.py), then writes, from
every stored scene, out/bench/results.json and results.csv, the plots (harness/bench/plots.py) and
out/bench/report.md (harness/bench/report.py, whose answers harness/bench/answers.py finds in the
results). With `docs=True` (`make bench`) it also copies the plots the README shows to
docs/img/bench-*.png and the report's key table into docs/bench.md. A report, never a test: the
tests (tests/test_bench.py) assert what the numbers must satisfy, not how fast they are.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time

import numpy as np
from tqdm import tqdm

from ..errors import UsageError
from ..session import Session
from .cloud_reference import segmented_picture
from .cloud_sweep import cloud_reference_defines
from .metrics import measure, psnr, reference_from_render, with_times
from .model import BenchRun, Reference, Scene, SceneRun, Setting
from .plots import ERROR_LABELS
from .reference import ANALYTIC
from .run import SettingRenderer
from .scenes import SCENE_BY_NAME, SCENES
from .store import conditions, shader_hash
from .sweep import sweep

SURFACE_SIZE = {True: (160, 90), False: (320, 180)}  # quick, full
CLOUD_SIZE = {True: (96, 54), False: (160, 90)}
DEFAULT_REPEATS = 6  # one warm-up draw (it compiles) and five timed
ACCUMULATED_SUFFIX = " (8 frames)"


def scene_size(scene: Scene, quick: bool) -> tuple[int, int]:
    return CLOUD_SIZE[quick] if scene.volume else SURFACE_SIZE[quick]


def build_reference(renderer: SettingRenderer, scene: Scene, quick: bool) -> tuple[Reference, str]:
    """The scene's reference picture and a line saying what it is (and how converged)."""
    w, h = renderer.frame.width, renderer.frame.height
    if scene.reference == "analytic":
        return ANALYTIC[scene.name](w, h), "closed form, float64 (harness/bench/reference.py)"
    defines = cloud_reference_defines(quick) if scene.volume else dict(scene.reference_defines)
    rendered = renderer.reference(scene, defines)
    ref = reference_from_render(rendered.image, rendered.depth, scene.pixel_radius(h))
    spec = " ".join(f"{k}={v}" for k, v in defines.items())
    note = f"render with {spec}"
    if rendered.step_cap is not None:
        note += f"; {100 * rendered.step_cap.mean():.2f}% of its rays ended on the step cap"
    check = _convergence_defines(scene, defines)
    if check is not None:
        if scene.volume:
            other = segmented_picture(lambda d: renderer.picture(scene, d), check)
        else:
            other = renderer.picture(scene, check)
        what = " ".join(f"{k}={v}" for k, v in check.items() if defines.get(k) != v)
        note += f"; against {what}: PSNR {psnr(ref.color, np.clip(other[..., :3], 0.0, 1.0)):.1f} dB"
    return ref, note


def _convergence_defines(scene: Scene, defines: dict[str, str]) -> dict[str, str] | None:
    """A coarser variant of a render reference: if it agrees, the reference has converged."""
    if scene.volume:
        return {**defines, "CLOUD_STEPS": str(int(defines["CLOUD_STEPS"]) // 2)}
    return {**defines, "STEP_SCALE": "1.0", "EPSILON": "1e-4", "MAX_STEPS": "2048"}


MAP_COST_EVALUATIONS = 16  # per pixel in the probe; "hundred" costs a microsecond each


def map_cost_ns(renderer: SettingRenderer, scene: Scene, rounds: int = 2) -> float | None:
    """Nanoseconds one evaluation of the scene's map costs at one pixel: shaders/bench/bench.glsl's
    MAP_COST_PROBE, MAP_COST_EVALUATIONS evaluations along each ray against none, timed
    interleaved (BENCH_OUTPUT 1, whose output uses their sum), the median difference divided out."""
    if scene.volume:
        return None
    none = {"BENCH_OUTPUT": "1", "MAP_COST_PROBE": "0"}
    some = {**none, "MAP_COST_PROBE": str(MAP_COST_EVALUATIONS)}
    base: list[float] = []
    probe: list[float] = []
    for _ in range(rounds):
        base += renderer.time_draws(scene, none)
        probe += renderer.time_draws(scene, some)
    pixels = renderer.frame.width * renderer.frame.height
    extra = max(statistics.median(probe) - statistics.median(base), 0.0)
    return 1e9 * extra / (MAP_COST_EVALUATIONS * pixels)


def run_scene(
    session: Session,
    scene: Scene,
    quick: bool,
    repeats: int = DEFAULT_REPEATS,
    settings: list[Setting] | None = None,
    size: tuple[int, int] | None = None,
    keep_pictures: bool | None = None,
    progress: bool = True,
    timing_passes: int = 1,
) -> SceneRun:
    """Build the reference, render and measure every setting (the scene's sweep by default).

    With timing_passes = 2 every setting is timed a second time after the whole sweep, in reverse
    order, and its time is the median of both passes' draws: a burst of other work on a shared
    machine then lands on a few draws of many settings, not on all the draws of a few."""
    start = time.perf_counter()
    size = size or scene_size(scene, quick)
    renderer = SettingRenderer(session, size, repeats)
    reference, note = build_reference(renderer, scene, quick)
    run = SceneRun(scene, size, reference, note)
    keep_all = scene.volume if keep_pictures is None else keep_pictures
    todo = sweep(scene, quick) if settings is None else settings
    draws: list[list[float]] = []
    bar = None if progress else True  # None: a bar on a terminal only (tqdm's own check)
    for setting in tqdm(todo, desc=f"{scene.name:9}", unit="run", disable=bar, file=sys.stderr):
        rendered = renderer.render(scene, setting.define_dict, setting.accumulate)
        run.results.append(measure(setting, rendered, reference, size))
        draws.append(rendered.draw_seconds)
        run.steps[setting.label] = rendered.steps
        if rendered.step_cap is not None:
            run.step_caps[setting.label] = rendered.step_cap
        if keep_all or setting.label in ERROR_LABELS:
            run.pictures[setting.label] = rendered.image
            if rendered.accumulated is not None:
                run.pictures[setting.label + ACCUMULATED_SUFFIX] = rendered.accumulated
    for _ in range(1, timing_passes):
        for i in reversed(range(len(todo))):
            draws[i] = draws[i] + renderer.time_draws(scene, todo[i].define_dict)
            run.results[i] = with_times(run.results[i], draws[i])
    run.map_cost_ns = map_cost_ns(renderer, scene)
    run.seconds = time.perf_counter() - start
    return run


def machine_description(session: Session) -> str:
    return f"{platform.machine()}, {os.cpu_count()} cores, {session.info()['renderer']}"


def select_scenes(names: list[str] | None) -> list[Scene]:
    if not names:
        return list(SCENES)
    unknown = [n for n in names if n not in SCENE_BY_NAME]
    if unknown:
        raise UsageError(f"unknown bench scene {', '.join(unknown)}; choose from {', '.join(SCENE_BY_NAME)}")
    return [SCENE_BY_NAME[n] for n in names]


def run_bench(
    quick: bool = False,
    scenes: list[str] | None = None,
    repeats: int = DEFAULT_REPEATS,
    progress: bool = True,
) -> BenchRun:
    """Compute a whole run (no file is written: harness.bench.report writes it)."""
    start = time.perf_counter()
    chosen = select_scenes(scenes)
    passes = 1 if quick else 2
    runs, machine = [], ""
    for scene in chosen:
        # A fresh render worker per scene: the worker keeps every program it compiled (about a
        # megabyte each on llvmpipe), and a full run compiles over a thousand.
        with Session(timeout=600) as session:
            machine = machine or machine_description(session)
            load_start, digest = os.getloadavg()[0], shader_hash(scene, quick)
            run = run_scene(session, scene, quick, repeats, progress=progress, timing_passes=passes)
            run.conditions = conditions(session.info(), quick, repeats, passes, load_start, digest)
            runs.append(run)
    bench = BenchRun(quick, machine, repeats, runs)
    bench.seconds = time.perf_counter() - start
    return bench
