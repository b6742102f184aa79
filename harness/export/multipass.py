"""The tabs of a multipass shader's export, read from its pass graph: every pass, Common included.

Each pass's source in the graph is Common followed by the pass's file, includes inlined (each
library file once across Common and the pass, as the harness compiles it) with the `-D` defines as
`#define` lines at the top of Common (or of every pass without one). The export cuts that text
back into the site's tabs: the lines that Common brought (those whose include chain starts outside
the pass's own file) open every pass alike and become the Common tab. A pass that defines a macro
named like one of the site's uniforms ends with its `#undef`, for wgpu-shadertoy (below). The
channels become the site's inputs (harness.export.site_json).
"""

from __future__ import annotations

import re

from ..graph.passes import PassGraph
from ..preprocess import Source
from ..shadertoy import PROLOGUE
from .shader import remove_calls
from .site_json import Tab

# The site's uniforms. wgpu-shadertoy declares them as globals that its own main() assigns after
# the user's code, so a macro named like one (chapter 09's `#define iTime SCENE_TIME`) turns that
# assignment into `16.0 = input.si_time;`, which its translator rejects. The site's main() reads
# none of them, so an `#undef` at the end of a pass that defines one changes nothing there.
UNIFORMS = re.findall(r"^uniform\s+\w+\s+(\w+)", PROLOGUE, re.M)

_INSPECT_BLOCK = re.compile(
    r"^[ \t]*#[ \t]*ifdef[ \t]+RAY_INSPECT\b.*?^[ \t]*#[ \t]*endif\b[^\n]*\n(?:[ \t]*\n)?", re.M | re.S
)
_NULL_HOOK = re.compile(r"^[ \t]*#[ \t]*define[ \t]+(\w+)\([^)]*\)[ \t]*$", re.M)


def without_inspector(text: str) -> str:
    """`text` without the ray inspector's instrumentation, as a single file's export leaves it
    out: each `#ifdef RAY_INSPECT` block (the recording code, and under `#else` its hooks defined
    as nothing; such blocks hold no nested `#endif`, and a blank line after one goes with it)
    and the lines that only call those hooks."""
    blocks = _INSPECT_BLOCK.findall(text)
    hooks = [name for block in blocks for name in _NULL_HOOK.findall(block)]
    if not hooks:
        return text
    text = _INSPECT_BLOCK.sub("", text)
    lines = []
    for line in text.split("\n"):
        kept = line
        for name in hooks:
            kept = remove_calls(kept, name)
        if kept.strip() or not line.strip():  # a line that held only a removed call goes
            lines.append(kept)
    return "\n".join(lines)


def undef_uniform_macros(text: str) -> str:
    """`#undef` lines for the uniforms that `text` (Common and a pass) defines as macros."""
    names = [n for n in UNIFORMS if re.search(rf"^[ \t]*#[ \t]*define[ \t]+{n}\b", text, re.M)]
    return "".join(f"#undef {n}\n" for n in names)


def common_length(source: Source) -> int:
    """How many leading lines of a pass's `source` are Common's: those before the first line
    that the pass's own file brought (itself or through its includes). 0 without a Common tab
    (the `-D` lines then stay with the pass)."""
    n = next((i for i, o in enumerate(source.line_map) if _root(source, o.path) == source.main_path),
             len(source.line_map))  # fmt: skip
    if all(o.path == "<-D>" for o in source.line_map[:n]):
        return 0
    return n


def _root(source: Source, path: str) -> str:
    """The top-level file that brought `path` in (Common's, or the pass's own)."""
    chain = source.include_chain(path)
    return chain[-1].path if chain else path


def graph_tabs(graph: PassGraph, keep_inspector: bool = False) -> list[Tab]:
    """The site's tabs of `graph`: its passes in the order the site runs them, then Common.
    `keep_inspector` leaves the ray inspector's instrumentation in (a page's inspect patch is the
    difference)."""
    strip = (lambda text: text) if keep_inspector else without_inspector
    tabs, common = [], ""
    for p in graph.passes:
        lines = p.program.source.text.split("\n")
        n = common_length(p.program.source)
        common = strip("\n".join(lines[:n]) + "\n") if n else ""
        code = strip("\n".join(lines[n:])) + "\n" + undef_uniform_macros("\n".join(lines))
        tabs.append(Tab(p.name if p.output else "Image", code, p.channels, p.output))
    if common:
        tabs.append(Tab("Common", common))
    return tabs
