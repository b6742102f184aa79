"""`raymarch gallery`: a static page with every figure's exported shader running live in WebGL2,
next to its golden image. A multipass figure runs its Shadertoy JSON export, every pass
(harness/web/static/graph.js), from frame 0 to the figure's frame at 60 fps; its scrubber picks
a frame (an earlier one restarts the chain at frame 0) and play advances one frame per redraw.

Each figure gets a canvas, play/pause, a time scrubber and a number input per numeric knob of its
export (changing one recompiles with `#define KNOB value` in front of the code, which the knob's
`#ifndef` guard lets through). Browsers keep only a few WebGL contexts alive at once, so the page
(harness/web/static/figures.js) draws every figure with one shared WebGL2 context on a hidden
canvas and copies each frame into the figure's 2D canvas. Open `index.html` from a local web server
(`python -m http.server -d out/gallery`) or as a file.

Under each figure a folded panel edits its code and recompiles it (static/editor.js; CodeMirror,
harness.web.codemirror, is copied into `codemirror/` beside the page and loads when a panel opens).

When the page has drawn every figure once it sets `window.galleryReady = true`; compile errors go
to the console (console.error) and into the figure's caption.
"""

from __future__ import annotations

import html
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from ..defines import Defines
from ..export import KnobValue, export_folder_json, export_shader
from ..files import ensure_folder, write_text_atomic
from ..glsl.lines import strip_comments
from ..glsl.views import Slider, knob_slider
from ..glsl.views import number_text as _number
from ..manifest import Figure, select_figures
from .assets import inline_script, json_script, page, runner_script, static_text
from .codemirror import FOLDER as CODEMIRROR_FOLDER
from .codemirror import copy_codemirror, editor_assets
from .inspect_page import (
    figure_inspect,
    figure_marches,
    inspect_data_script,
    inspect_footer,
    multipass_inspect,
)
from .multipass_page import MultipassPage, multipass_page

SCRUB_SECONDS = 30.0
SCRUB_FRAMES = 600  # a multipass figure's scrubber: frames 0..600 (10 s at 60 fps)


@dataclass
class GalleryEntry:
    name: str
    caption: str
    command: str
    code: str
    width: int
    height: int
    time: float
    knobs: list[KnobValue]
    golden: str | None  # path relative to the page
    frame: int = 0
    multipass: MultipassPage | None = None  # a multipass figure: its JSON export instead of `code`
    # the ray inspector's patch of `code` (harness.web.inspect_page), empty if it does not march
    inspect_patch: list[dict] = field(default_factory=list)
    inspect_kind: str = "surface"  # what the march records: "surface" or "volume" (recorded_kind)
    inspect_pass: str = ""  # a multipass figure: the pass inspected (its channels, its code)

    @property
    def all_code(self) -> str:
        """The figure's code, comments aside: its export, or every pass of a multipass export."""
        if self.multipass is None:
            return strip_comments(self.code)
        return "\n".join(strip_comments(p["code"]) for p in self.multipass.shader["Shader"]["renderpass"])

    @property
    def reads_mouse(self) -> bool:
        """Whether the figure's code reads iMouse: then a drag on it sets iMouse."""
        return _MOUSE.search(self.all_code) is not None

    @property
    def drag_hint(self) -> str:
        """What a drag on the figure does, as its hint says ("" where it reads no iMouse)."""
        if not self.reads_mouse:
            return ""
        code = self.all_code
        return next((hint for call, hint in _DRAG_HINTS if call in code), "drag: the shader reads iMouse")

    def as_json(self, inspect_dir: str = "inspect/") -> dict:
        guards = self.multipass.guards if self.multipass else {}
        knobs = [{"name": k.name, "value": k.value, "isInt": k.is_int, "guard": guards.get(k.name, k.value),
                  "toggle": bool(s and s.toggle)}
                 for k, (_, s) in ((k, knob_control(k)) for k in self.knobs if k.numeric)]  # fmt: skip
        out = {"name": self.name, "code": self.code, "width": self.width, "height": self.height,
               "time": self.time, "frame": self.frame, "knobs": knobs}  # fmt: skip
        if self.multipass:
            out |= {"shader": self.multipass.shader, "header": self.multipass.header}
        if self.reads_mouse:
            out["mouse"] = True
        if self.inspect_patch:
            out["inspect"] = f"{inspect_dir}{self.name}.js"
        return out


