"""The watchdog's bounds: a compile that outlives its bound is retried once with LLVM's optimisation
off, and `timeout` bounds each frame of a chain (the whole chain only through `total_timeout`)."""

from __future__ import annotations

import json
import math
import random

import numpy as np
import pytest

from harness.errors import RenderTimeout
from harness.render import FrameSettings
from harness.session import Session, program_from_string

# A loop whose body is 50 distinct statements: LLVM's optimisation of it takes about a second on
# llvmpipe (measured 1.05 s on 2 idle cores, 0.52 s without optimisation), far past the test's
# 0.3 s bound even on a faster machine, while the draw itself (at a few pixels) is instant.
# (Nested loops of a short body compile in 0.24 s on idle cores: too close to the bound.)
# Mesa keeps compiled code in a disk cache, so each run adds a constant of its own (SALT).
_STATEMENTS = "\n".join(
    f"        c += sin(c.yzx * {1.0 + i * 0.01:.2f} + fragCoord.x * 0.01);" for i in range(50)
)
SLOW_TO_COMPILE = (
    "void mainImage(out vec4 fragColor, in vec2 fragCoord) {\n    vec3 c = vec3(0.0);\n"
    f"    for (int i = 0; i < 12; i++) {{\n{_STATEMENTS}\n    }}\n"
    "    fragColor = vec4(c * 0.001 + SALT, 1.0);\n}"
)
# A buffer that adds 1 a frame, after a loop whose cost sets how long a frame takes.
COUNTING = """void mainImage(out vec4 c, in vec2 f) {
    float x = f.x;
    for (int i = 0; i < 2000; i++) x = sin(x * 1.1 + 0.3);
    c = texelFetch(iChannel0, ivec2(f), 0) + vec4(1.0, step(9.0, x), 0.0, 1.0);
}"""
SHOW_A = "void mainImage(out vec4 c, in vec2 f){ c = texelFetch(iChannel0, ivec2(f), 0); }"


def counting_json(tmp_path):
    buffer_in = {"id": "4dXGR8", "ctype": "buffer", "channel": 0, "sampler": {"filter": "nearest"}}
    passes = [
        {"type": "buffer", "name": "Buffer A", "code": COUNTING, "inputs": [buffer_in],
         "outputs": [{"id": "4dXGR8", "channel": 0}]},
        {"type": "image", "name": "Image", "code": SHOW_A, "inputs": [buffer_in], "outputs": []},
    ]  # fmt: skip
    path = tmp_path / "counting.json"
    path.write_text(json.dumps({"Shader": {"info": {"name": "counting"}, "renderpass": passes}}))
    return path


def test_a_compile_over_its_bound_is_retried_once_without_optimisation(capsys):
    salt = f"{random.uniform(1e-7, 2e-7):.9e}"
    program = program_from_string(SLOW_TO_COMPILE.replace("SALT", salt), "slow.glsl")
    with Session(compile_timeout=0.3) as session:
        image = session.render(program, FrameSettings(8, 4)).image
        err = capsys.readouterr().err
        assert "slow.glsl: compile took over 0.3 s; retried with LLVM optimisation off\n" in err
        assert err.count("\n") == 1  # one line, nothing else
        assert not session.worker.optimising
        session.render(program, FrameSettings(16, 8))  # the same shader again: no new retry
        assert capsys.readouterr().err == ""
        quick = program_from_string("void mainImage(out vec4 c, in vec2 f){ c = vec4(0.5); }", "quick.glsl")
        assert session.render(quick, FrameSettings(2, 2)).image[0, 0, 0] == 0.5
        # Another shader is compiled as usual again: optimisation is back on, or (on a machine
        # so loaded that even this one took over the bound) it was first compiled optimised and
        # retried on its own account.
        err = capsys.readouterr().err
        retried = "quick.glsl: compile took over 0.3 s; retried with LLVM optimisation off\n"
        assert session.worker.optimising if err == "" else err == retried, err
    with Session() as reference:  # the same picture as compiled with optimisation
        np.testing.assert_allclose(image, reference.render(program, FrameSettings(8, 4)).image, atol=1e-4)


def chain_timing(session, path):
    """Frames for a chain about three timeouts long, and a timeout of about four frames. A frame's
    time is the least of three draws: the first pays llvmpipe's compile (it compiles at a
    program's first draw, up to seconds under load), and a chain compiles once."""
    frame = min(
        session.render_file(path, FrameSettings(64, 32), timeout=600).draw_seconds[0] for _ in range(3)
    )
    timeout = max(1.0, 4 * frame)
    return timeout, math.ceil(3 * timeout / frame)


def test_timeout_bounds_each_frame_of_a_chain_not_the_whole_chain(tmp_path):
    path = counting_json(tmp_path)
    with Session() as session:
        timeout, frames = chain_timing(session, path)
        last = frames - 1
        result = session.render_file(path, FrameSettings(64, 32, frame=last), timeout=timeout)
    assert result.image[0, 0, 0] == frames  # every frame ran
    assert result.draw_seconds[0] > timeout  # the chain took longer than one timeout


def test_total_timeout_bounds_the_whole_chain_when_asked(tmp_path):
    path = counting_json(tmp_path)
    with Session() as session:
        timeout, frames = chain_timing(session, path)
    with Session(timeout=timeout, total_timeout=timeout) as session:
        with pytest.raises(RenderTimeout, match=rf"counting.json: no result after {timeout:g} s in all"):
            session.render_file(path, FrameSettings(64, 32, frame=frames - 1))


def test_a_frame_over_the_timeout_names_the_frame(tmp_path):
    path = counting_json(tmp_path)
    frame_timeout = r"counting.json: frame \d+: no result after"
    with Session() as session, pytest.raises(RenderTimeout, match=frame_timeout):
        session.render_file(path, FrameSettings(1024, 1024, frame=3), timeout=1)


def test_the_cli_bounds_a_whole_render_only_with_total_timeout(tmp_path, capsys):
    from harness.cli.main import main

    path = counting_json(tmp_path)
    out = str(tmp_path / "out.png")
    args = ["render", str(path), "-o", out, "--size", "8", "4", "--frame", "2", "-q"]
    assert main(args + ["--total-timeout", "0.001"]) == 1
    assert "no result after 0.001 s in all (--total-timeout)" in capsys.readouterr().err
    for bad in ("0", "-1", "nan", "inf"):
        with pytest.raises(SystemExit) as exit_info:
            main(args + ["--timeout", bad])
        assert exit_info.value.code == 2
