"""The ray inspector on a volume march (harness.inspect.volume): chapter 07's clouds and the
temporal clouds' Buffer A. The records are the shader's own, so they must follow the march's own
rule (transmittance = the product of exp(-sigma_t dt), float32), agree with chapter 07's cost view
(CLOUD_OUTPUT 6: steps, light taps, coarse samples) and with the picture at the pixel, and end for
the reason the march had."""

from __future__ import annotations

import json

import numpy as np
import pytest

from harness.cli.main import main as cli_main
from harness.defines import Defines
from harness.inspect import inspect_ray
from harness.paths import REPO_ROOT
from harness.render import FrameSettings

CH07 = str(REPO_ROOT / "shaders/07_volumetric_clouds.glsl")
CH09 = str(REPO_ROOT / "shaders/09_temporal_clouds")
SIZE = FrameSettings(160, 90)
f32 = np.float32
# At 160x90 (fragCoord, row 0 at the bottom): a thin cloud the march leaves, a thick one that
# turns it opaque, empty sky (the coarse pass finds no density) and the ground (it never enters
# the layer).
THIN, THICK, SKY, GROUND = (80, 60), (80, 45), (143, 70), (80, 5)
ENDS = {THIN: "exit", THICK: "opaque", SKY: "empty", GROUND: "miss"}


def at(image, pixel):
    x, y = pixel
    return image[image.shape[0] - 1 - y, x]


@pytest.fixture(scope="module")
def ch07(session):
    cost = session.render_file(CH07, SIZE, {"CLOUD_OUTPUT": "6"}).image
    picture = session.render_file(CH07, SIZE).image
    rays = {p: inspect_ray(session, CH07, p, SIZE) for p in ENDS}
    return cost, picture, rays


def product_rule(steps):
    """Each record's transmittance from the one before by the march's rule, in float32."""
    t = f32(1.0)
    for s in steps:
        t = f32(t * np.exp(f32(-f32(s.sigma_t) * f32(s.dt)), dtype=f32))
        assert s.transmittance == pytest.approx(float(t), rel=2e-6, abs=1e-9), s
        t = f32(s.transmittance)  # go on from the shader's value: no drift between the two


def test_transmittance_is_the_product_of_each_steps_beer_lambert(ch07):
    _, _, rays = ch07
    for pixel, r in rays.items():
        views = [s for s in r.steps if s.kind == "step"]
        product_rule(views)
        product_rule([s for s in r.steps if s.kind == "coarse"])  # the coarse estimate, its own rule
        depth = np.cumsum([f32(s.sigma_t) * f32(s.dt) for s in views], dtype=f32)
        assert [s.optical_depth for s in views] == pytest.approx(list(depth), rel=1e-5, abs=1e-7), pixel
        if views:
            last = views[-1].transmittance
            assert r.transmittance == (0.0 if r.end == "opaque" else last), pixel
            assert (last < r.cutoff) == (r.end == "opaque"), pixel
        # the steps follow one another: t grows, each view step sits in the part marched
        assert all(a.t < b.t for a, b in zip(views, views[1:], strict=False)), pixel
        assert all(r.part[0] <= s.t <= r.part[1] for s in views), pixel


def test_counts_agree_with_the_cost_view_and_the_colour_with_the_picture(ch07):
    cost, picture, rays = ch07
    for pixel, r in rays.items():
        steps, taps, coarse = at(cost, pixel)[:3]
        views = [s for s in r.steps if s.kind == "step"]
        assert r.step_count == len(views) == int(steps), pixel
        assert r.light_taps == sum(s.light_taps for s in views) == int(taps), pixel
        assert r.coarse_samples == sum(s.kind == "coarse" for s in r.steps) == int(coarse), pixel
        assert r.evaluations == len(views) + r.coarse_samples + r.light_taps
        assert r.colour[:3] == pytest.approx(list(at(picture, pixel)[:3]), abs=1e-6), pixel


