"""Drawing a pass graph: frames 0..N in order, buffers kept on the GPU, the Image drawn and read
back for frame N only (no pass reads it; an Image that discards is drawn every frame), a buffer
pass whose output cannot have changed not drawn again (harness/graph/reuse.py).

A `Chain` owns, for one graph at one size, two RGBA32F textures per buffer (the one last written
is what readers see; the next pass writes the other), the input textures, the keyboard texture
and one sampler per (pass, channel). `GraphRenderer` keeps the last chain: asking it for a
later frame of the same graph continues where it stopped (a `--frames` sequence runs the chain
once), anything else starts a fresh one from frame 0 with zeroed buffers. Every pass is drawn by
`Renderer.draw_pass`; this module binds its channels.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial

import numpy as np

from ..errors import RenderError
from ..render import Compiled, FrameSettings, Renderer, check_size
from .cube import CubeTarget, cube_texture
from .passes import CUBE, DEFAULT_FPS, KEYBOARD_SIZE, Channel, PassGraph, keyboard_state
from .reuse import PassReuse
from .spread import SpreadTarget, spread_programs

Progress = Callable[[str, int], None]  # ("frame", n): frame n is about to be drawn


class Chain:
    def __init__(self, renderer: Renderer, graph: PassGraph, width: int, height: int, spread: list[bool]):
        import moderngl

        self.mgl = moderngl
        self.r, self.ctx, self.graph = renderer, renderer.ctx, graph
        self.size = (width, height)
        self.frame = -1  # the last frame drawn
        self.targets: dict[str, list] = {}  # buffer letter -> [(texture, framebuffer)] * 2
        self.latest: dict[str, int] = {}  # buffer letter -> index of the texture written last
        mip = {ch.buffer for p in graph.passes for ch in p.channels if ch and ch.kind == "buffer"
               and ch.sampler.filter == "mipmap"}  # fmt: skip
        self.mip_buffers = mip
        for letter in graph.buffers:
            pair = []
            for _ in range(2):
                tex = self.ctx.texture((width, height), 4, dtype="f4")  # zeros, as the site starts
                pair.append((tex, self.ctx.framebuffer(color_attachments=[tex])))
            self.targets[letter] = pair
            self.latest[letter] = 0
        cube_mip = any(ch and ch.kind == "cube" and ch.sampler.filter == "mipmap"
                       for p in graph.passes for ch in p.channels)  # fmt: skip
        self.cube = CubeTarget(self.ctx, mipmaps=cube_mip) if graph.has_cube else None
        self.textures: dict[int, object] = {}  # id(Texture.pixels) -> GL texture
        self.keyboard = self.ctx.texture(KEYBOARD_SIZE, 1, bytes(KEYBOARD_SIZE[0] * KEYBOARD_SIZE[1]))
        self.keyboard_bytes = bytes(KEYBOARD_SIZE[0] * KEYBOARD_SIZE[1])  # what it holds: uploaded on change
        self.reuse = PassReuse(len(graph.passes))  # a pass whose output cannot have changed is not drawn
        # each pass's linked program, resolved once per render call (GraphRenderer.render sets it)
        self.compiled: list[Compiled] = []
        # No pass reads the Image, so a frame nobody asked for needs its buffers only; unless the
        # Image discards, which leaves the last frame's pixels showing where it does.
        self.image_skippable = not re.search(r"\bdiscard\b", graph.image.program.fragment)
        self.samplers = [[self._sampler(ch) for ch in p.channels] for p in graph.passes]
        # which passes are drawn in blocks over the tiles (harness.graph.spread), and where
        self.spread = spread
        self.spread_target = SpreadTarget(renderer, width, height) if any(spread) else None

    def _sampler(self, ch: Channel | None):
        mgl = self.mgl
        s = ch.sampler if ch is not None else None
        repeat = s is not None and s.wrap == "repeat"
        if s is None or s.filter == "nearest" or ch.kind == "keyboard":  # type: ignore[union-attr]
            filt = (mgl.NEAREST, mgl.NEAREST)
        elif s.filter == "mipmap":
            filt = (mgl.LINEAR_MIPMAP_LINEAR, mgl.LINEAR)
        else:
            filt = (mgl.LINEAR, mgl.LINEAR)
        return self.ctx.sampler(repeat_x=repeat, repeat_y=repeat, repeat_z=repeat, filter=filt)

    def _texture(self, ch: Channel):
        assert ch.texture is not None
        key = id(ch.texture.pixels)
        if key not in self.textures:
            if ch.texture.is_cube:
                tex = cube_texture(self.ctx, ch.texture, ch.sampler.vflip)
            elif ch.texture.kind == "volume":  # never flipped; missing channels sample as 0, alpha 1
                d, h, w, c = ch.texture.pixels.shape
                voxels = np.ascontiguousarray(ch.texture.pixels)
                dtype = "f1" if voxels.dtype == np.uint8 else "f4"
                tex = self.ctx.texture3d((w, h, d), c, voxels.tobytes(), alignment=1, dtype=dtype)
            else:
                px = ch.texture.pixels[::-1] if ch.sampler.vflip else ch.texture.pixels  # GL row 0 = v 0
                data = np.ascontiguousarray(px)
                dtype = "f1" if data.dtype == np.uint8 else "f4"
                tex = self.ctx.texture(ch.texture.size, 4, data.tobytes(), dtype=dtype)
            if ch.sampler.filter == "mipmap":
                tex.build_mipmaps()
            self.textures[key] = tex
        return self.textures[key]

    def _source(self, ch: Channel | None):
        if ch is None:
            return self.r.black
        if ch.kind == "buffer":
            return self.targets[ch.buffer][self.latest[ch.buffer]][0]
        if ch.kind == "keyboard":
            return self.keyboard
        if ch.kind == "cube":
            assert self.cube is not None  # make_graph checked that the graph has a Cube A
            return self.cube.latest
        return self._texture(ch)

    def _bind(self, index: int) -> list:
        """Bind pass `index`'s channels to units 0..3; return the bound textures."""
        p = self.graph.passes[index]
        sources = [self._source(ch) for ch in p.channels]
        for unit, (sampler, tex) in enumerate(zip(self.samplers[index], sources, strict=True)):
            sampler.texture = tex
            sampler.use(unit)
        return sources

    def warm_up(self, settings: FrameSettings) -> None:
        """Draw every pass once into one pixel of a scratch target, with its channels bound as in
        a frame. llvmpipe compiles a program's machine code at its first draw, for the state it
        is drawn with (target format, texture formats, samplers), so this is where the compile
        time goes; the frames after it only draw."""
        tex = self.ctx.texture((1, 1), 4, dtype="f4")
        fbo = self.ctx.framebuffer(color_attachments=[tex])
        try:
            for index, p in enumerate(self.graph.passes):
                sources = self._bind(index)
                res = [_resolution(t) for t in sources]
                extra = self.cube.uniforms(0) if p.output == CUBE and self.cube else None
                blocks = [((0, 0, 1, 1), (0.0, 0.0))] if self.spread[index] else None  # scissored
                self.r.draw_pass(self.compiled[index], settings, fbo, (1, 1), res, [0.0] * 4, extra, blocks)
            if self.spread_target is not None:
                self.spread_target.copy_into(fbo, (1, 1))
            self.ctx.finish()
        finally:
            for unit, sampler in enumerate(self.samplers[-1]):
                sampler.clear(unit)
            self.r.image_target(*self.size).use()  # bound, so releasing the scratch one is safe
            fbo.release()
            tex.release()

    def draw_frame(self, settings: FrameSettings, image: bool = True) -> float:
        """Draw every pass of frame `settings.frame` (the Image only with `image`); return the
        seconds it took (timed around `ctx.finish()`: GL timer queries are meaningless on
        llvmpipe)."""
        w, h = self.size
        keys = (
            keyboard_state(self.graph.keys, settings.frame).tobytes()
            if self.graph.keys
            else self.keyboard_bytes
        )
        if keys != self.keyboard_bytes:
            self.keyboard.write(keys)
            self.keyboard_bytes = keys
            self.reuse.changed("keyboard")
        self.ctx.finish()
        start = time.perf_counter()
        for pass_index, p in enumerate(self.graph.passes):
            if (not p.output and not image) or self.reuse.skip(pass_index, p, self.compiled[pass_index]):
                continue
            sources = self._bind(pass_index)
            res = [
                _resolution(t) if ch else (0.0, 0.0, 0.0) for ch, t in zip(p.channels, sources, strict=True)
            ]
            timed = [ch is None or ch.kind in ("buffer", "cube") for ch in p.channels]  # the rest: 0
            times = [settings.time if t else 0.0 for t in timed]
            if p.output == CUBE:
                assert self.cube is not None
                draw_face = partial(
                    self.r.draw_pass, self.compiled[pass_index], settings, resolutions=res, times=times
                )
                self.cube.draw(draw_face)
                self.reuse.changed(CUBE)
                continue
            if p.output:
                index = 1 - self.latest[p.output]
                target = self.targets[p.output][index][1]
            else:
                target = self.r.image_target(w, h)
            if self.spread[pass_index]:
                assert self.spread_target is not None
                self.spread_target.draw(pass_index, self.compiled[pass_index], settings, target, res, times)
            else:
                self.r.draw_pass(self.compiled[pass_index], settings, target, (w, h), res, times)
            if p.output:
                self.latest[p.output] = index
                self.reuse.changed(p.output)
                if p.output in self.mip_buffers:
                    self.targets[p.output][index][0].build_mipmaps()
        self.ctx.finish()
        seconds = time.perf_counter() - start
        for unit, sampler in enumerate(self.samplers[-1]):
            sampler.clear(unit)  # leave no sampler bound behind
        self.frame = settings.frame
        return seconds

    def read(self) -> np.ndarray:
        return self.r.read_image(*self.size)

    def release(self) -> None:
        for pair in self.targets.values():
            for tex, fbo in pair:
                fbo.release()
                tex.release()
        for tex in self.textures.values():
            tex.release()  # type: ignore[attr-defined]
        if self.cube is not None:
            self.cube.release()
        if self.spread_target is not None:
            self.spread_target.release()
        self.keyboard.release()
        for row in self.samplers:
            for s in row:
                s.release()


