"""`raymarch export`: one view of a chapter as a self-contained Shadertoy shader.

The steps, each in its own module:
  harness.preprocess   inline the `#include`s, put the `-D` defines first
  harness.glsl.conditionals  evaluate the `#if` blocks (VIEW, EFFECT_*, MARCHER, ...) for those defines,
                       keeping macros unexpanded and noting the knobs (`#ifndef X / #define X v`)
  harness.glsl.decls   split into top-level declarations and keep what `mainImage` reaches
  this module          choose what to write and in which tab: each kept declaration under the
                       header comment of the file it came from; for `--json`, the library's part
                       in a Common pass (harness.export.common_tab) and the chapter in the Image
  harness.export.writing  the preamble, the knobs in force at the top (still guarded, so `-D`
                       can override them), the glslang check.
  harness.export.from_graph  the road in (the shader's pass graph) and out (tab text or JSON).

Harness-only code stays out: `MARCH_STATS` blocks are inactive unless asked for, and macros that
expand to nothing (instrumentation hooks such as `SHADE_COUNT_EVALUATIONS(n)`) are removed with
their uses.
"""

from __future__ import annotations

import bisect
import re
import textwrap
from dataclasses import replace
from pathlib import Path

from ..defines import Defines
from ..errors import ShaderError
from ..glsl.conditionals import Knob, Macro, Resolved, resolve_conditionals
from ..glsl.decls import Decl, reachable, split_declarations
from ..preprocess import Origin, Source
from .common_tab import split_common
from .model import Export, KnobValue, export_command
from .writing import LICENCE, Lines, file_headers, preamble, title_of, write_knobs


class _Exporter:
    def __init__(self, source: Source, resolved: Resolved, defines: Defines):
        self.source, self.resolved, self.defines = source, resolved, defines
        self.text = resolved.text
        self.decls = split_declarations(self.text)
        self.line_starts = [0]
        for line in resolved.lines[:-1]:
            self.line_starts.append(self.line_starts[-1] + len(line) + 1)
        self.headers = file_headers(source)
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
        keep = reachable([self.without_hooks(d) for d in self.decls], {"mainImage"})
        if not any("mainImage" in d.defines for d in self.decls):
            raise ShaderError(f"{self.source.main_path}: no mainImage to export")
        return sorted(i for i in keep if not (set(self.decls[i].defines) & self.null_macros))

    def without_hooks(self, decl: Decl) -> Decl:
        """The declaration as it reads once the null macros' calls are gone: a name that only a
        hook's arguments read (`MARCH_INSPECT_BEGIN(MARCHER_SPHERE, s)`) is not reached through it."""
        text = self.text[decl.start : decl.end]
        stripped = self.strip_null_macros(text)
        if stripped == text or decl.kind == "macro":
            return decl
        refs = {r for d in split_declarations(stripped) for r in d.references} - set(decl.defines)
        return replace(decl, references=refs)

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
    def decl_lines(self, decl: Decl, out: Lines) -> None:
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
            code = remove_calls(code, name)
        return code

    def write_body(self, indices: list[int], out: Lines, headed: set[str], first_file: str | None) -> None:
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


def remove_calls(code: str, name: str) -> str:
    """Remove every `name(...)` (balanced parentheses) and a `;` right after it."""
    if name not in code:  # most lines name no hook: skip the scan (a third of a book build's exports)
        return code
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


def export_source(source: Source, defines: Defines, split: bool = False) -> Export:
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
    title = title_of(header, Path(main).stem)

    common_idx: list[int] = []
    prototypes: list[str] = []
    common_knobs: set[str] = set()
    if split:
        files_of = [ex.file_of(d) for d in ex.decls]
        parts = split_common(ex.decls, kept, files_of, main, ex.knob_names)
        common_idx, prototypes, common_knobs = parts.common, parts.prototypes, parts.knobs
    image_idx = [i for i in body if i not in set(common_idx)]

    image = Lines()
    preamble(image, header, export_command(main, defines, split), files[1:], split)
    all_knobs = ex.knob_values(knob_names)
    write_knobs([k for k in all_knobs if k.name not in common_knobs], image, main)
    ex.write_body(image_idx, image, {main}, main)
    image_text, image_origins = image.result()

    common_text, common_origins = "", list[Origin | None]()
    if split and common_idx:
        common = Lines()
        common.add(f"// Common tab of {main}:")
        common.add(f"// the shared library code it uses ({LICENCE}), from")
        used = ", ".join(dict.fromkeys(ex.file_of(ex.decls[i]) for i in common_idx))
        for line in textwrap.wrap(used, 92):
            common.add("//   " + line)
        write_knobs([k for k in all_knobs if k.name in common_knobs], common, main)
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
