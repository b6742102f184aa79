"""Not drawing a buffer pass whose output cannot have changed since its last draw.

A pass's pixels depend on its program, its uniforms and its channels. Within a chain the program,
iResolution and iChannelResolution stay put, so a pass whose program reads none of the uniforms
that move (VARYING_UNIFORMS: the compiler keeps only the uniforms a program reads) and whose
channels hold what they held at its last draw would draw the same bytes again: the texture it last
wrote still holds them, and readers see that one. A pass that reads itself (feedback) has a new
input after each of its own draws, so it is always drawn; so is the Image and a Cube A.
"""

from __future__ import annotations

from ..render import Compiled
from .passes import CUBE, Pass

VARYING_UNIFORMS = frozenset(
    {"iTime", "iTimeDelta", "iFrameRate", "iFrame", "iChannelTime", "iMouse", "iDate"}
)
_SOURCE = {"buffer": lambda ch: ch.buffer, "cube": lambda ch: CUBE, "keyboard": lambda ch: "keyboard"}


class PassReuse:
    """How often each buffer (by letter), the Cube A and the keyboard changed, and what each pass
    last drew from."""

    def __init__(self, passes: int):
        self.versions: dict[str, int] = {}
        self.drawn_from: list[tuple | None] = [None] * passes

    def changed(self, source: str) -> None:
        self.versions[source] = self.versions.get(source, 0) + 1

    def inputs(self, p: Pass, compiled: Compiled) -> tuple | None:
        """Each channel's source and how often it changed (textures never do); None when the pass
        must be drawn whatever its inputs: the Image, a Cube A, a program that reads a moving uniform."""
        if not p.output or p.output == CUBE or VARYING_UNIFORMS & compiled.uniforms.keys():
            return None
        sources = [_SOURCE[ch.kind](ch) if ch and ch.kind in _SOURCE else None for ch in p.channels]
        return tuple(s and (s, self.versions.get(s, 0)) for s in sources)

    def skip(self, index: int, p: Pass, compiled: Compiled) -> bool:
        """True when pass `index` would draw what it drew last; else remember what it draws from."""
        inputs = self.inputs(p, compiled)
        if inputs is not None and inputs == self.drawn_from[index]:
            return True
        self.drawn_from[index] = inputs
        return False
