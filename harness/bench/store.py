"""Each scene's stored results: `<results folder>/scenes/<scene>.npz`, one file a scene, written
atomically, holding its results, the per-pixel data its plots need (the reference, step counts,
step caps, the pictures kept) and the conditions it ran under (date, commit, load average,
llvmpipe, mode, and a hash of the shader sources and defines it ran).

A run stores the scenes it ran and leaves the others' files alone; the report and docs/bench.md's
generated block are then written from every stored scene, so that `raymarch bench --scene X
--docs` refreshes X and keeps the rest. A stored scene whose hash differs from what the current
shader and sweep give is loaded with `stale` saying so, and the report flags it.
"""

from __future__ import annotations

import datetime
import hashlib
import io
import json
import os
import subprocess
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..defines import Defines
from ..errors import OutputError
from ..files import write_atomic
from ..graph.multipass import load_graph
from ..paths import LIBRARY_ROOT
from ..session import load_program
from .model import BenchResult, Reference, Scene, SceneRun
from .run import TEMPORAL_SHADER
from .scenes import SCENE_BY_NAME, SCENES
from .sweep import sweep

FOLDER = "scenes"
FORMAT = 1  # of the stored file; another is refused with a message, never misread


def scene_file(out_dir: Path, name: str) -> Path:
    return Path(out_dir) / FOLDER / f"{name}.npz"


def shader_hash(scene: Scene, quick: bool) -> str:
    """sha256 (16 hex digits) of what the scene's run draws: the preprocessed shader as the site
    would get it (includes and prologue inlined), chapter 09's for the clouds' temporal settings,
    and the defines of the reference and of every setting of its sweep in that mode."""
    h = hashlib.sha256()
    shaders = [scene.shader] + ([TEMPORAL_SHADER] if scene.volume else [])
    for shader in shaders:
        path = LIBRARY_ROOT / shader
        if path.is_dir():  # a multipass folder: the graph's digest of all that changes its pixels
            h.update(load_graph(path, Defines()).key.encode())
        else:
            h.update(load_program(path).fragment.encode())
    defines = [sorted(scene.reference_defines.items())] + [list(s.defines) for s in sweep(scene, quick)]
    h.update(json.dumps(defines).encode())
    return h.hexdigest()[:16]


def _commit() -> str:
    """The clone's commit, '+' when files under version control differ from it; '' outside a clone."""
    try:
        run = lambda *a: subprocess.run(["git", *a], cwd=LIBRARY_ROOT, capture_output=True, text=True,  # noqa: E731
                                        timeout=20, check=True).stdout.strip()  # fmt: skip
        commit = run("rev-parse", "--short=10", "HEAD")
        return commit + ("+" if run("status", "--porcelain", "--untracked-files=no") else "")
    except (OSError, subprocess.SubprocessError):
        return ""


def conditions(info: dict, quick: bool, repeats: int, passes: int, load_start: float, digest: str) -> dict:
    """What a scene's run ran under; called when it ends (its load average then, and at its start;
    `digest`, its shader_hash, taken before it ran: a failure to read the shader is told at once)."""
    return {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="minutes"),
        "commit": _commit(),
        "load": [round(load_start, 2), round(os.getloadavg()[0], 2)],
        "cores": os.cpu_count(),
        "renderer": str(info.get("renderer", "")),
        "gl_version": str(info.get("version", "")),
        "mode": "quick" if quick else "full",
        "repeats": repeats,
        "timing_passes": passes,
        "shader_hash": digest,
    }