def test_each_case_ends_for_its_reason(ch07):
    _, _, rays = ch07
    assert {p: r.end for p, r in rays.items()} == ENDS
    assert rays[GROUND].steps == [] and rays[GROUND].transmittance == 1.0
    assert rays[THICK].t == [s.t for s in rays[THICK].steps if s.kind == "step"][-1]
    assert rays[THIN].t == rays[THIN].part[1] == rays[THIN].slab[1]  # it left through the top
    assert rays[SKY].coarse_samples == 0 and all(s.kind == "empty" for s in rays[SKY].steps)


def test_the_temporal_clouds_buffer_a_continues_its_march_frame_by_frame(session):
    frames = [inspect_ray(session, CH09, (48, 30), FrameSettings(96, 54, frame=f)) for f in (1, 2)]
    for f, r in zip((1, 2), frames, strict=True):
        assert r.pass_name == "Buffer A"
        views = [s.index for s in r.steps if s.kind == "step"]
        assert views == list(range(16 * f, 16 * f + len(views))) and r.step_count == len(views)
    assert frames[0].end == "segment_end" and frames[1].end == "opaque"
    # frame 2 starts from the transmittance frame 1 left in the buffer
    first, last = frames[1].steps[0], frames[0].steps[-1]
    expected = f32(f32(last.transmittance) * np.exp(f32(-f32(first.sigma_t) * f32(first.dt)), dtype=f32))
    assert first.transmittance == pytest.approx(float(expected), rel=2e-6)
    assert first.transmittance < 1.0


def test_cli_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "volume.png"
    argv = ["inspect", CH07, "--pixel", *map(str, THICK), "--size", "160", "90", "--json", "-o", str(plot)]
    assert cli_main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["kind"] == "volume" and out["end"] == "opaque" and out["pass"] == "Image"
    assert {"t", "dt", "sigma_t", "transmittance", "optical_depth", "light_taps"} <= set(out["steps"][-1])
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_pages_offer_the_volume_inspector_where_the_clouds_march():
    """The book and the gallery: chapter 07's sky figures carry a volume patch (and the strip's
    main() for it), its plots none; `raymarch serve` builds chapter 07 with the volume strip."""
    from harness.manifest import load_manifest
    from harness.web.gallery import gallery_entries
    from harness.web.inspect_page import inspect_patch
    from harness.web.serve import build

    figures = {f.name: f for f in load_manifest()}
    sky, plot = gallery_entries(
        [figures["ch07-energy-conserving-integration"], figures["ch07-noise-octaves"]]
    )
    assert sky.inspect_kind == "volume" and sky.inspect_patch and not plot.inspect_patch
    assert any("VOLUME_INSPECT_STEP(1," in h["insert"] for h in sky.inspect_patch)  # the hooks back
    assert inspect_patch(sky.code, sky.code) == []
    data = sky.as_json()
    assert data["inspect"] == f"inspect/{sky.name}.js" and "inspect" not in plot.as_json()
    (temporal,) = gallery_entries([figures["ch04-temporal-clouds"]])
    assert (temporal.inspect_kind, temporal.inspect_pass) == ("volume", "Buffer A")
    assert temporal.inspect_patch[0] == {"after": [], "insert": "#define RAY_INSPECT 1"}
    served = build(REPO_ROOT / "shaders/07_volumetric_clouds.glsl", Defines(), None, 1)[0].as_json()
    assert served["inspectKind"] == "volume" and "volumeInspectIndex" in served["inspectFooter"]
    assert "volumeInspectSample" in served["inspect"]
    folder = build(REPO_ROOT / "shaders/09_temporal_clouds", Defines(), None, 1)[0].as_json()
    assert (folder["inspectKind"], folder["inspectPass"]) == ("volume", "Buffer A")
    assert (
        folder["inspect"].startswith("#define RAY_INSPECT 1\n") and "volumeInspectStep(" in folder["inspect"]
    )
