"""A buffer pass whose output cannot have changed is not drawn again (harness/graph/reuse.py): it
reads none of the uniforms that move (iTime, iFrame, iMouse, ...) and its inputs are what they were
at its last draw. A pass that reads iTime, one that reads a changing buffer and one that reads
itself are drawn every frame, and the pictures are the same bytes as with every pass drawn."""

from __future__ import annotations

import numpy as np
import pytest

from harness.defines import Defines
from harness.graph.chain import GraphRenderer
from harness.graph.multipass import load_graph
from harness.graph.reuse import PassReuse
from harness.render import FrameSettings, Renderer

PASSES = {
    # the same pixels every frame: no input, no moving uniform
    "buffer_a.glsl": "fragColor = vec4(fragCoord / iResolution.xy, 0.5, 1.0);",
    # reads iTime: drawn every frame
    "buffer_b.glsl": "fragColor = texelFetch(iChannel0, ivec2(fragCoord), 0) + vec4(iTime);",
    # reads only A, which never changes: drawn once
    "buffer_c.glsl": "fragColor = texelFetch(iChannel0, ivec2(fragCoord), 0) * 3.0;",
    # feedback without a moving uniform: its input is its own last output, so drawn every frame
    "buffer_d.glsl": "fragColor = texelFetch(iChannel0, ivec2(fragCoord), 0) + vec4(1.0);",
    "image.glsl": "fragColor = texelFetch(iChannel0, ivec2(fragCoord), 0) + texelFetch(iChannel1, "
    "ivec2(fragCoord), 0) * 10.0 + texelFetch(iChannel2, ivec2(fragCoord), 0) * 100.0;",
}
TOML = """
[buffer_b]
iChannel0 = "A"
[buffer_c]
iChannel0 = "A"
[buffer_d]
iChannel0 = "D"
[image]
iChannel0 = "B"
iChannel1 = "C"
iChannel2 = "D"
"""


@pytest.fixture(scope="module")
def renderer():
    return Renderer()


@pytest.fixture
def folder(tmp_path):
    for name, body in PASSES.items():
        (tmp_path / name).write_text(
            f"void mainImage(out vec4 fragColor, in vec2 fragCoord)\n{{\n    {body}\n}}\n"
        )
    (tmp_path / "passes.toml").write_text(TOML)
    return tmp_path


def _draws_and_image(renderer, monkeypatch, folder, frame: int):
    graph = load_graph(folder, Defines())
    compiled = [renderer.program(p.program) for p in graph.passes]
    drawn: list[int] = []
    draw = renderer.draw_pass

    def counting(program, *args, **kwargs):
        drawn.append(next(i for i, c in enumerate(compiled) if c is program))
        return draw(program, *args, **kwargs)

    monkeypatch.setattr(renderer, "draw_pass", counting)
    g = GraphRenderer(renderer)
    image, _ = g.render(graph, FrameSettings(8, 4, frame=frame))
    monkeypatch.undo()
    names = [p.name for p in graph.passes]
    return {name: drawn.count(i) - 1 for i, name in enumerate(names)}, image  # less the warm-up


def test_an_invariant_pass_is_drawn_once_and_the_rest_every_frame(renderer, monkeypatch, folder):
    counts, image = _draws_and_image(renderer, monkeypatch, folder, frame=9)
    by_output = dict(zip(["A", "B", "C", "D", "image"], counts.values(), strict=True))
    assert by_output == {"A": 1, "B": 10, "C": 1, "D": 10, "image": 1}, counts
    # frame 9 at 60 fps: B = A + iTime, C = 3 A, D = 10 (ten frames of + 1)
    a = np.array([0.5 / 8, 0.5 / 4, 0.5, 1.0])  # the pixel at the bottom-left corner
    expected = (a + 9 / 60) + 30.0 * a + 100.0 * 10.0
    assert np.allclose(image[-1, 0, :3], expected[:3], rtol=1e-6)  # the Image shows alpha 1


def test_the_pictures_are_the_bytes_every_pass_drawn_gives(renderer, monkeypatch, folder):
    for frame in (0, 1, 5):
        _, reused = _draws_and_image(renderer, monkeypatch, folder, frame)
        monkeypatch.setattr(PassReuse, "inputs", lambda self, p, compiled: None)  # no reuse
        counts, every = _draws_and_image(renderer, monkeypatch, folder, frame)
        assert set(counts.values()) == {frame + 1, 1}  # every buffer pass drawn every frame
        assert reused.tobytes() == every.tobytes()