def _resolution(texture) -> tuple[float, float, float]:
    """iChannelResolution of a bound texture (a cube map's is its face size)."""
    size = texture.size  # a volume's is (x, y, z)
    return (float(size[0]), float(size[1]), float(size[2]) if len(size) > 2 else 1.0)


def frame_settings_at(base: FrameSettings, frame: int, fps: float) -> FrameSettings:
    """Frame `frame` at a fixed step: iTime = frame / fps, iTimeDelta = 1 / fps."""
    return replace(base, frame=frame, time=frame / fps, time_delta=1.0 / fps, frame_rate=fps)


class GraphRenderer:
    """Draws pass graphs (a single-pass shader is a graph of one pass) on a Renderer's context,
    keeping the last chain for the next frame."""

    def __init__(self, renderer: Renderer):
        self.r = renderer
        self.chain: Chain | None = None
        self.chain_key: tuple = ()

    def render(
        self,
        graph: PassGraph,
        s: FrameSettings,
        fps: float = DEFAULT_FPS,
        repeats: int = 1,
        progress: Progress | None = None,
    ) -> tuple[np.ndarray, list[float]]:
        """The Image of frame `s.frame` (H x W x 4 float32, row 0 at the top), after frames
        0..s.frame-1 when the graph has buffers; and the seconds of each timed draw.

        A graph with `fixed_step` (every folder and .json) runs at iTime = frame / fps; a single
        file's graph takes `s` as given. `repeats` > 1 draws a graph without feedback that many
        times, timing each (a graph with feedback draws each frame once). `progress` is told
        ("frame", n) before frame n is drawn, the first time once every pass is compiled: the
        watchdog in harness.worker bounds the compile and each frame on its own.
        """
        tell = progress or (lambda step, n: None)
        check_size(s.width, s.height, s.ssaa, self.r.max_size)
        if graph.fixed_step and s.frame < 0:
            raise RenderError(f"{graph.name}: frame {s.frame}: a multipass frame is 0 or more")
        w, h = s.width * s.ssaa, s.height * s.ssaa
        spread = spread_programs(graph, w, h)
        # compile first: a shader error leaves no GL state half-made; looked up once for every frame
        compiled = [self.r.program(sp or p.program) for sp, p in zip(spread, graph.passes, strict=True)]
        key = (graph.key, w, h, fps if graph.fixed_step else None, s.mouse, s.date)
        chain = self.chain
        stale = graph.has_feedback and (chain is None or chain.frame >= s.frame)
        if chain is None or key != self.chain_key or stale:
            if chain is not None:
                chain.release()
            chain = self.chain = Chain(self.r, graph, w, h, [sp is not None for sp in spread])
            self.chain_key = key
            chain.compiled = compiled
            chain.warm_up(s)
        chain.compiled = compiled
        _ = self.r.ctx.error  # reading the error flag clears one a failed render may have left
        at = (lambda f: frame_settings_at(s, f, fps)) if graph.fixed_step else (lambda f: replace(s, frame=f))

        def draw(frame: int, image: bool = True) -> float:
            tell("frame", frame)
            return chain.draw_frame(at(frame), image)

        if graph.has_feedback:  # the Image of the frames before s.frame is never seen
            frames = range(chain.frame + 1, s.frame + 1)
            times = [sum(draw(f, f == s.frame or not chain.image_skippable) for f in frames)]
        else:
            times = [draw(s.frame) for _ in range(max(1, repeats))]
        image = chain.read()
        err = self.r.ctx.error
        if err != "GL_NO_ERROR":
            raise RenderError(f"{graph.name}: OpenGL error after drawing: {err}")
        if s.ssaa > 1:
            image = image.reshape(s.height, s.ssaa, s.width, s.ssaa, 4).mean(axis=(1, 3))
        return np.ascontiguousarray(image, dtype="f4"), times