_MOUSE = re.compile(r"\biMouse\b")
# What a drag does, by the library or chapter function the export calls with iMouse's drag
# (orbitCamera: chapter 1's own, written out since it includes nothing).
_DRAG_HINTS = (
    ("lookAround(", "drag to look around"),
    ("orbitEye(", "drag to orbit"),
    ("orbitRay(", "drag to orbit"),
    ("dragDiagramRay(", "drag to move the ray"),
    ("orbitCamera(", "drag to orbit"),
)


def gallery_entries(figures: list[Figure], size: tuple[int, int] | None = None) -> list[GalleryEntry]:
    """One entry per figure: its export (with the figure's defines), at `size` or its golden size."""
    entries = []
    for fig in figures:
        w, h = size or fig.golden_size
        golden = f"golden/{fig.name}.png" if fig.golden_path.is_file() else None
        if fig.multipass:
            # The page's strip runs one pass: the one that marches (the temporal clouds' Buffer
            # A), with that pass's channels as the chain left them (harness.web.inspect_page).
            page = multipass_page(
                export_folder_json(fig.shader_path, Defines.from_mapping(fig.defines)), fig.defines
            )
            defs = [f"-D {k}={v}" for k, v in fig.defines.items()]
            command = " ".join(["raymarch export", fig.shader, *defs])
            entry = GalleryEntry(fig.name, fig.caption, command, "", w, h, fig.time, page.knobs, golden,
                                 fig.frame, page)  # fmt: skip
            found = multipass_inspect(fig.shader_path, fig.defines, page.shader["Shader"]["renderpass"])
            if found:
                entry.inspect_patch, entry.inspect_kind, entry.inspect_pass = found[:3]
        else:
            export = export_shader(fig.shader_path, Defines.from_mapping(fig.defines))
            entry = GalleryEntry(
                fig.name, fig.caption, export.command, export.image, w, h, fig.time, export.knobs, golden
            )
            if figure_marches(export.image):
                entry.inspect_patch, entry.inspect_kind = figure_inspect(
                    fig.shader_path, fig.defines, export.image
                )
        entries.append(entry)
    return entries


def scrubber(e: GalleryEntry) -> str:
    """Time in seconds; for a multipass figure the frame (each frame depends on the ones before)."""
    n = html.escape(e.name)
    if e.multipass:
        top = max(SCRUB_FRAMES, e.frame)
        return f'<input type="range" id="{n}--time" min="0" max="{top}" step="1" value="{e.frame}">'
    seconds = f'min="0" max="{SCRUB_SECONDS:g}" step="0.01" value="{e.time:g}"'
    return f'<input type="range" id="{n}--time" {seconds}>'


def knob_control(k: KnobValue) -> tuple[str, Slider | None]:
    """The knob's caption and the slider its comment declares (None: a number input)."""
    return knob_slider(k.value, k.trailing, k.comment)


def knob_html(figure: str, k: KnobValue) -> str:
    """One knob's control, id FIGURE--NAME: a labelled slider (name, caption, the value shown,
    min and max) for a knob with @range, a checkbox for @toggle, else a number input. A change
    recompiles the figure (static/figures.js)."""
    caption, slider = knob_control(k)
    n, name = html.escape(figure), html.escape(k.name)
    cap = f'<span class="knob-caption">{html.escape(caption)}</span>' if caption else ""
    if slider is not None and slider.toggle:
        checked = " checked" if k.value.strip() == "1" else ""
        return (f'<label class="knob toggle"><input type="checkbox" id="{n}--{name}"{checked}>'
                f'<span class="knob-name">{name}</span>{cap}</label>')  # fmt: skip
    if slider is not None:
        low, high, step = (_number(v, slider.integer) for v in (slider.minimum, slider.maximum, slider.step))
        return (
            f'<label class="knob slider"><span class="knob-name">{name}</span>{cap}'
            f'<span class="knob-range"><span class="knob-min">{low}</span>'
            f'<input type="range" id="{n}--{name}" '
            f'min="{low}" max="{high}" step="{step}" value="{html.escape(k.value)}">'
            f'<span class="knob-max">{high}</span><output for="{n}--{name}" id="{n}--{name}--shown">'
            f"{html.escape(k.value)}</output></span></label>"
        )
    any_step = "1" if k.is_int else "any"
    return (f'<label class="knob number"><span class="knob-name">{name}</span>{cap}<input type="number" '
            f'id="{n}--{name}" value="{html.escape(k.value)}" step="{any_step}"></label>')  # fmt: skip


