"""The ray inspector on a volume march in the book (harness/web/static/volume_inspector.js,
volume_panel.js): a click on a cloud pixel of chapter 07's figure, and of the temporal clouds'
(whose Buffer A marches), draws that pixel's march in the panel, with the numbers `raymarch
inspect` reads on Mesa for the same frame. The book of tests/conftest.py (every figure at
96x54), one page, one click a figure."""

from __future__ import annotations

import json

import numpy as np
import pytest

from harness.inspect import inspect_ray
from harness.manifest import load_manifest
from harness.render import FrameSettings

pytestmark = pytest.mark.browser

PAGE = "04-clouds.html"
FIG = next(f for f in load_manifest() if f.name == "ch07-energy-conserving-integration")
TEMPORAL = next(f for f in load_manifest() if f.name == "ch04-temporal-clouds")
PLOT = "ch07-noise-octaves"  # a plot of the same chapter: no march, no click
W, H = 96, 54
DRAWN = "(id) => document.getElementById(id).dataset.state === 'drawn'"
INSPECTED = "(id) => ![undefined, 'loading', 'compiling'].includes(window.stInspectState[id])"


def cloud_pixel(session) -> tuple[int, int]:
    """A pixel whose march goes through cloud and comes out (0.05 < T < 0.9), nearest the centre."""
    settings = FrameSettings(W, H, time=FIG.time, frame=FIG.frame)
    transmittance = session.render_file(
        FIG.shader_path, settings, {**FIG.defines, "CLOUD_OUTPUT": "2"}
    ).image[::-1, :, 1]
    ys, xs = np.nonzero((transmittance > 0.05) & (transmittance < 0.9))
    k = int(np.argmin((xs - W / 2) ** 2 + (ys - H / 2) ** 2))
    return int(xs[k]), int(ys[k])


@pytest.fixture(scope="module")
def clouds_page(served_book, browser):
    page, messages = browser.open(served_book + PAGE, viewport={"width": 1200, "height": 900})
    page.wait_for_function("document.readyState === 'complete'")
    yield page
    errors = [m for m in messages if m.startswith(("error", "pageerror", "http", "requestfailed"))]
    page.close()
    assert errors == []


def click_march(page, name, pixel) -> dict:
    """Click fragCoord `pixel` of figure `name` (drawn) and return the march its panel shows."""
    box = page.locator(f"#{name}--canvas.inspectable").bounding_box()
    s = box["width"] / W
    page.mouse.click(box["x"] + (pixel[0] + 0.5) * s, box["y"] + (H - 1 - pixel[1] + 0.5) * s)
    page.wait_for_function(INSPECTED, arg=name, timeout=120_000)
    assert page.evaluate(f"window.stInspectState['{name}']") == "shown"
    panel = page.locator(f"#{name}--rays")
    march = json.loads(panel.get_attribute("data-march"))
    assert panel.locator("svg.volume-panel-plot rect.volume-step").count() == march["step_count"] > 0
    return march


def same_march(march, cli):
    for key in ("kind", "pass", "pixel", "end", "step_count", "light_taps", "coarse_samples", "evaluations"):
        assert march[key] == cli[key], key
    assert [s["kind"] for s in march["steps"]] == [s["kind"] for s in cli["steps"]]
    assert [s["i"] for s in march["steps"]] == [s["i"] for s in cli["steps"]]
    # float32 on ANGLE/SwiftShader against Mesa: the hashes are integer arithmetic (the same bits),
    # the rest may differ in the last bits (length, pow, exp). sigma_t is 100/km per km of the
    # cloud SDF near an edge (CLOUD_EDGE_FALLOFF 0.12 km, 12/km), so a few float32 ulps of an SDF
    # of about 2 km (2.4e-7 each) move it by up to about 1e-4; the transmittance then by dt times
    # that. t and dt come from the slab and the step layout alone. Measured at one cloud pixel
    # (48 records): t and dt within 2.9e-6 km, sigma_t 5.5e-5/km, transmittance 3.2e-6.
    tolerance = {"t": (1e-5, 0.0), "dt": (1e-5, 0.0), "sigma_t": (0.0, 2e-4), "transmittance": (0.0, 5e-5)}
    for key, (rel, abs_) in tolerance.items():
        page_values = [s[key] for s in march["steps"]]
        assert page_values == pytest.approx([s[key] for s in cli["steps"]], rel=rel, abs=abs_), key
    assert march["transmittance"] == pytest.approx(cli["transmittance"], abs=5e-5)


def test_a_click_on_a_cloud_shows_the_volume_march_the_harness_reads(clouds_page, session):
    page, pixel = clouds_page, cloud_pixel(session)
    assert page.locator(f"#{PLOT}--canvas.inspectable").count() == 0
    page.locator(f"#{FIG.name}").scroll_into_view_if_needed()
    page.wait_for_function(DRAWN, arg=FIG.name, timeout=120_000)
    march = click_march(page, FIG.name, pixel)
    settings = FrameSettings(W, H, time=march["time"], frame=march["frame"])
    cli = inspect_ray(session, FIG.shader_path, pixel, settings, FIG.defines).to_json()
    same_march(march, cli)
    assert march["colour"] == pytest.approx(cli["colour"], abs=1e-5)  # measured 7.2e-7


# Frame 12 of the temporal clouds (segment 4 of their second march): pixel (60, 35)'s Buffer A
# goes on from the transmittance 0.44 frame 11 left and goes through cloud.
SET_FRAME = """([id, f]) => { const s = stFigures.figures.find((q) => q.e.name === id);
  s.frame = f; stFigures.draw(s); return s.graph.frame; }"""


def test_a_click_on_the_temporal_clouds_inspects_buffer_a_at_the_frame_on_screen(clouds_page, session):
    page, pixel = clouds_page, (60, 35)
    page.locator(f"#{TEMPORAL.name}").scroll_into_view_if_needed()
    page.wait_for_function(DRAWN, arg=TEMPORAL.name, timeout=120_000)
    assert page.evaluate(SET_FRAME, [TEMPORAL.name, 12]) == 12
    march = click_march(page, TEMPORAL.name, pixel)
    assert march["pass"] == "Buffer A" and march["frame"] == 12
    cli = inspect_ray(session, TEMPORAL.shader_path, pixel, FrameSettings(W, H, frame=12), TEMPORAL.defines)
    same_march(march, cli.to_json())
    # it read Buffer A's previous frame: the march goes on from there, through cloud
    assert march["steps"][0]["transmittance"] < 0.45 and march["end"] == "segment_end"
