"""`raymarch export`: one view of a chapter as a self-contained Shadertoy shader.

The steps, each in its own module:
  harness.preprocess   inline the `#include`s, put the `-D` defines first
  harness.glsl_cpp     evaluate the `#if` blocks (VIEW, EFFECT_*, MARCHER, ...) for those defines,
                       keeping macros unexpanded and noting the knobs (`#ifndef X / #define X v`)
  harness.glsl_decls   split into top-level declarations and keep what `mainImage` reaches
  this module          write the kept code back: the chapter's header, the knobs in force at the
                       top (still guarded, so `-D` can override them), then each declaration under
                       the header comment of the file it came from; or, for `--json`, the library's
                       part in a Common pass and the chapter in the Image pass.

Harness-only code stays out: `MARCH_STATS` blocks are inactive unless asked for, and macros that
expand to nothing (instrumentation hooks such as `SHADE_COUNT_EVALUATIONS(n)`) are removed with
their uses.
"""

from __future__ import annotations

import bisect
import json
import re
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

from .errors import ShaderError
from .export_common import split_common
from .files import write_text_atomic
from .glsl_cpp import Knob, Macro, Resolved, resolve_conditionals
from .glsl_decls import Decl, reachable, split_declarations
from .preprocess import Origin, Source, normalize_defines, preprocess_file
from .shadertoy import FOOTER, PROLOGUE, Program

LICENCE = "raymarch-thesis, MIT licence"
IMAGE_OUTPUT_ID = "4dfGRr"  # the id Shadertoy gives the Image pass's output
_RULE = "-" * 96


