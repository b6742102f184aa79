"""The benchmark's plots (matplotlib, Agg): error against cost with each scene's Pareto front, the
step-count heatmaps (the MARCH_STATS red channel), and the clouds' pictures and error curves."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from ..files import write_atomic  # noqa: E402
from .cloud_sweep import CLOUD_DEFAULT_LIGHT_STEPS, cloud_family
from .metrics import define, pareto_front  # noqa: E402
from .model import BenchResult
from .scenes import BISECT, BOUNDING, FIXED, FOOTPRINT, RAW_FIELD, RELAXED, RELAXED_FOOTPRINT, SEGMENT, SPHERE

STYLE: dict[str, tuple[str, str]] = {
    FIXED: ("#7f7f7f", "s"),
    BISECT: ("#8c564b", "D"),
    SPHERE: ("#1f77b4", "o"),
    FOOTPRINT: ("#2ca02c", "^"),
    f"{RELAXED} w=1.2": ("#ff7f0e", "v"),
    f"{RELAXED} w=1.6": ("#d62728", "v"),
    f"{RELAXED_FOOTPRINT} w=1.2": ("#9467bd", "<"),
    f"{RELAXED_FOOTPRINT} w=1.6": ("#e377c2", ">"),
    BOUNDING: ("#17becf", "P"),
    RAW_FIELD: ("#000000", "x"),
    SEGMENT: ("#ff00ff", "*"),
    cloud_family(False, False): ("#7f7f7f", "s"),
    cloud_family(False, True): ("#bcbd22", "D"),
    cloud_family(True, False): ("#1f77b4", "o"),
    cloud_family(True, True): ("#d62728", "^"),
}

# The settings whose step counts the heatmaps show (every surface scene has them).
HEATMAP_LABELS = [
    "sphere cap 64 eps 1e-3",
    "sphere cap 1024 eps 1e-3",
    "relaxed 1.6 cap 1024 eps 1e-3",
    "footprint 1 cap 1024",
    "relaxed 1.6 + footprint cap 1024",
]
# The settings whose pictures' errors bench-errors.png shows: one of each kind of failure.
ERROR_LABELS = [
    "fixed step 0.05",
    "sphere cap 64 eps 1e-3",
    "footprint 1 cap 1024",
    "relaxed 1.6 + footprint cap 1024",
]


def _scenes(results: list[BenchResult]) -> list[str]:
    return list(dict.fromkeys(r.scene for r in results))


PSNR_PLOT_TOP = 60.0  # higher PSNRs (up to the 100 dB "identical") are drawn on this line
DEPTH_PLOT_FLOOR = 1e-3  # smaller depth errors (in pixel footprints) are drawn on this line


def _y(r: BenchResult, metric: str) -> float:
    if metric == "psnr":
        return min(r.psnr, PSNR_PLOT_TOP)
    return max(getattr(r, metric), DEPTH_PLOT_FLOOR)


def _panel(ax, rs: list[BenchResult], cost: str, metric: str, xlabel: str) -> None:
    for family in dict.fromkeys(r.family for r in rs):
        pts = [r for r in rs if r.family == family]
        color, marker = STYLE.get(family, ("#444444", "o"))
        xs, ys = [getattr(r, cost) for r in pts], [_y(r, metric) for r in pts]
        ax.scatter(xs, ys, c=color, marker=marker, s=26, label=family, alpha=0.85, zorder=3, clip_on=False)
    sign = 1.0 if metric == "psnr" else -1.0  # PSNR: higher is better; depth error: lower
    front = pareto_front([getattr(r, cost) for r in rs], [sign * getattr(r, metric) for r in rs])
    ax.step([getattr(rs[i], cost) for i in front], [_y(rs[i], metric) for i in front],
            where="post", color="black", lw=1.0, zorder=2, label="Pareto front")  # fmt: skip
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())  # short log ranges label every minor tick otherwise
    ax.set_xlabel(xlabel)
    ax.grid(True, which="both", alpha=0.25)
    if metric != "psnr":
        ax.set_yscale("log")
        ax.set_ylabel(METRIC_LABELS[metric])
    elif max(r.psnr for r in rs) > PSNR_PLOT_TOP:
        ax.set_ylim(top=PSNR_PLOT_TOP + 1.0)
        ax.set_ylabel(f"PSNR (dB; > {PSNR_PLOT_TOP:g} drawn at {PSNR_PLOT_TOP:g})")
    else:
        ax.set_ylabel(METRIC_LABELS[metric])


METRIC_LABELS = {
    "psnr": "PSNR against the reference (dB)",
    "depth_error_p95": "depth error p95 (pixel footprints)",  # < DEPTH_PLOT_FLOOR drawn at it
}


def plot_pareto(
    results: list[BenchResult], cost: str, path: Path, xlabel: str, metric: str = "psnr", title: str = ""
) -> Path:
    """`metric` (PSNR, or a depth error) against `cost` (BenchResult fields), one panel per scene
    that has the metric, the Pareto front in black (the settings no other beats on both); one
    legend for the surface scenes below the panels."""
    rs_all = [r for r in results if getattr(r, metric) is not None and getattr(r, cost) > 0]
    scenes = _scenes(rs_all)
    cols = 3
    rows = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.9 * rows + 1.0), squeeze=False)
    handles: dict[str, object] = {}
    for ax, scene in zip(axes.flat, scenes, strict=False):
        rs = [r for r in rs_all if r.scene == scene]
        _panel(ax, rs, cost, metric, xlabel)
        if scene == "spheres" and metric == "psnr":
            ax.axhline(40.0, color="#555555", ls=":", lw=1.0)
        ax.set_title(f"{scene} ({rs[0].size})")
        if scene == "clouds":
            ax.legend(fontsize=6.5, loc="lower right")
        else:
            handles.update(zip(*reversed(ax.get_legend_handles_labels()), strict=True))
    for ax in list(axes.flat)[len(scenes) :]:
        ax.axis("off")
    fig.legend(
        handles=list(handles.values()), labels=list(handles.keys()), loc="lower center", ncol=6, fontsize=8
    )
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, min(0.25, 0.21 / rows), 1, 1))  # room for the legend below
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return path


def plot_heatmaps(
    steps: dict[str, dict[str, np.ndarray]],
    caps: dict[str, dict[str, np.ndarray]],
    results: list[BenchResult],
    path: Path,
) -> Path:
    """Steps per pixel (log colour scale) of HEATMAP_LABELS, one row per surface scene; rays that
    ended on the step cap in red."""
    scenes = [s for s in steps if any(label in steps[s] for label in HEATMAP_LABELS)]
    by_key = {(r.scene, r.label): r for r in results}
    fig, axes = plt.subplots(len(scenes), len(HEATMAP_LABELS), figsize=(3.3 * len(HEATMAP_LABELS),
                             2.15 * len(scenes) + 0.6), squeeze=False)  # fmt: skip
    norm = LogNorm(vmin=1, vmax=1024)
    image = None
    for row, scene in zip(axes, scenes, strict=True):
        for ax, label in zip(row, HEATMAP_LABELS, strict=True):
            ax.set_xticks([])
            ax.set_yticks([])
            if label not in steps[scene]:
                ax.axis("off")
                continue
            r = by_key[(scene, label)]
            image = ax.imshow(np.maximum(steps[scene][label], 1), cmap="viridis", norm=norm,
                              interpolation="nearest")  # fmt: skip
            capped = caps.get(scene, {}).get(label)
            if capped is not None and capped.any():
                overlay = np.zeros((*capped.shape, 4))
                overlay[capped] = (1.0, 0.0, 0.0, 1.0)
                ax.imshow(overlay, interpolation="nearest")
            ax.set_title(f"{label}\nmean {r.steps_mean:.1f}, max {r.steps_max:.0f}", fontsize=7)
        row[0].set_ylabel(scene)
    fig.tight_layout(rect=(0, 0, 0.93, 1))
    if image is not None:
        cax = fig.add_axes((0.94, 0.1, 0.015, 0.8))
        fig.colorbar(image, cax=cax, label="steps of the primary ray")
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return path


def plot_errors(runs: list, path: Path) -> Path:
    """Per surface scene: the reference picture, then |picture - reference| (largest channel) of
    ERROR_LABELS, with each setting's PSNR. `runs` are bench.SceneRun objects."""
    runs = [r for r in runs if not r.scene.volume]
    cols = 1 + len(ERROR_LABELS)
    fig, axes = plt.subplots(len(runs), cols, figsize=(2.9 * cols, 1.85 * len(runs) + 0.7), squeeze=False)
    image = None
    for row, run in zip(axes, runs, strict=True):
        by_label = {r.label: r for r in run.results}
        row[0].imshow(np.clip(run.reference.color, 0, 1), interpolation="nearest")
        row[0].set_title("reference", fontsize=7)
        for ax, label in zip(row[1:], ERROR_LABELS, strict=True):
            if label not in run.pictures:  # not in this scene's sweep (the costly scenes' is short)
                ax.axis("off")
                continue
            err = np.abs(np.clip(run.pictures[label][..., :3], 0, 1) - np.clip(run.reference.color, 0, 1))
            image = ax.imshow(err.max(axis=-1), cmap="magma", vmin=0.0, vmax=0.5, interpolation="nearest")
            ax.set_title(f"{label}: {by_label[label].psnr:.1f} dB", fontsize=7)
        for ax in row:
            ax.set_xticks([])
            ax.set_yticks([])
        row[0].set_ylabel(run.scene.name)
    fig.tight_layout(rect=(0, 0, 0.93, 1))
    if image is not None:
        fig.colorbar(image, cax=fig.add_axes((0.94, 0.1, 0.015, 0.8)), label="|error|, largest channel")
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return path


