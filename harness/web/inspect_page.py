"""The ray inspector for a page: the strip's main() and the decoder as JavaScript
(static/ray_inspector.js), the click-to-inspect panel (static/ray_panel.js), and the shader text
a page compiles them with (harness.inspect.strip has the strip's main()).

A live figure runs its export, from which the inspector's hooks are gone. The export with
RAY_INSPECT defined is the same text with lines added (the recording globals and functions, the
hook macros and their calls in the marchers), so a figure's page carries those lines as a patch
(`inspect_patch`): each run of added lines with the lines before it that place it once in the
export. The page (static/figure_inspect.js) applies the patch to the code on screen, the
chapter's or a reader's edit of it (which no page could preprocess again: the preprocessor and
the exporter are Python, and the edited export has lost the hooks), compiles the result with the
strip's main(), and sets the clicked pixel as a uniform per click.
"""

from __future__ import annotations

import difflib
import json
import re
from collections.abc import Mapping
from pathlib import Path

from ..defines import Defines
from ..errors import ShaderError
from ..export import export_shader
from ..export.multipass import graph_tabs
from ..glsl.lines import strip_comments
from ..graph.multipass import load_graph
from ..inspect.strip import DEFINE, FOOTER, recorded_kind
from ..inspect.volume import FOOTER as VOLUME_FOOTER
from ..preprocess import preprocess_file
from .assets import static_text
from .multipass_page import strip_header


def inspector_script() -> str:
    """static/ray_inspector.js and static/volume_inspector.js (load them after the runner,
    harness.web.assets.runner_script); `new RayInspector(runner, footer)` (a surface march) or
    `new VolumeInspector(runner, footer)` (a volume march) takes the strip's main(),
    `inspect_footer(kind)`, from the page's data."""
    return static_text("ray_inspector.js") + "\n" + static_text("volume_inspector.js")


def panel_script() -> str:
    """inspector_script() and static/ray_panel.js: `attachRayPanel(runner, canvas, panel, code,
    footer, [w, h], getUniforms)` makes clicks on a figure's canvas draw the clicked pixel's march
    into `panel`."""
    return inspector_script() + "\n" + static_text("volume_panel.js") + "\n" + static_text("ray_panel.js")


def inspect_footer(kind: str = "surface") -> str:
    """The strip's main() a page compiles the inspect source with (page data, not script text):
    a surface march's (harness.inspect.strip) or a volume march's (harness.inspect.volume)."""
    return VOLUME_FOOTER if kind == "volume" else FOOTER


def inspect_source(
    shader: str | Path,
    defines: Mapping[str, object] | None = None,
    include_dirs: list[str | Path] | None = None,
) -> str:
    """The text a page compiles with the strip's main(): the shader preprocessed with its defines
    and RAY_INSPECT (the prologue and main() are the runner's and the footer's)."""
    source = preprocess_file(shader, include_dirs, Defines.from_mapping(defines) | {DEFINE: "1"})
    if not recorded_kind(source.text):
        raise ShaderError(f"{source.main_path}: nothing to inspect: it does not march with common/march.glsl")
    return source.text


_MARCHES = re.compile(r"\bMarchResult\b|\braySlabInterval\b")


def figure_marches(export_code: str) -> bool:
    """Whether a figure's export marches with the library's marchers or through a cloud layer
    (the export keeps only the code its view runs: a 2D view has no MarchResult, a plot of
    chapter 07 no slab interval)."""
    return _MARCHES.search(strip_comments(export_code)) is not None


def figure_inspect(
    shader: str | Path, defines: Mapping[str, object], export_code: str
) -> tuple[list[dict], str]:
    """The patch that turns a live figure's export (`export_code`, exported with `defines`) into
    the inspector's variant of it (the same export with RAY_INSPECT defined), and what the
    figure's march records (harness.inspect.strip's recorded_kind)."""
    instrumented = export_shader(shader, Defines.from_mapping(defines) | {DEFINE: "1"}).image
    kind = recorded_kind(instrumented)
    if not kind:
        raise ShaderError(f"{shader}: nothing to inspect: it does not march with common/march.glsl")
    return inspect_patch(export_code, instrumented), kind


_FUNCTION = re.compile(r"^\w[\w \t]*?\b(\w+)\s*\(")


