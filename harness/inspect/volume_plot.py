"""`raymarch inspect -o plot.png` for a volume march (matplotlib, Agg): as Figure 2 draws a march
along its ray, here along t: above, the extinction sigma_t each step sampled (a bar as wide as
its step) and the transmittance after each step (the line, right axis) with the march's cutoff;
below, the ray itself: the slab, the part the view steps covered, every sample as a tick (view
steps, coarse samples, spans proved empty) and where and why the march ended.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)

from ..files import write_atomic  # noqa: E402
from .volume import VolumeInspection  # noqa: E402

COLOURS = {"step": "#1f77b4", "coarse": "#ee8520", "empty": "#9a9a9a"}
END_TEXT = {
    "miss": "miss (never enters the layer)",
    "empty": "empty (the coarse pass found no density)",
    "opaque": "opaque (transmittance below the cutoff)",
    "exit": "exit (left the layer)",
    "distance_cap": "distance cap",
    "coarse_cut": "coarse cut (opaque further on)",
    "step_cap": "step cap",
    "segment_end": "segment end (the march goes on next frame)",
}
ROWS = {"step": 2.0, "coarse": 1.0, "empty": 0.0}


def _title(r: VolumeInspection) -> str:
    where = f"pixel ({r.pixel[0]}, {r.pixel[1]}) of {r.size[0]}x{r.size[1]}"
    passed = "" if r.pass_name == "Image" else f" ({r.pass_name}, frame {r.frame})"
    views = sum(1 for s in r.steps if s.kind == "step")
    return (
        f"{Path(r.shader).name}{passed}, {where}: {views} view steps, {r.coarse_samples} coarse, "
        f"{r.light_taps} light taps\n{END_TEXT.get(r.end, r.end)} at t = {r.t:.4g} km, "
        f"transmittance {r.transmittance:.3g}"
    )


def _extent(r: VolumeInspection) -> tuple[float, float]:
    ts = [s.t for s in r.steps] + [s.t + s.dt for s in r.steps if s.kind != "empty"]
    lo = min([r.slab[0], *ts]) if r.end != "miss" else 0.0
    hi = max([r.slab[1] if r.end != "miss" else r.max_distance, r.t, *ts])
    pad = 0.02 * max(hi - lo, 1e-3)
    return lo - pad, hi + pad


def _density_panel(ax, r: VolumeInspection) -> None:
    views = [s for s in r.steps if s.kind == "step"]
    coarse = [s for s in r.steps if s.kind == "coarse"]
    for group, alpha in ((coarse, 0.35), (views, 0.85)):
        if group:
            ax.bar(
                [s.t for s in group],
                [s.sigma_t for s in group],
                width=[s.dt for s in group],
                align="center",
                color=COLOURS[group[0].kind],
                alpha=alpha,
                label=f"sigma_t, {group[0].kind} samples",
            )
    ax.set_ylabel("sigma_t (1/km)")
    right = ax.twinx()
    if views:
        right.step(
            [views[0].t - 0.5 * views[0].dt] + [s.t for s in views],
            [1.0 if views[0].index == 0 else views[0].transmittance] + [s.transmittance for s in views],
            where="post",
            color="#26993f",
            lw=1.3,
            label="transmittance after the step",
        )
    right.axhline(r.cutoff, color="#d62728", ls=":", lw=0.9, label=f"cutoff {r.cutoff:g}")
    right.set_ylim(0.0, 1.05)
    right.set_ylabel("transmittance")
    handles = ax.get_legend_handles_labels()[0] + right.get_legend_handles_labels()[0]
    labels = ax.get_legend_handles_labels()[1] + right.get_legend_handles_labels()[1]
    if handles:
        ax.legend(handles, labels, fontsize=7, loc="upper right")
    if not (views or coarse):
        ax.text(0.5, 0.5, END_TEXT.get(r.end, r.end), ha="center", va="center", transform=ax.transAxes)


def _ray_panel(ax, r: VolumeInspection) -> None:
    if r.end != "miss":
        ax.axvspan(*r.slab, color="0.93", label="the layer's slab")
        ax.axvspan(*r.part, ymin=0.85, ymax=1.0, color="#bcd4ea", label="the part the view steps cover")
    for kind, y in ROWS.items():
        group = [s for s in r.steps if s.kind == kind]
        if group:
            ax.vlines([s.t for s in group], y - 0.35, y + 0.35, color=COLOURS[kind], lw=0.8)
    ax.axvline(r.t, color="#d62728", ls="--", lw=1.0)
    ax.annotate(END_TEXT.get(r.end, r.end), (r.t, 2.7), xytext=(4, 0), textcoords="offset points", fontsize=8)
    ax.set_yticks(list(ROWS.values()), [f"{k} ({sum(s.kind == k for s in r.steps)})" for k in ROWS])
    ax.set_ylim(-0.7, 3.2)
    ax.set_xlabel("t along the ray (km); ticks: the samples in their loops' order")


def plot_volume_inspection(r: VolumeInspection, path: str | Path) -> Path:
    """Write the plot (PNG, or any type matplotlib writes by the name) atomically."""
    fig, (top, bottom) = plt.subplots(
        2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [1.6, 1]}
    )
    try:
        fig.suptitle(_title(r), fontsize=9)
        _density_panel(top, r)
        _ray_panel(bottom, r)
        bottom.set_xlim(*_extent(r))
        fig.tight_layout()
        return write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110))
    finally:
        plt.close(fig)