def plot_clouds(
    results: list[BenchResult], pictures: dict[str, np.ndarray], reference: np.ndarray, path: Path, steps: int
) -> Path:
    """Top: the reference and `steps`-step renders of each integration (default light steps);
    bottom: PSNR against CLOUD_STEPS for every integration and light-step count."""
    light = CLOUD_DEFAULT_LIGHT_STEPS  # the pictures, and the 8-frame averages, are at the default
    shown = [("reference (1024 steps)", reference)]
    panels = [
        ("naive, midpoint", "naive mid"),
        ("energy-conserving, midpoint", "ec mid"),
        ("energy-conserving, jitter", "ec jitter"),
        ("energy-conserving, jitter,\n8 frames averaged", "ec jitter (8 frames)"),
    ]
    for tag, label in panels:
        key = f"steps {steps} light {light} {label}"
        if key in pictures:
            shown.append((f"{steps} steps, {tag}", pictures[key]))
    fig = plt.figure(figsize=(3.2 * len(shown), 6.2))
    grid = fig.add_gridspec(2, len(shown), height_ratios=[1, 1.5])
    for i, (title, img) in enumerate(shown):
        ax = fig.add_subplot(grid[0, i])
        ax.imshow(np.clip(img[..., :3], 0, 1), interpolation="nearest")
        ax.set_title(title, fontsize=8)
        ax.axis("off")
    ax = fig.add_subplot(grid[1, :])
    for family in dict.fromkeys(r.family for r in results):
        color, marker = STYLE.get(family, ("#444444", "o"))
        for ls, n_light in zip(
            ["-", "--", ":"], sorted({_light(r) for r in results}, reverse=True), strict=False
        ):
            pts = sorted((r for r in results if r.family == family and _light(r) == n_light), key=_steps)
            ax.plot([_steps(r) for r in pts], [r.psnr for r in pts], ls=ls, marker=marker, color=color,
                    label=f"{family.removeprefix('clouds, ')}, {n_light} light steps")  # fmt: skip
            acc = [r for r in pts if r.psnr_accumulated is not None]
            if acc and n_light == light:
                name = f"{family.removeprefix('clouds, ')}, 8 frames averaged"
                xs, ys = [_steps(r) for r in acc], [r.psnr_accumulated or 0.0 for r in acc]
                ax.plot(xs, ys, ls="-.", color=color, marker="*", label=name)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("CLOUD_STEPS (view-ray steps through the slab)")
    ax.set_ylabel("PSNR against the 1024-step render (dB)")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return path


def _light(r: BenchResult) -> int:
    return int(define(r, "LIGHT_STEPS") or 0)


def _steps(r: BenchResult) -> int:
    return int(define(r, "CLOUD_STEPS") or 0)