def _volume_marches(text: str) -> set[str]:
    """The functions (at the top level, their heads at column 0) that begin a recorded volume
    march: those that call the VOLUME_INSPECT_BEGIN hook."""
    names, current = set(), ""
    for line in text.split("\n"):
        head = _FUNCTION.match(line)
        if head and not line.startswith("#"):
            current = head.group(1)
        if "VOLUME_INSPECT_BEGIN(" in line and not line.lstrip().startswith("#"):
            names.add(current)
    return names


def multipass_inspect(
    folder: str | Path,
    defines: Mapping[str, object],
    page_passes: list[dict],
    include_dirs: list[str | Path] | None = None,
) -> tuple[list[dict], str, str, str] | None:
    """For a multipass figure (`page_passes`: its page's renderpasses, harness.web.multipass_page):
    (patch, "volume", the pass's name, its instrumented code) for the first pass in the site's
    order whose own file calls a recorded volume march (shaders/09_temporal_clouds: Buffer A),
    or None. The instrumented code is that pass's page code with the instrumentation and
    RAY_INSPECT defined (`raymarch serve` compiles it after Common); the patch turns the one into
    the other (a figure's page patches the code on screen)."""
    graph = load_graph(folder, Defines.from_mapping(defines), include_dirs)
    tabs = {t.name: t for t in graph_tabs(graph, keep_inspector=True)}
    lines = [f"#define {k} {v}" for k, v in defines.items()]
    for p in graph.passes:
        source = p.program.source
        marches = _volume_marches(source.text)
        own = "\n".join(
            line
            for line, o in zip(source.text.split("\n"), source.line_map, strict=False)
            if o.path == source.main_path
        )
        if not marches or not any(re.search(rf"\b{re.escape(m)}\s*\(", strip_comments(own)) for m in marches):
            continue
        name = "Image" if not p.output else p.name
        plain = next((rp["code"] for rp in page_passes if rp["name"] == name), None)
        if plain is None:
            continue
        instrumented = f"#define {DEFINE} 1\n" + strip_header(tabs[name].code, lines)
        return inspect_patch(plain, instrumented), "volume", name, instrumented
    return None


def inspect_patch(plain: str, instrumented: str) -> list[dict]:
    """`instrumented` as `plain` with runs of lines added: [{"after": [lines], "insert": text}],
    each run's text (comments and blank lines dropped) to go after the one place in `plain` where
    the code lines `after` occur in a row (none: at the start). Code lines are compared without
    their comments and indentation, blank ones skipped (`code_line`), so that an edit of a comment
    does not lose a run. Lines that differ only in comments (the export's header names its
    command) are left as `plain` has them; any other difference is not a patch and raises."""
    a, b = plain.split("\n"), instrumented.split("\n")
    hunks = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
        if op == "equal":
            continue
        if op != "insert" and strip_comments("\n".join(a[i1:i2] + b[j1:j2])).strip():
            raise ShaderError(f"the inspector's export changes line {i1 + 1} of the export: not a patch")
        added = strip_comments("\n".join(b[j1:j2])).split("\n")
        text = "\n".join(line.rstrip() for line in added if line.strip())
        if op == "insert" and text:
            hunks.append({"after": _unique_context(a, i1), "insert": text})
    return hunks


def code_line(line: str) -> str:
    """A line as the patch compares it: without a `//` comment and the spaces around it (the page
    compares the same way)."""
    return line.split("//", 1)[0].strip()


def _unique_context(lines: list[str], at: int) -> list[str]:
    """The fewest code lines before line `at` that occur in a row nowhere else in `lines`."""
    code = [c for c in map(code_line, lines) if c]
    before = [c for c in map(code_line, lines[:at]) if c]
    for n in range(1, len(before) + 1):
        context = before[-n:]
        if sum(code[i : i + n] == context for i in range(len(code) - n + 1)) == 1:
            return context
    return before


def inspect_data_script(name: str, patch: list[dict], kind: str = "surface", pass_name: str = "") -> str:
    """The script a page loads on the first click on figure `name` (static/figure_inspect.js):
    a call of stInspectLoaded with the figure's inspect patch as JSON, and for a volume march
    its kind and the strip's main() it compiles with (the page's inspectFooter is a surface's)."""
    data: dict[str, object] = {"patch": patch}
    if kind == "volume":
        data |= {"kind": kind, "footer": inspect_footer(kind)}
    if pass_name:
        data["pass"] = pass_name  # a multipass figure: the pass that marches, with its channels
    return f"stInspectLoaded({json.dumps(name)}, {json.dumps(data)});\n"
