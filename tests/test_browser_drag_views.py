"""A drag on the book's figures that turn without the library's orbit helpers, in headless
Chromium: chapter 1 (Code 1, which includes nothing, orbits inline) and the temporal clouds
(multipass: the view turns, and the accumulation starts again in the new view). Each picture the
page draws is held against the harness's render with the same iMouse (tests/conftest.py's
`book`, every figure at 96x54)."""

from __future__ import annotations

import numpy as np
import pytest

from harness.compare import Tolerance, compare_images
from harness.manifest import load_manifest
from harness.render import FrameSettings

pytestmark = pytest.mark.browser

W, H = 96, 54
FIGURES = {f.name: f for f in load_manifest()}
DRAWN = "(id) => document.getElementById(id).dataset.state === 'drawn'"
PIXELS = """(id) => { const c = document.getElementById(id + '--canvas');
  return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data); }"""
MOUSE = "(id) => stFigures.figures.find((s) => s.e.name === id).mouse"
HINT = "(id) => (document.getElementById(id + '--hint') || {textContent: ''}).textContent"
# The page's 8-bit canvas against the harness's float render of the same frame. A picture turned
# by the drag below differs from the one at rest in far more than 1% of its pixels.
PAGE_TOLERANCE = Tolerance(min_psnr=30.0, min_ssim=0.98, level=24, max_bad_share=0.01)


def open_figure(browser, url, name):
    page, messages = browser.open(url, viewport={"width": 1200, "height": 900})
    page.wait_for_function("document.readyState === 'complete'")
    page.locator(f"#{name}").scroll_into_view_if_needed()
    page.wait_for_function(DRAWN, arg=name, timeout=180_000)
    return page, messages


def canvas_image(page, name) -> np.ndarray:
    return (np.array(page.evaluate(PIXELS, name), dtype=np.float32) / 255.0).reshape(H, W, 4)


def to_screen(page, name, pixel):
    """The page point of fragCoord pixel (x, y)'s centre (row 0 at the bottom)."""
    box = page.locator(f"#{name}--canvas").bounding_box()
    s = box["width"] / W
    return box["x"] + (pixel[0] + 0.5) * s, box["y"] + (H - 1 - pixel[1] + 0.5) * s


def changed_share(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a - b).max(axis=2) > 0.1).mean())


def harness(session, fig, mouse=(0.0, 0.0, 0.0, 0.0)) -> np.ndarray:
    settings = FrameSettings(W, H, time=fig.time, frame=fig.frame, mouse=tuple(mouse))
    return session.render_file(fig.shader_path, settings, fig.defines).image


def drag(page, name, start, end, release=True):
    page.mouse.move(*to_screen(page, name, start))
    page.mouse.down()
    page.mouse.move(*to_screen(page, name, end), steps=3)
    if release:
        page.mouse.up()
    page.wait_for_function(DRAWN, arg=name, timeout=180_000)
    return page.evaluate(MOUSE, name)


def errors_of(messages):
    return [m for m in messages if m.startswith(("error", "pageerror", "http", "requestfailed"))]


def shown_at_rest(page, session, fig, hint):
    """The figure's picture before any drag, after checking its hint and that it is the
    harness's render at iMouse 0."""
    assert page.evaluate(HINT, fig.name) == hint
    at_rest = canvas_image(page, fig.name)
    assert compare_images(at_rest, harness(session, fig), PAGE_TOLERANCE).ok
    return at_rest


def test_chapter_1_orbits_with_a_drag(served_book, browser, session):
    fig = FIGURES["ch01-traced-spheres"]
    page, messages = open_figure(browser, served_book + "02-ray-tracing-vs-ray-marching.html", fig.name)
    try:
        at_rest = shown_at_rest(page, session, fig, "drag to orbit")
        mouse = drag(page, fig.name, (48, 20), (62, 34))
        assert mouse[2] < 0 and mouse[0] > -mouse[2]  # released, dragged to the right
        turned = canvas_image(page, fig.name)
        assert changed_share(turned, at_rest) > 0.05  # the ball and the horizon moved
        assert compare_images(turned, harness(session, fig, mouse), PAGE_TOLERANCE).ok
    finally:
        page.close()
    assert errors_of(messages) == []


