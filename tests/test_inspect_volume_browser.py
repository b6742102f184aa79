"""The ray inspector on a volume march in the book (harness/web/static/volume_inspector.js,
volume_panel.js): a click on a cloud pixel of chapter 07's figure draws that pixel's march in the
panel, with the numbers `raymarch inspect` reads on Mesa for the same frame. The book of
tests/conftest.py (every figure at 96x54), one figure, one click."""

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


def test_a_click_on_a_cloud_shows_the_volume_march_the_harness_reads(served_book, browser, session):
    pixel = cloud_pixel(session)
    page, messages = browser.open(served_book + PAGE, viewport={"width": 1200, "height": 900})
    page.wait_for_function("document.readyState === 'complete'")
    assert page.locator(f"#{PLOT}--canvas.inspectable").count() == 0
    page.locator(f"#{FIG.name}").scroll_into_view_if_needed()
    page.wait_for_function(DRAWN, arg=FIG.name, timeout=120_000)
    canvas = page.locator(f"#{FIG.name}--canvas.inspectable")
    box = canvas.bounding_box()
    s = box["width"] / W
    page.mouse.click(box["x"] + (pixel[0] + 0.5) * s, box["y"] + (H - 1 - pixel[1] + 0.5) * s)
    page.wait_for_function(INSPECTED, arg=FIG.name, timeout=120_000)
    assert page.evaluate(f"window.stInspectState['{FIG.name}']") == "shown"
    panel = page.locator(f"#{FIG.name}--rays")
    march = json.loads(panel.get_attribute("data-march"))
    assert panel.locator("svg.volume-panel-plot rect.volume-step").count() == march["step_count"] > 0
    errors = [m for m in messages if m.startswith(("error", "pageerror", "http", "requestfailed"))]
    page.close()
    assert errors == []

    settings = FrameSettings(W, H, time=march["time"], frame=march["frame"])
    cli = inspect_ray(session, FIG.shader_path, pixel, settings, FIG.defines).to_json()
    assert march["kind"] == "volume" and march["pixel"] == list(pixel)
    for key in ("end", "step_count", "light_taps", "coarse_samples", "evaluations", "marches"):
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
    assert march["colour"] == pytest.approx(cli["colour"], abs=1e-5)  # measured 7.2e-7
