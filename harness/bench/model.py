"""The data the benchmark's steps hand each other: a scene and a setting of the sweep, the reference
picture, one rendered setting, its measured result, and a scene's and a whole run's results.

Every bench module imports these from here, so none of them needs another's internals: the study
computes a BenchRun, and the report is written from it in a separate step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np


@dataclass(frozen=True)
class Scene:
    name: str
    shader: str  # repo-relative
    max_distance: float  # the shader's MAX_DISTANCE, which fixed steps must cover
    reference: str  # "analytic" (harness/bench/reference.py) or "render" (reference_defines)
    description: str
    reference_defines: dict[str, str] = field(default_factory=dict)
    volume: bool = False  # the clouds: no hit or depth, steps from CLOUD_OUTPUT 2
    fov_y: float = 0.0  # the look-at camera's vertical field of view; 0 = the thesis camera

    def pixel_radius(self, height: int) -> float:
        """The pixel cone's radius per unit distance (common/camera.glsl pixelFootprint)."""
        if self.fov_y == 0.0:
            return 0.5 / height
        return math.tan(0.5 * math.radians(self.fov_y)) / height


@dataclass(frozen=True)
class Setting:
    scene: str
    family: str
    label: str
    defines: tuple[tuple[str, str], ...]
    accumulate: bool = False  # jittered clouds: also average ACCUMULATE_FRAMES frames (bench_run)

    @property
    def define_dict(self) -> dict[str, str]:
        return dict(self.defines)

    @property
    def key(self) -> str:
        return f"{self.scene}: {self.label}"


@dataclass
class Reference:
    hit: np.ndarray  # H x W bool
    t: np.ndarray  # H x W float64, inf on a miss
    color: np.ndarray  # H x W x 3 float64, what BENCH_OUTPUT 0 shows
    pixel_radius: float  # the pixel cone's radius per unit distance (common/camera.glsl)


@dataclass
class Rendered:
    image: np.ndarray  # H x W x 4 float32, the picture exactly as `raymarch render` makes it
    depth: np.ndarray | None  # H x W x 4: t (0 on a miss), hit, step cap; None for the clouds
    steps: np.ndarray  # H x W float32, samples of the primary ray (the clouds: view-ray steps)
    evaluations: np.ndarray | None  # H x W: calls of map in the pixel (normals included)
    step_cap: np.ndarray | None  # H x W bool
    draw_seconds: list[float]  # the timed draws, warm-up dropped
    accumulated: np.ndarray | None = None  # jittered clouds: mean picture of ACCUMULATE_FRAMES frames


@dataclass
class BenchResult:
    scene: str
    family: str
    label: str
    defines: str  # "NAME=VALUE NAME=VALUE", as -D takes them
    size: str
    time_ms: float  # median of the timed draws
    time_ms_min: float
    time_ms_max: float
    steps_mean: float
    steps_p95: float
    steps_max: float
    steps_tile_max_mean: float  # mean over 8 x 4 tiles of the tile's largest step count
    evaluations_mean: float | None  # None for the clouds (their own march is not counted)
    step_cap_share: float | None
    hit_share: float | None
    mismatch: float | None  # lost_hits + extra_hits
    lost_hits: float | None  # share of pixels the reference hits and the march misses
    extra_hits: float | None  # share of pixels the march hits and the reference misses
    depth_error_mean: float | None  # pixel footprints
    depth_error_p95: float | None
    depth_gross: float | None  # share of pixels that hit more than GROSS_FOOTPRINTS from the true depth
    psnr: float
    ssim: float
    flip: float | None
    psnr_accumulated: float | None  # jittered clouds: PSNR of the mean of 8 frames of animated jitter


FIELDS = [f.name for f in fields(BenchResult)]


@dataclass
class SceneRun:
    scene: Scene
    size: tuple[int, int]
    reference: Reference
    reference_note: str
    results: list[BenchResult] = field(default_factory=list)
    steps: dict[str, np.ndarray] = field(default_factory=dict)  # label -> steps per pixel
    step_caps: dict[str, np.ndarray] = field(default_factory=dict)  # label -> rays ended by the cap
    pictures: dict[str, np.ndarray] = field(default_factory=dict)  # label -> H x W x 4 (some)
    seconds: float = 0.0
    map_cost_ns: float | None = None  # one evaluation of map at one pixel (the map cost probe)
    # when and how it ran (date, commit, load, llvmpipe, mode, shader hash: harness/bench/store.py)
    conditions: dict = field(default_factory=dict)
    stale: str = ""  # why its stored results no longer match the shader and sweep ("": they do)


@dataclass
class BenchRun:
    quick: bool
    machine: str
    repeats: int
    scenes: list[SceneRun]
    seconds: float = 0.0

    @property
    def timing_passes(self) -> int:
        return 1 if self.quick else 2

    @property
    def results(self) -> list[BenchResult]:
        return [r for s in self.scenes for r in s.results]
