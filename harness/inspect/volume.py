"""One pixel's volume march as the shader ran it: chapter 07's clouds (and the passes that march
them, shaders/09_temporal_clouds's Buffer A), recorded by common/volume.glsl under RAY_INSPECT.

A volume march does not stop at a surface: it steps through the cloud layer's slab, samples the
extinction sigma_t at each step and multiplies the transmittance by exp(-sigma_t dt). The strip
(the footer below) runs the pixel's mainImage in every fragment, as harness.inspect.strip does for
a surface march, and each fragment keeps one half of one record: record k's t, step length,
sigma_t and transmittance after it (half 2k), its kind, step index, optical depth after it and
the light taps so far (half 2k + 1). Slots 0-4 hold the end, the slab and the part marched, the
totals, the settings and the colour mainImage wrote. Nothing is re-simulated here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .strip import strip_footer

# Slots 0-4: the end, the slab and the part marched, the totals, the settings, the colour.
HEADER = ("volumeInspectEnd", "volumeInspectSpan", "volumeInspectTotals", "volumeInspectSettings", "color")
HEADER_SLOTS = len(HEADER)
# common/volume.glsl's VOLUME_END_* and the kinds of record.
ENDS = {
    0: "miss",
    1: "empty",
    2: "opaque",
    3: "exit",
    4: "distance_cap",
    5: "coarse_cut",
    6: "step_cap",
    7: "segment_end",
}
KINDS = {1: "step", 2: "coarse", 3: "empty"}

FOOTER = strip_footer("volumeInspectIndex", HEADER, "volumeInspectSample")


@dataclass(frozen=True)
class VolumeStep:
    """One record of the march: `kind` "step" (a view step that sampled sigma_t), "coarse" (a
    density-only sample of the two-level march's coarse pass: its transmittance is the coarse
    estimate) or "empty" (a span or jump the cloud SDF proved empty: nothing sampled)."""

    kind: str
    index: int  # the step's number in its loop
    t: float  # km along the ray
    dt: float  # the step's length (km)
    sigma_t: float  # extinction sampled (1/km), 0 for "empty"
    transmittance: float  # after the step
    optical_depth: float  # after the step ("step" only)
    light_taps: int  # light-march density evaluations this step took ("step" only)

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "kind": self.kind,
            "i": self.index,
            "t": self.t,
            "dt": self.dt,
            "sigma_t": self.sigma_t,
            "transmittance": self.transmittance,
        }
        if self.kind == "step":
            out["optical_depth"] = self.optical_depth
            out["light_taps"] = self.light_taps
        return out


@dataclass
class VolumeInspection:
    """The pixel's first view march through the cloud layer."""

    shader: str
    pixel: tuple[int, int]  # fragCoord's pixel, row 0 at the bottom
    size: tuple[int, int]
    time: float
    frame: int
    pass_name: str  # the pass that marched (Image for a single file; Buffer A for shaders/09)
    end: str  # one of ENDS
    t: float  # where it ended: the opaque step's t, or the end of the part marched
    step_count: int  # the march's own count (CLOUD_OUTPUT 6's r, 2's b times CLOUD_STEPS)
    steps: list[VolumeStep]
    slab: tuple[float, float]  # the ray's interval in the layer's slab, clipped to the distance cap
    part: tuple[float, float]  # the part the view steps went over (the two-level march's cut)
    transmittance: float  # the march's result (0 once opaque: the rest is taken as opaque)
    optical_depth: float
    light_taps: int
    coarse_samples: int
    colour: tuple[float, float, float, float]  # what mainImage wrote for this pixel
    max_steps: int = 0  # the steps the part was laid out in
    cutoff: float = 0.0  # MIN_TRANSMITTANCE: below it the march ends, opaque
    max_distance: float = 0.0
    marches: int = 1
    truncated: bool = False
    kind: str = field(default="volume", init=False)

    @property
    def png_row(self) -> int:
        return self.size[1] - 1 - self.pixel[1]

    @property
    def evaluations(self) -> int:
        """Density evaluations: the view steps' and the coarse samples', and the light taps."""
        return sum(1 for s in self.steps if s.kind in ("step", "coarse")) + self.light_taps

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "kind": "volume",
            "shader": self.shader,
            "pass": self.pass_name,
            "pixel": list(self.pixel),
            "png_row": self.png_row,
            "size": list(self.size),
            "time": self.time,
            "frame": self.frame,
            "steps": [s.to_json() for s in self.steps],
            "end": self.end,
            "t": self.t,
            "evaluations": self.evaluations,
            "step_count": self.step_count,
            "light_taps": self.light_taps,
            "coarse_samples": self.coarse_samples,
            "transmittance": self.transmittance,
            "optical_depth": self.optical_depth,
            "colour": list(self.colour),
            "slab": list(self.slab),
            "part": list(self.part),
            "marches": self.marches,
            "settings": {"steps": self.max_steps, "cutoff": self.cutoff, "max_distance": self.max_distance},
        }
        if self.truncated:
            out["truncated"] = True
        return out


def record_count(header: np.ndarray) -> int:
    """How many records the march kept (slot 0's w): 2 slots each."""
    return int(header[0][3])


def decode(shader, pixel, settings, pass_name, header, halves, truncated) -> VolumeInspection:
    """The inspection from the strip's header and record halves, of a pixel whose march ran (its
    ending, slot 0's y, is not -1)."""
    end_row, span, totals, marches_row, colour = header
    ending = int(end_row[1])
    steps: list[VolumeStep] = []
    taps_before = 0.0
    for k in range(record_count(header)):
        if 2 * k + 1 >= len(halves):
            break
        (t, dt, sigma, transmittance), (kind, index, depth, taps) = halves[2 * k], halves[2 * k + 1]
        name = KINDS.get(int(kind), "step")
        light = int(taps - taps_before) if name == "step" else 0
        if name == "step":
            taps_before = taps
        steps.append(
            VolumeStep(
                name, int(index), float(t), float(dt), float(sigma), float(transmittance), float(depth), light
            )
        )
    return VolumeInspection(
        shader=str(shader),
        pixel=(int(pixel[0]), int(pixel[1])),
        size=(settings.width, settings.height),
        time=settings.time,
        frame=settings.frame,
        pass_name=pass_name,
        end=ENDS.get(ending, str(ending)),
        t=float(end_row[0]),
        step_count=int(end_row[2]),
        steps=steps,
        slab=(float(span[0]), float(span[1])),
        part=(float(span[2]), float(span[3])),
        transmittance=float(totals[0]),
        optical_depth=float(totals[1]),
        light_taps=int(totals[2]),
        coarse_samples=int(totals[3]),
        colour=(float(colour[0]), float(colour[1]), float(colour[2]), float(colour[3])),
        max_steps=int(marches_row[0]),
        cutoff=float(marches_row[1]),
        max_distance=float(marches_row[2]),
        marches=int(marches_row[3]),
        truncated=truncated,
    )