def test_the_temporal_clouds_turn_and_start_their_accumulation_again(served_book, browser, session):
    fig = FIGURES["ch04-temporal-clouds"]
    page, messages = open_figure(browser, served_book + "04-clouds.html", fig.name)
    try:
        at_rest = shown_at_rest(page, session, fig, "drag to look around; click a pixel to see its ray")
        # the button held: every frame a whole short march of the turned view
        held = drag(page, fig.name, (48, 20), (66, 30), release=False)
        assert held[2] > 0
        preview = canvas_image(page, fig.name)
        assert changed_share(preview, at_rest) > 0.05
        assert compare_images(preview, harness(session, fig, held), PAGE_TOLERANCE).ok
        # let go: the frame shown is the accumulated one again, of the turned view
        page.mouse.up()
        page.wait_for_function(DRAWN, arg=fig.name, timeout=180_000)
        released = page.evaluate(MOUSE, fig.name)
        assert released[2] < 0
        turned = canvas_image(page, fig.name)
        assert changed_share(turned, at_rest) > 0.05
        assert compare_images(turned, harness(session, fig, released), PAGE_TOLERANCE).ok
        # and it is not the preview: at rest it has averaged two long marches
        assert not compare_images(turned, preview, Tolerance(min_psnr=60.0, min_ssim=0.9999)).ok
    finally:
        page.close()
    assert errors_of(messages) == []


# The clouds' chain run frame by frame in the page's graph with iMouse as `plan` gives it per
# frame (as a playing figure, or the site, runs it): the Image of each frame in `keep`, top row first.
RUN_FRAMES = """([name, plan, keep]) => {
  const s = stFigures.figures.find((f) => f.e.name === name), g = s.graph, w = s.e.width, h = s.e.height;
  const out = {}, copy = document.createElement('canvas');
  copy.width = w; copy.height = h;
  const ctx = copy.getContext('2d');
  g.reset(w, h);
  plan.forEach((mouse, f) => {
    g.step({time: f / 60, frame: f, timeDelta: 1 / 60, frameRate: 60, mouse, date: [2025, 0, 1, 0]}, false);
    if (keep.includes(f)) {
      ctx.drawImage(stFigures.runner.canvas, 0, 0);
      out[f] = Array.from(ctx.getImageData(0, 0, w, h).data);
    }
  });
  return out;
}"""


def test_a_playing_clouds_figure_restarts_its_average_after_a_drag(served_book, browser, session):
    """At rest for frames 0-15, the button down and dragged for 16-19, let go at 20 (segment 4 of
    8): the preview of frame 19 stays on screen while the new view's first long march runs
    (frames 24-31), and frame 31 shows that march alone, with nothing of the old view in it."""
    fig = FIGURES["ch04-temporal-clouds"]
    page, messages = open_figure(browser, served_book + "04-clouds.html", fig.name)
    try:
        down, up = [66.5, 30.5, 48.5, 20.5], [66.5, 30.5, -48.5, -20.5]
        plan = [[0.0] * 4] * 16 + [down] * 4 + [up] * 16
        shown = page.evaluate(RUN_FRAMES, [fig.name, plan, [15, 19, 25, 31]])
        image = {int(f): (np.array(v, dtype=np.float32) / 255.0).reshape(H, W, 4) for f, v in shown.items()}

        def ours(frame, mouse):
            settings = FrameSettings(W, H, frame=frame, mouse=tuple(mouse))
            return session.render_file(fig.shader_path, settings, fig.defines).image

        assert compare_images(image[15], ours(15, [0.0] * 4), PAGE_TOLERANCE).ok
        preview = ours(19, down)  # the harness: the button down from frame 0, frame 19's preview
        assert compare_images(image[19], preview, PAGE_TOLERANCE).ok
        assert compare_images(image[25], preview, PAGE_TOLERANCE).ok  # waits for segment 0
        # frame 31: one long march of the new view (the harness's frame 31 averages four)
        assert compare_images(image[31], ours(31, up), PAGE_TOLERANCE).ok
        assert changed_share(image[31], image[15]) > 0.05
        assert not compare_images(image[31], image[25], Tolerance(min_psnr=60.0, min_ssim=0.9999)).ok
    finally:
        page.close()
    assert errors_of(messages) == []