def figure_hints(e: GalleryEntry) -> str:
    """The hints of what the canvas takes: a drag (where the shader reads iMouse), a click."""
    hints = [e.drag_hint] if e.drag_hint else []
    if e.inspect_patch:
        hints.append("click a pixel to see its ray")
    text = "; ".join(hints)
    n = html.escape(e.name)
    return f'<span class="drag-hint" id="{n}--hint">{html.escape(text)}</span>' if text else ""


def _figure_html(e: GalleryEntry) -> str:
    n = html.escape(e.name)
    golden = (
        f'<div><img src="{html.escape(e.golden)}" width="{e.width}" height="{e.height}" alt="golden">'
        "golden</div>"
        if e.golden
        else "<div>(no golden)</div>"
    )
    knobs = "".join(knob_html(e.name, k) for k in e.knobs if k.numeric)
    knobs = f'<div class="knob-panel">{knobs}</div>' if knobs else ""
    return (
        f'<figure id="{n}"><div class="pair"><div><canvas id="{n}--canvas" class="live" width="{e.width}" '
        f'height="{e.height}"></canvas>live (WebGL2){figure_hints(e)}</div>{golden}</div>'
        f'<div class="controls"><button id="{n}--play">play</button>'
        f"{scrubber(e)}"
        f'<span id="{n}--clock"></span></div>{knobs}'
        f"<figcaption><b>{n}</b>: {html.escape(e.caption)}<br><code>{html.escape(e.command)}</code>"
        f'<pre class="error" id="{n}--error"></pre></figcaption></figure>'
    )


def write_gallery(out_dir: Path, only: list[str] | None = None, size: tuple[int, int] | None = None) -> Path:
    """Write `out_dir/index.html` and copy the goldens beside it; return the page's path."""
    figures = select_figures(only)
    entries = gallery_entries(figures, size)
    out_dir = Path(out_dir)
    ensure_folder(out_dir / "golden")
    for fig, entry in zip(figures, entries, strict=True):
        if entry.golden:
            shutil.copyfile(fig.golden_path, out_dir / entry.golden)
    write_inspect_scripts(out_dir / "inspect", entries)
    scripts = "\n".join(static_text(name) for name in FIGURE_SCRIPTS)
    text = page(
        "gallery.html",
        css=static_text("gallery.css") + static_text("editor.css"),
        figures="\n".join(_figure_html(e) for e in entries),
        data=figure_data(entries) + json_script("editor-data", editor_assets()),
        script=inline_script(runner_script() + scripts + static_text("editor.js")),
    )
    copy_codemirror(out_dir / CODEMIRROR_FOLDER)
    return write_text_atomic(out_dir / "index.html", text)


# The page scripts of the live figures, after the runner: the figures, then the ray inspector.
FIGURE_SCRIPTS = (
    "figures.js",
    "ray_inspector.js",
    "volume_inspector.js",
    "volume_panel.js",
    "ray_panel.js",
    "figure_inspect.js",
)


def write_inspect_scripts(folder: Path, entries: list[GalleryEntry]) -> None:
    """Each inspectable figure's inspector source as the script its first click loads."""
    for e in entries:
        if e.inspect_patch:
            script = inspect_data_script(e.name, e.inspect_patch, e.inspect_kind, e.inspect_pass)
            write_text_atomic(ensure_folder(folder) / f"{e.name}.js", script)


def figure_data(entries: list[GalleryEntry]) -> str:
    """The figures as the page script (static/figures.js) reads them."""
    figures = [e.as_json() for e in entries]
    data = {"scrubSeconds": SCRUB_SECONDS, "inspectFooter": inspect_footer(), "figures": figures}
    return json_script("figure-data", data)