def save_scene(run: SceneRun, out_dir: Path) -> Path:
    """Write one scene's results, plot data and conditions to its own file, atomically."""
    arrays: dict[str, np.ndarray] = {
        "reference_hit": run.reference.hit,
        "reference_t": run.reference.t,
        "reference_color": run.reference.color,
    }
    labels: dict[str, list[str]] = {}
    for kind, table in (("steps", run.steps), ("step_caps", run.step_caps), ("pictures", run.pictures)):
        labels[kind] = list(table)
        arrays.update({f"{kind}_{i}": a for i, a in enumerate(table.values())})
    meta = {
        "format": FORMAT,
        "scene": run.scene.name,
        "size": list(run.size),
        "reference_note": run.reference_note,
        "pixel_radius": run.reference.pixel_radius,
        "seconds": run.seconds,
        "map_cost_ns": run.map_cost_ns,
        "conditions": run.conditions,
        "labels": labels,
        "results": [asdict(r) for r in run.results],  # json keeps NaN and inf: read back exactly
    }
    arrays["meta"] = np.array(json.dumps(meta))

    def write(tmp: str) -> None:
        buffer = io.BytesIO()
        np.savez_compressed(buffer, allow_pickle=False, **arrays)
        Path(tmp).write_bytes(buffer.getvalue())

    return write_atomic(scene_file(out_dir, run.scene.name), write)


def load_scene(path: Path) -> SceneRun:
    """A stored scene, `stale` set when its hash is not what the current shader and sweep give."""
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        meta = json.loads(str(data.pop("meta")))
    except (OSError, ValueError, KeyError) as exc:
        why = f"not a stored bench scene ({exc}); delete it or run that scene again"
        raise OutputError(f"{path}: {why}") from exc
    if meta.get("format") != FORMAT:
        fmt = meta.get("format")
        raise OutputError(f"{path}: stored in format {fmt}, not {FORMAT}; run that scene again")
    scene = SCENE_BY_NAME.get(meta["scene"])
    if scene is None:
        raise OutputError(f"{path}: the bench has no scene {meta['scene']!r} any more; delete the file")
    ref = [data[f"reference_{k}"] for k in ("hit", "t", "color")]
    reference = Reference(ref[0], ref[1], ref[2], meta["pixel_radius"])
    run = SceneRun(scene, (meta["size"][0], meta["size"][1]), reference, meta["reference_note"])
    run.results = [BenchResult(**r) for r in meta["results"]]
    for kind in ("steps", "step_caps", "pictures"):
        table = getattr(run, kind)
        table.update({label: data[f"{kind}_{i}"] for i, label in enumerate(meta["labels"][kind])})
    run.seconds, run.map_cost_ns, run.conditions = meta["seconds"], meta["map_cost_ns"], meta["conditions"]
    ran = run.conditions.get("shader_hash", "")
    now = shader_hash(scene, run.conditions.get("mode") == "quick")
    if ran != now:
        run.stale = f"ran shader and settings {ran or 'unknown'}, now {now}"
    return run


def load_all(out_dir: Path) -> list[SceneRun]:
    """Every stored scene under `out_dir`, in the bench's order of scenes."""
    return [load_scene(scene_file(out_dir, s.name)) for s in SCENES if scene_file(out_dir, s.name).is_file()]


def conditions_table(runs: list[SceneRun]) -> str:
    """One row a stored scene: when, where and how it ran, and whether its shader is current."""
    head = (
        "| scene | mode | size | settings | minutes | date | commit | load (start, end) | llvmpipe "
        "| shader and settings |\n|---|---|---|---:|---:|---|---|---|---|---|"
    )
    rows = []
    for r in runs:
        c = r.conditions
        load = ", ".join(f"{x:.1f}" for x in c.get("load", []))
        gl = c.get("gl_version", "").split("Mesa ")[-1]
        llvmpipe = f"{c.get('renderer', '')}, Mesa {gl}" if gl else c.get("renderer", "")
        state = f"**stale**: {r.stale}" if r.stale else f"current ({c.get('shader_hash', '')})"
        rows.append(
            f"| {r.scene.name} | {c.get('mode', '')} | {r.size[0]}x{r.size[1]} | {len(r.results)} "
            f"| {r.seconds / 60:.1f} | {c.get('date', '')} | {c.get('commit', '')} | {load} | {llvmpipe} "
            f"| {state} |"
        )
    return "\n".join([head, *rows])
