"""One ray's march as the shader ran it: `inspect_ray` renders the instrumented strip
(harness.inspect.strip) and reads back every evaluation of `map` the pixel's first march made.

The numbers are the shader's own float32 values (t, d, the hit threshold), written to a float
target, never re-simulated here; this module only names them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..defines import Defines
from ..errors import ShaderError, UsageError
from ..graph.multipass import load_graph
from ..graph.passes import Pass, PassGraph
from ..render import FrameSettings
from ..session import Session
from .strip import DEFAULT_SLOTS, DEFINE, HEADER_SLOTS, inspect_defines, inspect_program, recorded_kind
from .volume import VolumeInspection

# common/march.glsl's MARCHER_* values (5: common/segment.glsl's segment tracing), and its
# MARCH_HIT / MARCH_DISTANCE_CAP / MARCH_STEP_CAP.
MARCHERS = {0: "fixed", 1: "fixed_bisect", 2: "sphere", 3: "overrelaxed", 4: "planar", 5: "segment"}
ENDS = {0: "hit", 1: "distance_cap", 2: "step_cap"}
# Kinds of evaluation (marchInspectSample's `kind`).
MARCH_SAMPLE, REJECTED_SAMPLE, BISECTION_SAMPLE = 1, 2, 3
MAX_EVALUATIONS = 1 << 16  # pages read at most: a march longer than this is cut (and says so)


@dataclass(frozen=True)
class Sample:
    """One evaluation of map along the ray: at t, the value d and the hit threshold there.

    test: for a march sample "continue" (d >= threshold: the march steps on), "hit" (d below the
    threshold: the march ends here), or "rejected" (the over-relaxed or planar step's overlap
    test failed: the march goes back); for a bisection sample "inside" (d below the threshold:
    the bracket's far end moves here) or "outside" (its near end does)."""

    t: float
    d: float
    threshold: float
    test: str


@dataclass
class RayInspection:
    """The march of one pixel's primary ray (the pixel's first march)."""

    shader: str
    pixel: tuple[int, int]  # fragCoord's pixel: x from the left, y from the BOTTOM (as on the site)
    size: tuple[int, int]
    time: float
    marcher: str  # fixed, fixed_bisect, sphere, overrelaxed, planar, segment
    end: str  # hit, distance_cap, step_cap
    t: float  # where the march ended (the hit, or past the cap)
    evaluations: int  # of the result the scene used (MARCH_STATS's count for this march)
    step_count: int  # march samples of that result
    steps: list[Sample]  # the march samples, in order
    bisection: list[Sample] = field(default_factory=list)  # MARCHER_FIXED_BISECT's refinement
    marches: int = 1  # marches the library ran in this pixel (the first is the one shown)
    max_steps: int = 0
    max_distance: float = 0.0
    step_scale: float = 1.0
    omega: float = 1.0
    step_size: float = 0.0
    refine_steps: int = 0
    truncated: bool = False  # more than MAX_EVALUATIONS evaluations: the rest is not shown

    @property
    def png_row(self) -> int:
        """The pixel's row in a saved PNG (row 0 at the top)."""
        return self.size[1] - 1 - self.pixel[1]

    def bracket(self) -> tuple[float, float] | None:
        """The last bisection interval [lo, hi] (hi is the reported t), or None without one."""
        if not self.bisection:
            return None
        hi = self.steps[-1].t
        lo = float(np.float32(hi) - np.float32(self.step_size))  # the shader's float32 `r.t - s.stepSize`
        for s in self.bisection:
            if s.test == "inside":
                hi = s.t
            else:
                lo = s.t
        return (lo, hi)

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "shader": self.shader,
            "pixel": list(self.pixel),
            "png_row": self.png_row,
            "size": list(self.size),
            "time": self.time,
            "marcher": self.marcher,
            "steps": [_sample_json(s) for s in self.steps],
            "end": self.end,
            "t": self.t,
            "evaluations": self.evaluations,
            "step_count": self.step_count,
            "marches": self.marches,
            "settings": {
                "max_steps": self.max_steps,
                "max_distance": self.max_distance,
                "step_scale": self.step_scale,
                "omega": self.omega,
                "step_size": self.step_size,
                "refine_steps": self.refine_steps,
            },
        }
        if self.bisection:
            out["bisection"] = [_sample_json(s) for s in self.bisection]
            out["bracket"] = list(self.bracket() or ())
        if self.truncated:
            out["truncated"] = True
        return out


def _sample_json(s: Sample) -> dict[str, object]:
    return {"t": s.t, "d": s.d, "threshold": s.threshold, "test": s.test}


def _test(kind: int, d: float, threshold: float) -> str:
    if kind == REJECTED_SAMPLE:
        return "rejected"
    below = d < threshold
    if kind == BISECTION_SAMPLE:
        return "inside" if below else "outside"
    return "hit" if below else "continue"


