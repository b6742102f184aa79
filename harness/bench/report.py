"""Writing a benchmark run: each scene stored on its own (harness/bench/store.py), then, from every
stored scene, results.json, results.csv, the plots, report.md, and (docs) the README's copies:
docs/img/bench-*.png and the generated block of docs/bench.md."""

from __future__ import annotations

import csv
import io
import json
import math
import platform
import shutil
from dataclasses import asdict
from pathlib import Path

from ..files import ensure_folder, write_text_atomic
from ..paths import docs_dir
from . import answers as answers
from . import cloud_answers, costs
from .metrics import flip_available
from .model import FIELDS, BenchResult, BenchRun, SceneRun
from .plots import plot_clouds, plot_errors, plot_heatmaps, plot_pareto
from .store import conditions_table, load_all, save_scene

PLOTS = [
    "bench-pareto-time.png",
    "bench-pareto-steps.png",
    "bench-depth-steps.png",
    "bench-heatmaps.png",
    "bench-errors.png",
    "bench-clouds.png",
    "bench-pareto-warp.png",
]
BLOCK_START = "<!-- bench-results:start (written by `make bench`; edit harness/bench/report.py) -->"
BLOCK_END = "<!-- bench-results:end -->"
CLOUD_PICTURE_STEPS = 16
DEPTH_PLOT_MISMATCH = 0.01


