"""The ray inspector (harness.inspect, `raymarch inspect`): the numbers it reads back are the
shader's own, so they must agree exactly with what the shader's other outputs say about the same
pixel (the step counts of MARCH_STATS and of OUTPUT_DEPTH, the depth of OUTPUT_DEPTH, the step
cap's colour of chapter 2's VIEW 3) and with each marcher's own stepping rule."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from harness.cli.main import main as cli_main
from harness.errors import ShaderError, UsageError
from harness.inspect import inspect_ray
from harness.inspect.ray import ENDS
from harness.inspect.strip import HEADER_SLOTS
from harness.paths import REPO_ROOT
from harness.render import FrameSettings

CH02 = str(REPO_ROOT / "shaders/02_sphere_tracing.glsl")
CH06 = str(REPO_ROOT / "shaders/06_displacement.glsl")
CH08 = str(REPO_ROOT / "shaders/08_chick.glsl")
SIZE = FrameSettings(160, 90)
f32 = np.float32
# Chapter 2's canvas at 160x90: the ball's centre, its lower edge, the ground, the sky (distance
# cap), and a ray that grazes the ball's edge on to the far ground (150-step cap, Figure 4).
CH02_PIXELS = [(80, 45), (80, 28), (30, 10), (100, 80), (118, 34)]


def outputs(session, shader, defines, settings=SIZE):
    stats = session.render_file(shader, settings, {**defines, "MARCH_STATS": "1"}).image
    depth = session.render_file(shader, settings, {**defines, "OUTPUT_DEPTH": "1"}).image
    return stats, depth


def at(image, pixel):
    x, y = pixel
    return image[image.shape[0] - 1 - y, x]  # fragCoord row 0 is the image's last row


@pytest.mark.parametrize("marcher", ["MARCHER_SPHERE", "MARCHER_OVERRELAXED", "MARCHER_FIXED_BISECT"])
def test_steps_end_and_depth_agree_with_the_shaders_own_outputs(session, marcher):
    defines = {"MARCHER": marcher, "OUTPUT_DEPTH": "1"}  # OUTPUT_DEPTH: no Figure 4 insets
    stats, depth = outputs(session, CH02, defines)
    ends = set()
    for pixel in CH02_PIXELS:
        r = inspect_ray(session, CH02, pixel, SIZE, defines)
        s, dp = at(stats, pixel), at(depth, pixel)
        ends.add(r.end)
        assert len(r.steps) == r.step_count == int(s[0]) == int(dp[2]), pixel  # steps
        assert len(r.steps) + len(r.bisection) == r.evaluations == int(s[1]), pixel  # no shading here
        assert r.t == float(dp[0]), pixel  # the depth output's t, to the bit
        assert r.end == {1.0: "hit", 0.0: "distance_cap", -1.0: "step_cap"}[float(dp[1])], pixel
        assert (r.end == "step_cap") == bool(s[2]) and (r.end == "hit") == bool(s[3])
    # 150 fixed steps of 0.05 reach 7.5 units: those rays end on the step cap, never the distance cap
    assert ends == ({"hit", "step_cap"} if marcher == "MARCHER_FIXED_BISECT" else set(ENDS.values()))


def test_the_step_count_view_shows_the_step_cap_where_the_inspector_finds_it(session):
    view = session.render_file(CH02, SIZE, {"VIEW": "3"}).image
    capped = inspect_ray(session, CH02, (118, 34), SIZE, {"VIEW": "3"})
    hit = inspect_ray(session, CH02, (80, 45), SIZE, {"VIEW": "3"})
    assert capped.end == "step_cap" and len(capped.steps) == capped.max_steps == 150
    assert tuple(at(view, (118, 34))[:3]) == (1.0, 0.0, 0.0)  # VIEW 3 paints the step cap red
    assert hit.end == "hit" and tuple(at(view, (80, 45))[:3]) != (1.0, 0.0, 0.0)


def test_sphere_tracing_advances_t_by_d(session):
    for pixel in CH02_PIXELS:
        r = inspect_ray(session, CH02, pixel, SIZE)
        assert r.marcher == "sphere" and r.step_scale == 1.0
        for a, b in itertools.pairwise(r.steps):
            assert f32(b.t) == f32(a.t) + f32(a.d)  # t[k+1] = t[k] + d[k], float32
            assert a.test == "continue" and a.d >= a.threshold
        last = r.steps[-1]
        if r.end == "hit":
            assert last.test == "hit" and last.d < last.threshold and r.t == last.t
        elif r.end == "distance_cap":
            assert r.t == f32(last.t) + f32(last.d) and r.t > r.max_distance


@pytest.mark.slow
def test_over_relaxation_steps_omega_d_and_steps_back_when_the_spheres_part(session):
    defines = {"MARCHER": "MARCHER_OVERRELAXED"}
    rejected = 0
    for pixel in CH02_PIXELS + [(80, 44)]:
        r = inspect_ray(session, CH02, pixel, SIZE, defines)
        omega, prev = f32(r.omega), None
        assert omega == f32(1.2)
        for a, b in itertools.pairwise(r.steps):
            if a.test == "rejected":  # back to the last safe sample plus its radius, and omega 1 from now
                rejected += 1
                assert f32(b.t) == f32(prev.t) + f32(prev.d)
                omega = f32(1.0)
                continue
            step = omega * f32(a.d)
            if f32(a.t) + step > r.max_distance:
                step = f32(a.d)  # the last step before the cap is taken plain
            assert f32(b.t) == f32(a.t) + step, (pixel, a, b)
            prev = a
    assert rejected >= 1  # the fallback was exercised


def test_the_planar_step_follows_its_rule_and_its_safety_net(session):
    """Balint and Valasek's step from the last two samples, x = beta 2 r1 / (1 - k) (never less
    than r1, plain before the cap), and Keinert et al.'s overlap test: a sample is rejected
    exactly when the step from the last safe one outgrew both spheres."""
    defines = {"MARCHER": "MARCHER_PLANAR"}
    beta, rejected = np.float32(0.9), 0  # defaultMarchSettings().planarBeta
    for pixel in CH02_PIXELS + [(80, 44)]:
        r = inspect_ray(session, CH02, pixel, SIZE, defines)
        prev, step = None, np.float32(0.0)
        for a, b in itertools.pairwise(r.steps):
            d = f32(a.d)
            unsafe = prev is not None and step > f32(prev.d) and (d < 0 or f32(prev.d) + d < step)
            assert (a.test == "rejected") == unsafe, (pixel, a)
            if unsafe:
                rejected += 1
                assert f32(b.t) == f32(prev.t) + f32(prev.d)
                step = f32(prev.d)
                continue
            nxt = d
            if step > 0:
                k = np.clip((d - f32(prev.d)) / step, -1.0, 0.5).astype(np.float32)
                nxt = max(d, beta * np.float32(2.0) * d / (np.float32(1.0) - k))
            if f32(a.t) + nxt > r.max_distance:
                nxt = d
            assert f32(b.t) == pytest.approx(f32(a.t) + nxt, rel=1e-6), (pixel, a, b)
            prev, step = a, f32(nxt)
    assert rejected >= 1


def test_bisection_halves_the_crossing_step(session):
    r = inspect_ray(session, CH02, (80, 45), SIZE, {"MARCHER": "MARCHER_FIXED_BISECT"})
    assert r.marcher == "fixed_bisect" and r.end == "hit"
    for a, b in itertools.pairwise(r.steps):
        assert f32(b.t) == f32(a.t) + f32(r.step_size)
    assert len(r.bisection) == r.refine_steps == 8
    lo, hi = r.bracket()
    assert hi == r.t and 0.0 < hi - lo <= r.step_size / 2**8 * 1.0001
    assert r.steps[-1].t - r.step_size <= r.t <= r.steps[-1].t


def test_displacement_depth_output_holds_with_its_step_scale(session):
    pixel = (80, 50)
    stats, depth = outputs(session, CH06, {})
    r = inspect_ray(session, CH06, pixel, SIZE)
    assert r.t == float(at(depth, pixel)[0]) and len(r.steps) == int(at(depth, pixel)[2])


@pytest.mark.slow
def test_the_chick_records_its_primary_march_as_the_stats_do(session):
    settings = FrameSettings(96, 54)
    stats = session.render_file(CH08, settings, {"MARCH_STATS": "1"}).image
    for pixel in [(48, 27), (10, 5), (48, 50)]:
        r = inspect_ray(session, CH08, pixel, settings)
        s = at(stats, pixel)
        assert r.step_count == int(s[0]) and (r.end == "hit") == bool(s[3]), pixel
        assert len(r.steps) <= r.step_count  # a closed-form ground hit adds no sample


def test_a_march_longer_than_a_page_is_read_in_pages(session):
    whole = inspect_ray(session, CH02, (118, 34), SIZE)
    paged = inspect_ray(session, CH02, (118, 34), SIZE, page=HEADER_SLOTS + 7)
    assert paged.steps == whole.steps and len(paged.steps) == 150


def test_no_march_is_a_one_line_error(session):
    with pytest.raises(ShaderError, match="does not march with the library"):
        inspect_ray(session, str(REPO_ROOT / "shaders/01_canvas_traversal.glsl"), (1, 1), SIZE)
    with pytest.raises(ShaderError, match="ran no march"):
        inspect_ray(session, CH02, (1, 1), SIZE, {"VIEW": "5"})  # Figure 2 is drawn in 2D
    with pytest.raises(UsageError, match="outside the 160x90 canvas"):
        inspect_ray(session, CH02, (160, 0), SIZE)
    with pytest.raises(ShaderError, match="does not march with the library"):  # no pass marches
        inspect_ray(session, str(REPO_ROOT / "tests/data/multipass/counter"), (1, 1), SIZE)


@pytest.mark.slow
def test_a_multipass_shader_inspects_its_image_pass_after_its_buffers(session):
    """The bench's prepass scene: Buffer A cone-marches tiles, the Image pass starts each ray's
    march where the buffer says; the inspected march starts there too, and agrees with the stats."""
    folder = str(REPO_ROOT / "shaders/bench/prepass_chick")
    settings = FrameSettings(96, 54)
    stats = session.render_file(folder, settings, {"MARCH_STATS": "1"}).image
    starts = []
    for pixel in [(48, 27), (30, 20), (70, 40)]:
        r = inspect_ray(session, folder, pixel, settings)
        s = at(stats, pixel)
        assert len(r.steps) == r.step_count == int(s[0]) and (r.end == "hit") == bool(s[3]), pixel
        starts.append(r.steps[0].t if r.steps else 0.0)
    assert max(starts) > 0.0  # the prepass moved the start along the ray


@pytest.mark.slow
def test_cli_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "ray.png"
    args = ["inspect", CH02, "--pixel", "80", "45", "--size", "160", "90", "--json", "-o", str(plot)]
    assert cli_main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pixel"] == [80, 45] and out["png_row"] == 44 and out["end"] == "hit"
    assert out["evaluations"] == len(out["steps"]) and set(out["steps"][0]) == {"t", "d", "threshold", "test"}
    assert out["t"] == out["steps"][-1]["t"] and plot.stat().st_size > 10_000
    assert cli_main(["inspect", CH02, "--pixel", "1", "1", "--size", "160", "90", "-D", "VIEW=5"]) == 1
    assert "ran no march" in capsys.readouterr().err


def _patched(code: str, patch: list[dict]) -> str:
    """The patch applied as static/figure_inspect.js applies it (each hunk after its context)."""
    from harness.web.inspect_page import code_line

    lines, inserts = code.split("\n"), {}
    code = [(i, code_line(line)) for i, line in enumerate(lines) if code_line(line)]
    for h in patch:
        n = len(h["after"])
        found = [
            code[i + n - 1][0] + 1
            for i in range(len(code) - n + 1)
            if [c for _, c in code[i : i + n]] == h["after"]
        ]
        found = found if n else [0]
        assert len(found) == 1, h["after"]
        inserts.setdefault(found[0], []).append(h["insert"])
    return "\n".join(part for i in range(len(lines) + 1) for part in [*inserts.get(i, []), *lines[i : i + 1]])


def test_a_figures_inspect_patch_makes_the_export_with_ray_inspect():
    from harness.export import export_shader
    from harness.glsl.lines import strip_comments
    from harness.web.inspect_page import figure_inspect, inspect_patch

    def code_lines(text):
        return [line.rstrip() for line in strip_comments(text).split("\n") if line.strip()]

    for defines in ({"VIEW": "0"}, {"VIEW": "4", "MARCHER": "3"}):
        plain = export_shader(CH02, defines).image
        instrumented = export_shader(CH02, {**defines, "RAY_INSPECT": "1"}).image
        patch = figure_inspect(CH02, defines, plain)[0]
        assert "rayInspectSample" not in plain and any("rayInspectSample" in h["insert"] for h in patch)
        assert code_lines(_patched(plain, patch)) == code_lines(instrumented), defines
    with pytest.raises(ShaderError, match="not a patch"):
        inspect_patch("float a;\nfloat b;\n", "float a;\nfloat c;\n")  # a changed line is no insertion
