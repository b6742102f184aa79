"""A multipass export as the pages run it (the gallery and the book; harness/web/static/graph.js draws it).

The page recompiles a multipass shader with knob overrides as `#define` lines in front of the
Common tab, where the export put the `-D` values. So the JSON the page gets has those `-D` lines
taken out of the tabs again (`header` holds them), and each knob is a `#ifndef NAME` /
`#define NAME value` guard found in any tab (and defined nowhere else), with the value in force
(the `-D` one if the figure sets it) and the guard's default: the page writes a `#define` for a
knob only when its value is not the guard's default, so the unchanged page compiles exactly the
export's text.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..export import KnobValue
from ..preprocess import Origin

_GUARD = re.compile(
    r"^[ \t]*#[ \t]*ifndef[ \t]+(\w+)[ \t]*\n"
    r"[ \t]*#[ \t]*define[ \t]+(\w+)[ \t]+([^\s/]+)[ \t]*(//[^\n]*)?",  # the guard, its comment
    re.M,
)


def _comment_above(code: str, at: int) -> list[str]:
    """The `//` lines right above offset `at` (a knob's comment block, where @range may stand)."""
    lines = code[:at].split("\n")[:-1]
    block: list[str] = []
    while lines and lines[-1].lstrip().startswith("//"):
        block.insert(0, lines.pop().strip())
    return block


@dataclass
class MultipassPage:
    shader: dict  # the Shadertoy JSON, each tab without the -D lines the export put in front
    header: str  # those -D lines, minus the knobs' (the page writes the knobs itself)
    knobs: list[KnobValue]  # value: in force; guards: name -> the guard's default
    guards: dict[str, str]


def strip_header(code: str, lines: list[str]) -> str:
    """`code` without the `-D` lines `lines` an export put in front of it (where it has them)."""
    parts = code.split("\n")
    if parts[: len(lines)] == lines:
        parts = parts[len(lines) :]
    return "\n".join(parts)


def multipass_page(shader_json: dict, defines: Mapping[str, str]) -> MultipassPage:
    """`shader_json` is harness.export.multipass's export of a folder with `defines`."""
    data = copy.deepcopy(shader_json)
    passes = data["Shader"]["renderpass"]
    lines = [f"#define {k} {v}" for k, v in defines.items()]
    guards: dict[str, str] = {}
    knobs: list[KnobValue] = []
    for rp in passes:
        rp["code"] = strip_header(rp["code"], lines)
    for rp in passes:
        for m in _GUARD.finditer(rp["code"]):
            name, again, default, trailing = m.groups()
            # A knob each pass guards alike (passes that include the same chapter) is one knob; a
            # pass that also defines it outside its guard (before an include) makes it none.
            if (
                name != again
                or name in guards
                or len(re.findall(rf"#[ \t]*define[ \t]+{name}\b", rp["code"])) > 1
            ):
                continue
            above = _comment_above(rp["code"], m.start())
            knob = KnobValue(
                name, defines.get(name, default), None, Origin(rp["name"], 1), above, trailing=trailing or ""
            )
            if knob.numeric and KnobValue(name, default, None, knob.origin).numeric:
                guards[name] = default
                knobs.append(knob)
    header = "".join(f"#define {k} {v}\n" for k, v in defines.items() if k not in guards)
    return MultipassPage(data, header, knobs, guards)