@dataclass
class KnobValue:
    """A knob as exported: its name, the value in force for this view, and where it came from."""

    name: str
    value: str
    params: list[str] | None
    origin: Origin
    comment: list[str] = field(default_factory=list)
    fixed: bool = False  # a switch the export resolved (VIEW): other values' code is not included
    trailing: str = ""  # the comment that stood on the knob's `#define` line

    @property
    def numeric(self) -> bool:
        return (
            not self.fixed
            and self.params is None
            and re.fullmatch(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", self.value) is not None
        )

    @property
    def is_int(self) -> bool:
        return self.numeric and re.fullmatch(r"-?\d+", self.value) is not None

    def block(self) -> list[str]:
        head = f"{self.name}({', '.join(self.params)})" if self.params is not None else self.name
        define = f"#define {head} {self.value}".rstrip()
        if self.fixed:
            return [f"{define}   // fixed: this export holds only the code of {self.name} {self.value}"]
        if self.trailing:
            define = f"{define.ljust(31)} {self.trailing}"
        return [f"#ifndef {self.name}", define, "#endif"]


@dataclass
class Export:
    """The exported code. `image` alone is the one-tab export; with `split`, `common` holds the
    library part for Shadertoy's Common tab and `image` the rest."""

    shader: str  # path as shown
    defines: dict[str, str]
    image: str
    common: str
    knobs: list[KnobValue]
    files: list[str]  # every file that contributed code, chapter first
    image_origins: list[Origin | None]
    common_origins: list[Origin | None]
    title: str

    @property
    def command(self) -> str:
        return export_command(self.shader, self.defines, bool(self.common))

    def fragment(self) -> str:
        """What the site compiles: prologue, Common tab, Image tab, footer."""
        common = self.common + "\n" if self.common else ""
        return PROLOGUE + common + self.image + "\n" + FOOTER

    def program(self) -> Program:
        """The export as the harness renders it; compiler messages name the original files."""
        user = self.fragment()[len(PROLOGUE) : -len(FOOTER)]
        first = PROLOGUE.count("\n") + 1
        lines = user.split("\n")
        line_map = [self.origin(first + i) or Origin("<export>", i + 1) for i in range(len(lines))]
        return Program(self.fragment(), Source(user, line_map, [], self.shader), first)

    def origin(self, fragment_line: int) -> Origin | None:
        """The source line behind line `fragment_line` (1-based) of `fragment()`."""
        index = fragment_line - PROLOGUE.count("\n") - 1
        if self.common:
            common_lines = self.common.count("\n") + 1  # its lines and the blank line after them
            if index < common_lines:
                return self.common_origins[index] if 0 <= index < len(self.common_origins) else None
            index -= common_lines
        return self.image_origins[index] if 0 <= index < len(self.image_origins) else None

    def to_json(self, description: str = "") -> dict:
        """Shadertoy's JSON format (the site's export), Image pass and, when split, Common."""
        passes = [
            {
                "inputs": [],
                "outputs": [{"id": IMAGE_OUTPUT_ID, "channel": 0}],
                "code": self.image,
                "name": "Image",
                "description": "",
                "type": "image",
            }
        ]
        if self.common:
            passes.append(
                {"inputs": [], "outputs": [], "code": self.common, "name": "Common", "description": "",
                 "type": "common"}
            )  # fmt: skip
        info = {
            "id": "",
            "date": "0",
            "viewed": 0,
            "name": self.title,
            "username": "",
            "description": description or f"{self.title}. Exported by `{self.command}`.",
            "likes": 0,
            "published": 0,
            "flags": 0,
            "usePreview": 0,
            "tags": ["raymarching", "sdf", "spheretracing"],
            "hasliked": 0,
        }
        return {"ver": "0.1", "info": info, "renderpass": passes}


def export_command(shader: str, defines: dict[str, str], as_json: bool = False) -> str:
    flags = "".join(f" -D {k}={v}" for k, v in defines.items())
    return f"raymarch export {shader}{flags}{' --json' if as_json else ''}"


class _Lines:
    """Output lines with the origin of each, collapsing runs of blank lines."""

    def __init__(self) -> None:
        self.text: list[str] = []
        self.origins: list[Origin | None] = []

    def add(self, line: str, origin: Origin | None = None) -> None:
        line = line.rstrip()
        if not line and (not self.text or not self.text[-1]):
            return
        self.text.append(line)
        self.origins.append(origin)

    def blank(self) -> None:
        self.add("")

    def result(self) -> tuple[str, list[Origin | None]]:
        while self.text and not self.text[-1]:
            self.text.pop()
            self.origins.pop()
        return "\n".join(self.text) + "\n", self.origins + [None]


class _Exporter:
    def __init__(self, source: Source, resolved: Resolved, defines: dict[str, str]):
        self.source, self.resolved, self.defines = source, resolved, defines
        self.text = resolved.text
        self.decls = split_declarations(self.text)
        self.line_starts = [0]
        for line in resolved.lines[:-1]:
            self.line_starts.append(self.line_starts[-1] + len(line) + 1)
        self.headers = _file_headers(source)
        self.null_macros = {
            name for name, m in resolved.macros.items() if m.params is not None and not m.body
        }  # instrumentation hooks that compile to nothing
        self.knob_names = {
            name for name in resolved.knobs if name in resolved.macros and name not in resolved.defined_twice
        }
        self.knob_comment_origins = {o for k in resolved.knobs.values() for o in k.comment_origins}

    # -- positions ----------------------------------------------------------------------------
    def line_of(self, offset: int) -> int:
        return bisect.bisect_right(self.line_starts, offset) - 1

    def origin_at(self, offset: int) -> Origin:
        return self.resolved.origins[self.line_of(offset)]

    def file_of(self, decl: Decl) -> str:
        return self.origin_at(decl.start).path

    # -- what to keep -------------------------------------------------------------------------
    def kept(self) -> list[int]:
        keep = reachable(self.decls, {"mainImage"})
        if not any("mainImage" in d.defines for d in self.decls):
            raise ShaderError(f"{self.source.main_path}: no mainImage to export")
        return sorted(i for i in keep if not (set(self.decls[i].defines) & self.null_macros))

    def is_knob_decl(self, decl: Decl) -> bool:
        return decl.kind == "macro" and decl.defines[0] in self.knob_names

    def knob_values(self, names: set[str]) -> list[KnobValue]:
        out = []
        for name in self.resolved.knobs:
            if name in names:
                knob: Knob = self.resolved.knobs[name]
                macro: Macro = self.resolved.macros[name]
                fixed = name in self.resolved.switches
                comment = [] if fixed else knob.comment
                header = self.headers.get(knob.origin.path, [])
                comment = [c for c in comment if c not in header]  # shown once, in the preamble
                trailing = "" if fixed else knob.trailing
                out.append(KnobValue(name, macro.body, macro.params, knob.origin, comment, fixed, trailing))
        return out

    # -- writing ------------------------------------------------------------------------------
    def decl_lines(self, decl: Decl, out: _Lines) -> None:
        """Write `decl` with its leading comments, line by line with each line's origin."""
        code_line = self.line_of(decl.start)
        line_start = self.line_starts[code_line]
        # From the start of its line, unless another declaration ends on that line before it.
        begin = line_start if not self.text[line_start : decl.start].strip() else decl.start
        for n in range(self.line_of(decl.trivia_start), code_line + 1):
            lo = max(self.line_starts[n], decl.trivia_start)
            hi = min(self.line_starts[n] + len(self.resolved.lines[n]), begin)
            segment = self.text[lo:hi] if lo < hi else ""
            origin = self.resolved.origins[n]
            partial = lo > self.line_starts[n] or n == code_line  # shares a line with code
            if (partial and not segment.strip()) or origin in self.knob_comment_origins:
                continue
            if not self._in_header(origin):
                out.add(segment, origin)
        for k, line in enumerate(self.text[begin : decl.end].split("\n")):
            kept = self.strip_null_macros(line)
            if kept.strip() or not line.strip():  # a line that held only a removed call goes
                out.add(kept, self.resolved.origins[code_line + k])

    def _in_header(self, origin: Origin) -> bool:
        return origin.line <= len(self.headers.get(origin.path, []))

    def strip_null_macros(self, code: str) -> str:
        for name in self.null_macros:
            code = _remove_calls(code, name)
        return code

    def write_body(self, indices: list[int], out: _Lines, headed: set[str], first_file: str | None) -> None:
        current = first_file
        out.blank()
        for i in indices:
            decl = self.decls[i]
            path = self.file_of(decl)
            if path != current:
                out.blank()
                if path == "<-D>":
                    out.add("// " + "---- Defines given on the command line ".ljust(94, "-"))
                elif path not in headed:
                    headed.add(path)
                    out.add(f"// ==== {path} ".ljust(97, "="))
                    for line in self.headers.get(path, []):
                        out.add(line, None)
                    out.blank()
                else:
                    out.add(f"// ==== {path} (continued) ".ljust(97, "="))
                current = path
            self.decl_lines(decl, out)

    def write_knobs(self, knobs: list[KnobValue], out: _Lines, main_path: str) -> None:
        fixed = [k for k in knobs if k.fixed]
        free = [k for k in knobs if not k.fixed]
        if fixed:
            out.blank()
            out.add("// --- Switches this export resolved (the code of their other values is not included)")
            for knob in fixed:
                for line in knob.block():
                    out.add(line, knob.origin)
        if free:
            out.blank()
            out.add("// --- Knobs: edit a value to taste (each is guarded, so -D NAME=VALUE overrides it)")
        for knob in free:
            if knob.origin.path != main_path:
                out.add(f"// ({knob.origin.path})")
            for line in knob.comment:
                out.add(line)
            for line in knob.block():
                out.add(line, knob.origin)


def _remove_calls(code: str, name: str) -> str:
    """Remove every `name(...)` (balanced parentheses) and a `;` right after it."""
    out, pos = [], 0
    pattern = re.compile(rf"\b{re.escape(name)}\s*\(")
    while (m := pattern.search(code, pos)) is not None:
        depth, j = 1, m.end()
        while j < len(code) and depth:
            depth += {"(": 1, ")": -1}.get(code[j], 0)
            j += 1
        tail = re.match(r"\s*;", code[j:])
        out.append(code[pos : m.start()])
        pos = j + (tail.end() if tail else 0)
    out.append(code[pos:])
    return "".join(out)


def _file_headers(source: Source) -> dict[str, list[str]]:
    """Each file's leading comment block (its header: what it provides, sources, licence)."""
    headers: dict[str, list[str]] = {}
    done: set[str] = set()
    for line, origin in zip(source.text.split("\n"), source.line_map, strict=True):
        if origin.path in done or origin.path == "<-D>":
            continue
        stripped = line.strip()
        if stripped.startswith("//") or (not stripped and headers.get(origin.path)):
            if origin.line == len(headers.get(origin.path, [])) + 1:
                headers.setdefault(origin.path, []).append(line.rstrip())
                continue
        done.add(origin.path)
    return {path: _trim(lines) for path, lines in headers.items()}


def _trim(lines: list[str]) -> list[str]:
    while lines and not lines[-1].strip():
        lines = lines[:-1]
    return lines


def _title(header: list[str], fallback: str) -> str:
    for line in header:
        text = line.lstrip("/ ").strip()
        if text:
            return text.rstrip(".")
    return fallback


def _preamble(out: _Lines, header: list[str], command: str, inlined: list[str], split: bool) -> None:
    """The chapter's header comment, then how this export was made and what it holds."""
    for line in header:
        out.add(line)
    out.add("//")
    out.add("// Exported for Shadertoy by the project's harness:")
    out.add(f"//   {command}")
    out.add("// The #if switches (VIEW, EFFECT_*, MARCHER, ...) are resolved for this view, and code")
    if split:
        out.add("// that it does not reach is left out. Paste this into the Image tab and the Common")
        out.add("// pass into a Common tab.")
        return
    out.add("// that it does not reach is left out. Paste into the Image tab as it is: it includes")
    if not inlined:
        out.add("// nothing.")
        return
    out.add(f"// nothing. Library code is inlined below under its file's header ({LICENCE}):")
    for line in textwrap.wrap(", ".join(inlined), 92):
        out.add("//   " + line)


def export_source(source: Source, defines: dict[str, str], split: bool = False) -> Export:
    """Export preprocessed `source` (made with `defines`); `split` puts the library in Common."""
    resolved = resolve_conditionals(source)
    ex = _Exporter(source, resolved, defines)
    main = source.main_path
    kept = ex.kept()
    knob_names = {n for i in kept for n in ex.decls[i].defines if n in ex.knob_names}
    body = [i for i in kept if not ex.is_knob_decl(ex.decls[i])]
    header = ex.headers.get(main, [])
    files = [main] + [
        f for f in dict.fromkeys(ex.file_of(ex.decls[i]) for i in body) if f not in (main, "<-D>")
    ]
    title = _title(header, Path(main).stem)

    common_idx: list[int] = []
    prototypes: list[str] = []
    common_knobs: set[str] = set()
    if split:
        files_of = [ex.file_of(d) for d in ex.decls]
        parts = split_common(ex.decls, kept, files_of, main, ex.knob_names)
        common_idx, prototypes, common_knobs = parts.common, parts.prototypes, parts.knobs
    image_idx = [i for i in body if i not in set(common_idx)]

    image = _Lines()
    _preamble(image, header, export_command(main, defines, split), files[1:], split)
    all_knobs = ex.knob_values(knob_names)
    ex.write_knobs([k for k in all_knobs if k.name not in common_knobs], image, main)
    ex.write_body(image_idx, image, {main}, main)
    image_text, image_origins = image.result()

    common_text, common_origins = "", []
    if split and common_idx:
        common = _Lines()
        common.add(f"// Common tab of {main}:")
        common.add(f"// the shared library code it uses ({LICENCE}), from")
        used = ", ".join(dict.fromkeys(ex.file_of(ex.decls[i]) for i in common_idx))
        for line in textwrap.wrap(used, 92):
            common.add("//   " + line)
        ex.write_knobs([k for k in all_knobs if k.name in common_knobs], common, main)
        if prototypes:
            common.blank()
            common.add("// The scene's functions, defined in the Image tab, that the library calls.")
            for p in prototypes:
                common.add(p)
        ex.write_body(common_idx, common, set(), None)
        common_text, common_origins = common.result()
    return Export(
        main, defines, image_text, common_text, all_knobs, files, image_origins, common_origins, title
    )


def export_shader(
    path: str | Path,
    defines: dict[str, str] | list[str] | None = None,
    include_dirs: list[str | Path] | None = None,
    split: bool = False,
) -> Export:
    """Export shader file `path` with `-D` `defines` (see the module docstring)."""
    defines = normalize_defines(defines)
    return export_source(preprocess_file(path, include_dirs, defines), defines, split)


def check_export(export: Export) -> None:
    """Raise ShaderError when glslangValidator refuses the export as a GLSL ES 3.00 fragment
    shader behind the site's prologue, naming the original file:line of each error."""
    from . import glslang

    errors = glslang.validate(export.fragment())
    if errors:
        lines = []
        for line, message in errors:
            org = export.origin(line) if line else None
            lines.append(f"{org or f'export line {line}'}: {message}")
        raise ShaderError(f"{export.command}: glslangValidator refuses the export:\n  " + "\n  ".join(lines))


def write_export(export: Export, output: Path | None, as_json: bool) -> str:
    """The text to write (Image tab, or Shadertoy JSON); written to `output` when given."""
    text = json.dumps(export.to_json(), indent=1) + "\n" if as_json else export.image
    if output is not None:
        write_text_atomic(output, text)
    return text