def _clean(value):
    """JSON has no NaN or inf: None for them."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_json(bench: BenchRun, path: Path) -> None:
    doc = {
        "machine": bench.machine,
        "mode": "quick" if bench.quick else "full",
        "repeats": bench.repeats,
        "timed_draws": bench.repeats - 1,
        "timing_passes": bench.timing_passes,
        "seconds": round(bench.seconds, 1),
        "flip": flip_available(),
        "scenes": [
            {
                "name": s.scene.name,
                "shader": s.scene.shader,
                "description": s.scene.description,
                "size": f"{s.size[0]}x{s.size[1]}",
                "reference": s.reference_note,
                "seconds": round(s.seconds, 1),
                "settings": len(s.results),
                "map_cost_ns": None if s.map_cost_ns is None else round(s.map_cost_ns, 2),
                "conditions": s.conditions,
                "stale": s.stale,
            }
            for s in bench.scenes
        ],  # fmt: skip
        "results": [{k: _clean(v) for k, v in asdict(r).items()} for r in bench.results],
    }
    write_text_atomic(path, json.dumps(doc, indent=1) + "\n")


def write_csv(results: list[BenchResult], path: Path) -> None:
    buffer = io.StringIO(newline="")
    writer = csv.DictWriter(buffer, fieldnames=FIELDS)
    writer.writeheader()
    for r in results:
        writer.writerow({k: "" if v is None else v for k, v in asdict(r).items()})
    write_text_atomic(path, buffer.getvalue())


def write_plots(bench: BenchRun, out_dir: Path) -> list[str]:
    written = []
    results = bench.results
    surfaces = [r for r in results if r.scene != "clouds"]
    if results:
        plot_pareto(results, "time_ms", out_dir / PLOTS[0], "time per frame (ms, median of the timed draws)")
        plot_pareto(results, "steps_mean", out_dir / PLOTS[1], "mean steps per pixel (primary ray)")
        # What a GPU waits for: a warp of 32 pixels (8 x 4) runs until its slowest pixel is done.
        plot_pareto(results, "steps_tile_max_mean", out_dir / PLOTS[6],
                    "mean over 8x4 tiles of the tile's most steps\n(what a GPU warp waits for)")  # fmt: skip
        written += [PLOTS[0], PLOTS[1], PLOTS[6]]
    if surfaces:
        # Depth errors count only the pixels where both hit: a setting that loses many surfaces
        # would look exact. So this plot keeps the settings that get hit or miss right nearly
        # everywhere.
        sound = [r for r in surfaces if r.mismatch is not None and r.mismatch <= DEPTH_PLOT_MISMATCH]
        plot_pareto(sound, "steps_mean", out_dir / PLOTS[2], "mean steps per pixel (primary ray)",
                    metric="depth_error_p95", title=f"settings with at most {100 * DEPTH_PLOT_MISMATCH:g}% "
                    "of pixels hit where the reference misses or missed where it hits")  # fmt: skip
        written.append(PLOTS[2])
        steps = {s.scene.name: s.steps for s in bench.scenes if not s.scene.volume}
        caps = {s.scene.name: s.step_caps for s in bench.scenes if not s.scene.volume}
        plot_heatmaps(steps, caps, surfaces, out_dir / PLOTS[3])
        plot_errors(bench.scenes, out_dir / PLOTS[4])
        written += PLOTS[3:5]
    clouds = next((s for s in bench.scenes if s.scene.volume), None)
    if clouds is not None and clouds.results:
        plot_clouds(
            clouds.results, clouds.pictures, clouds.reference.color, out_dir / PLOTS[5], CLOUD_PICTURE_STEPS
        )
        written.append(PLOTS[5])
    return written


def _f(x: float | None, fmt: str) -> str:
    return "" if x is None else format(x, fmt)


def _pct(x: float | None) -> str:
    return "" if x is None else f"{100 * x:.2f}"


def scene_table(run: SceneRun) -> str:
    if run.scene.volume:
        head = (
            "| setting | ms (min-max) | steps mean | PSNR | SSIM | FLIP | PSNR, 8 frames |\n"
            "|---|---|---:|---:|---:|---:|---:|"
        )
        rows = [
            f"| {r.label} | {r.time_ms:.1f} ({r.time_ms_min:.1f}-{r.time_ms_max:.1f}) | {r.steps_mean:.1f} | "
            f"{r.psnr:.2f} | {r.ssim:.4f} | {_f(r.flip, '.4f')} | {_f(r.psnr_accumulated, '.2f')} |"
            for r in run.results
        ]
        return "\n".join([head, *rows])
    head = (
        "| setting | ms (min-max) | steps mean / p95 / max | 8x4 tile max | evals | cap % | lost % | extra % "
        "| depth mean / p95 | depth > 10 % | PSNR | SSIM | FLIP |\n"
        "|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"
    )
    rows = [
        f"| {r.label} | {r.time_ms:.2f} ({r.time_ms_min:.2f}-{r.time_ms_max:.2f}) | {r.steps_mean:.1f} / "
        f"{r.steps_p95:.0f} / {r.steps_max:.0f} | {r.steps_tile_max_mean:.1f} | "
        f"{_f(r.evaluations_mean, '.1f')} | "
        f"{_pct(r.step_cap_share)} | {_pct(r.lost_hits)} | {_pct(r.extra_hits)} | "
        f"{_f(r.depth_error_mean, '.3f')} / {_f(r.depth_error_p95, '.3f')} | {_pct(r.depth_gross)} | "
        f"{r.psnr:.2f} | {r.ssim:.4f} | "
        f"{_f(r.flip, '.4f')} |"
        for r in run.results
    ]
    return "\n".join([head, *rows])


def key_section(bench: BenchRun, img_prefix: str, plots: list[str]) -> str:
    """The answers and key tables (the part docs/bench.md carries)."""
    results = bench.results
    sizes = ", ".join(f"{s.scene.name} {s.size[0]}x{s.size[1]}" for s in bench.scenes) or "none"
    if flip_available():
        flip = "FLIP: mean LDR FLIP from `flip-evaluator`."
    else:
        flip = "FLIP: not reported (`flip-evaluator` is not installed)."
    stale = [s.scene.name for s in bench.scenes if s.stale]
    warning = (
        [f"**Stale:** {', '.join(stale)} ran an older shader or sweep than the current one (the table "
         "says which); its numbers below are that older code's until `raymarch bench --scene NAME --docs` "
         "runs it again.", ""] if stale else []
    )  # fmt: skip
    parts = [
        f"{len(results)} settings on {bench.machine}, each scene from its own stored run (`raymarch bench "
        "--scene NAME --docs` refreshes one and keeps the others); sizes "
        f"{sizes}; time = median of the timed draws (at least repeats - 1 after a warm-up draw, more for "
        f"fast settings; a full run times every setting in 2 passes, a quick one in 1). {flip}",
        "",
        conditions_table(bench.scenes),
        "",
        *warning,
        f"### The cheapest setting at PSNR >= {answers.TARGET_PSNR:g} dB on the sphere scene",
        "",
        answers.cheapest_at_target(results),
        "",
        "### Over-relaxation + pixel-footprint termination against plain sphere tracing, at equal error",
        "",
        answers.equal_error_summary(results),
        "",
        answers.equal_error_table(results),
        "",
        "### What each method buys, and at what cost",
        "",
        "The Pareto fronts (the settings no other beats on both PSNR and cost; number of settings):",
        "",
        answers.pareto_summary(results),
        "",
        answers.method_table(results),
        "",
        "### Where each method fails, and how badly",
        "",
        answers.failure_table(results),
        "",
        "### What a bounding sphere buys (the displaced sphere)",
        "",
        answers.bounding_table(results),
        "",
        "### Scenes that cost what real ones do: the cheapest setting at equal error",
        "",
        costs.costly_answers(results),
        "",
        "### The map cost at which each marcher starts to win",
        "",
        costs.map_cost_table(results, bench.scenes),
        "",
        "### Which count orders llvmpipe's times (Spearman's rank correlation over each scene's settings)",
        "",
        costs.cost_axis_table(results),
        "",
        "### Clouds: RMSE 0.01 in one frame",
        "",
        cloud_answers.cloud_rmse_answer(results),
        "",
        "### Clouds: the fewest steps within a stated error of the 1024-step render",
        "",
        cloud_answers.cloud_summary(results),
        "",
        cloud_answers.cloud_table(results),
        "",
    ]
    for name in plots:
        parts += [f"![{name}]({img_prefix}{name})", ""]
    return "\n".join(parts)


def build_report(bench: BenchRun, plots: list[str]) -> str:
    parts = [
        "# `raymarch bench`: what accuracy costs in time",
        "",
        key_section(bench, "", plots),
        "## References",
        "",
    ]
    parts += [f"- **{s.scene.name}** ({s.scene.description}): {s.reference_note}" for s in bench.scenes]
    parts.append("")
    for s in bench.scenes:
        parts += [f"## {s.scene.name}: every setting ({s.size[0]}x{s.size[1]}, {s.seconds:.0f} s)", "",
                  scene_table(s), ""]  # fmt: skip
    return "\n".join(parts)


def update_docs_page(section: str, page: Path | None = None) -> None:
    """Replace the generated block of docs/bench.md (between the markers) with `section`."""
    page = page or docs_dir() / "bench.md"
    text = page.read_text() if page.exists() else f"# Benchmark\n\n{BLOCK_START}\n{BLOCK_END}\n"
    if BLOCK_START not in text or BLOCK_END not in text:
        text = text.rstrip("\n") + f"\n\n{BLOCK_START}\n{BLOCK_END}\n"
    head, rest = text.split(BLOCK_START, 1)
    _, tail = rest.split(BLOCK_END, 1)
    write_text_atomic(page, f"{head}{BLOCK_START}\n\n{section}\n{BLOCK_END}{tail}")


def stored_bench(out_dir: Path, machine: str) -> BenchRun:
    """Every scene stored under `out_dir` as one run (harness/bench/store.py)."""
    scenes = load_all(out_dir)
    if not machine and scenes:  # nothing ran: the machine the stored scenes name
        c = scenes[0].conditions
        machine = f"{platform.machine()}, {c.get('cores')} cores, {c.get('renderer')}"
    quick = bool(scenes) and all(s.conditions.get("mode") == "quick" for s in scenes)
    repeats = max((s.conditions.get("repeats", 0) for s in scenes), default=0)
    return BenchRun(quick, machine, repeats, scenes, seconds=sum(s.seconds for s in scenes))


def write_outputs(bench: BenchRun, out_dir: Path, docs: bool = False, docs_root: Path | None = None) -> None:
    """Store the scenes `bench` ran, then write the results, plots, report and (docs) the docs'
    copies from every stored scene: the ones this run left alone are kept."""
    ensure_folder(out_dir)
    for run in bench.scenes:
        save_scene(run, out_dir)
    bench = stored_bench(out_dir, bench.machine)
    write_json(bench, out_dir / "results.json")
    write_csv(bench.results, out_dir / "results.csv")
    plots = write_plots(bench, out_dir)
    write_text_atomic(out_dir / "report.md", build_report(bench, plots))
    if docs:
        root = docs_root or docs_dir()
        img = ensure_folder(root / "img")
        for name in plots:
            shutil.copyfile(out_dir / name, img / name)
        update_docs_page(key_section(bench, "img/", plots), root / "bench.md")