def _slots(image: np.ndarray) -> np.ndarray:
    """The strip's slots in order: rows from the bottom (the image has row 0 at the top)."""
    return image[::-1].reshape(-1, 4).astype(np.float64)


def inspect_ray(
    session: Session,
    shader: str | Path,
    pixel: tuple[int, int],
    settings: FrameSettings,
    defines: Mapping[str, object] | None = None,
    include_dirs: list[str | Path] | None = None,
    page: int = DEFAULT_SLOTS,
) -> RayInspection | VolumeInspection:
    """Render the strip for `pixel` (fragCoord, row 0 at the bottom) of `shader` at `settings`
    (its size is the canvas the pixel belongs to) and read the march back. A shader whose view
    march is common/volume.glsl's (chapter 07's clouds) gives a VolumeInspection
    (harness.inspect.volume_strip)."""
    width, height = settings.width, settings.height
    x, y = pixel
    if not (0 <= x < width and 0 <= y < height):
        raise UsageError(
            f"--pixel {x} {y}: outside the {width}x{height} canvas (0..{width - 1}, 0..{height - 1})"
        )
    slots = min(page, width * height)
    if slots <= HEADER_SLOTS:
        raise UsageError(f"--size {width} {height}: too small to hold the inspector's strip (needs 4 pixels)")
    user = Defines.from_mapping(defines)
    if volume_marching(load_graph(shader, user | {DEFINE: "1"}, include_dirs)):
        from .volume_strip import inspect_volume

        return inspect_volume(session, shader, pixel, settings, user, include_dirs, slots)
    header: np.ndarray | None = None
    samples: list[np.ndarray] = []
    first, truncated = 0, False
    while True:
        defines = user | inspect_defines(pixel, first, slots)
        data = _slots(_render_strip(session, shader, settings, defines, include_dirs))
        if header is None:
            header = data[:HEADER_SLOTS]
        page_samples = data[HEADER_SLOTS:slots]
        samples.append(page_samples)
        first += slots - HEADER_SLOTS
        if page_samples[-1, 3] == 0.0:
            break
        if first >= MAX_EVALUATIONS:
            truncated = True
            break
    return _decode(str(shader), pixel, settings, header, np.concatenate(samples), truncated)


def volume_marching(graph: PassGraph) -> bool:
    """Whether a pass of `graph` (loaded with RAY_INSPECT) holds a recording volume march and
    none a recording surface march."""
    kinds = {recorded_kind(p.program.source.text) for p in graph.passes}
    return "volume" in kinds and "surface" not in kinds


def _render_strip(
    session: Session, shader, settings: FrameSettings, defines: Defines, include_dirs
) -> np.ndarray:
    """The strip: the shader's pass graph with the inspector's main() in its Image pass. A
    multipass shader runs its buffers as it always does (frames 0..settings.frame, each buffer at
    the canvas's size), and its Image pass, which reads them at the inspected pixel, is the one
    inspected."""
    graph = load_graph(shader, defines, include_dirs)
    image = graph.image
    strip = Pass(image.name, inspect_program(image.program.source), image.channels, image.output)
    inspected = PassGraph(graph.name, [*graph.passes[:-1], strip], graph.keys, graph.fixed_step)
    return session.render(inspected, settings).image


def _decode(shader, pixel, settings, header, samples, truncated) -> RayInspection:
    end_row, march_row, step_row = header
    ending = int(end_row[2])
    marches = int(march_row[3])
    if ending < 0:
        raise ShaderError(
            f"{shader}: pixel {pixel[0]} {pixel[1]} ran no march of the library (a 2D view, or a "
            "path that does not march there); pick a pixel or a -D VIEW that marches"
        )
    steps: list[Sample] = []
    bisection: list[Sample] = []
    for t, d, threshold, kind in samples:
        if kind == 0.0:
            break
        s = Sample(float(t), float(d), float(threshold), _test(int(kind), float(d), float(threshold)))
        (bisection if int(kind) == BISECTION_SAMPLE else steps).append(s)
    return RayInspection(
        shader=shader,
        pixel=(int(pixel[0]), int(pixel[1])),
        size=(settings.width, settings.height),
        time=settings.time,
        marcher=MARCHERS.get(int(march_row[0]), "none"),
        end=ENDS[ending],
        t=float(end_row[0]),
        evaluations=int(end_row[1]),
        step_count=int(end_row[3]),
        steps=steps,
        bisection=bisection,
        marches=marches,
        max_steps=int(march_row[1]),
        max_distance=float(march_row[2]),
        step_scale=float(step_row[0]),
        omega=float(step_row[1]),
        step_size=float(step_row[2]),
        refine_steps=int(step_row[3]),
        truncated=truncated,
    )
