"""Rendering the volume strip (harness.inspect.volume): which pass marches, and how its strip runs.

A single file's Image pass is replaced by the strip, as for a surface march. In a multipass shader
the march may be a Buffer's (shaders/09_temporal_clouds: Buffer A marches one segment a frame,
continuing from its own previous frame). The strip then runs as an extra buffer placed just
before that pass in the frame, with its channels: it reads what the pass reads (its own previous
frame, the buffers before it this frame), and the Image copies the strip's texels. The passes are
tried in the order the site runs them; the first whose strip recorded a march is the one shown.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ..defines import Defines
from ..errors import ShaderError, UsageError
from ..graph.multipass import load_graph
from ..graph.passes import BUFFERS, DEFAULT_FPS, Channel, Pass, PassGraph, Sampler, single_pass
from ..preprocess import preprocess_string
from ..render import FrameSettings
from ..session import Session
from . import volume
from .strip import VOLUME_RECORD, inspect_defines, inspect_program

MAX_HALVES = 1 << 16
# The Image that copies the strip's buffer: a main() of its own, since the Image's usual one sets
# alpha to 1 and the strip's alpha is data.
COPY = "void mainImage(out vec4 c, in vec2 f) { c = texelFetch(iChannel0, ivec2(f), 0); }\n"
COPY_MAIN = "void main(void) { shadertoy_out_color = texelFetch(iChannel0, ivec2(gl_FragCoord.xy), 0); }\n"


def _strip_graph(graph: PassGraph, index: int) -> PassGraph:
    """`graph` with pass `index`'s strip drawn into the Image (directly, or through a buffer)."""
    target = graph.passes[index]
    strip = inspect_program(target.program.source, volume.FOOTER)
    if index == len(graph.passes) - 1:
        if len(graph.passes) == 1 and not graph.fixed_step:
            return single_pass(strip)
        return PassGraph(
            graph.name,
            [*graph.passes[:-1], Pass(target.name, strip, target.channels)],
            graph.keys,
            graph.fixed_step,
        )
    free = next((b for b in BUFFERS if b not in graph.buffers), None)
    if free is None:
        raise ShaderError(
            f"{graph.name}: {target.name} marches, but every buffer is taken: no room for the strip"
        )
    copy = inspect_program(preprocess_string(COPY, "<inspector copy>"), COPY_MAIN)
    reads = Channel("buffer", buffer=free, sampler=Sampler(filter="nearest"))
    passes = [
        *graph.passes[:index],
        Pass(f"Buffer {free}", strip, target.channels, free),
        *graph.passes[index:-1],
        Pass("Image", copy, (reads, None, None, None)),
    ]
    return PassGraph(graph.name, passes, graph.keys, graph.fixed_step)


def _read(session: Session, shader, settings, defines: Defines, include_dirs, index: int) -> np.ndarray:
    graph = load_graph(shader, defines, include_dirs)
    image = session.render(_strip_graph(graph, index), settings).image
    return image[::-1].reshape(-1, 4).astype(np.float64)  # slots from the bottom row up


def inspect_volume(
    session: Session,
    shader: str | Path,
    pixel: tuple[int, int],
    settings: FrameSettings,
    user: Defines,
    include_dirs,
    slots: int,
) -> volume.VolumeInspection:
    if slots <= volume.HEADER_SLOTS:
        raise UsageError("--size: too small to hold the volume inspector's strip (needs 6 pixels)")
    per_page = slots - volume.HEADER_SLOTS
    probe = load_graph(shader, user | inspect_defines(pixel, 0, slots), include_dirs)
    candidates = [i for i, p in enumerate(probe.passes) if VOLUME_RECORD in p.program.source.text]
    for index in candidates:
        data = _read(session, shader, settings, user | inspect_defines(pixel, 0, slots), include_dirs, index)
        header = data[: volume.HEADER_SLOTS]
        if header[0][1] < 0:
            continue  # this pass ran no volume march at the pixel
        halves = [data[volume.HEADER_SLOTS : slots]]
        needed = min(2 * volume.record_count(header), MAX_HALVES)
        first = per_page
        while first < needed:
            defines = user | inspect_defines(pixel, first, slots)
            halves.append(
                _read(session, shader, settings, defines, include_dirs, index)[volume.HEADER_SLOTS : slots]
            )
            first += per_page
        truncated = 2 * volume.record_count(header) > MAX_HALVES
        name = probe.passes[index].name
        if probe.fixed_step:  # a multipass shader runs at iTime = frame / fps
            settings = replace(settings, time=settings.frame / DEFAULT_FPS)
        records = np.concatenate(halves)[:needed]
        return volume.decode(shader, pixel, settings, name, header, records, truncated)
    raise ShaderError(
        f"{shader}: pixel {pixel[0]} {pixel[1]} ran no volume march (a plot view such as CLOUD_OUTPUT 8, "
        "or a pass that does not march there); pick a pixel or a view that marches"
    )
