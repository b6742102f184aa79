"""One style across common/: the include guard of every file is COMMON_<FILE>_GLSL, and every
function (and function-like macro) has a `use:` line with its signature in the comment above it,
as LYGIA's headers do, so the library's reference can be generated from the comments.

A `use:` line gives one signature, or several at once with LYGIA's alternatives: every `<a|b|c>`
in a line has the same number of choices and the i-th choices go together, so
`// use: <vec2|vec3> opTranslate(<vec2|vec3> p, <vec2|vec3> t)` stands for the vec2 and the vec3
overloads. A definition is documented by the nearest comment block (lines starting with `//` at
column 0) above it; every `use:` signature must name a definition of the file, so a renamed or
re-typed function cannot leave a stale line behind.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from harness.paths import REPO_ROOT

COMMON = REPO_ROOT / "common"
FILES = sorted(COMMON.glob("*.glsl"))
# Harness instrumentation hooks (expand to nothing outside MARCH_STATS and RAY_INSPECT; the export
# drops them).
INTERNAL_MACROS = {
    "SHADE_COUNT_EVALUATIONS",
    "MARCH_INSPECT_BEGIN",
    "MARCH_INSPECT_SAMPLE",
    "MARCH_INSPECT_END",
    "MARCH_INSPECT_MARCHER",
    "VOLUME_INSPECT_BEGIN",
    "VOLUME_INSPECT_PART",
    "VOLUME_INSPECT_STEPS",
    "VOLUME_INSPECT_STEP",
    "VOLUME_INSPECT_EMPTY",
    "VOLUME_INSPECT_STOPPED",
    "VOLUME_INSPECT_FINISH",
}

FUNCTION = re.compile(r"^([A-Za-z_]\w*)\s+([A-Za-z_]\w*)\s*\(([^)]*)\)\s*\{")
MACRO = re.compile(r"^#\s*define\s+([A-Za-z_]\w*)\(([^)]*)\)")
USE = re.compile(r"^//\s*use:\s*(.+?)\s*$")
CHOICE = re.compile(r"<([^<>]+)>")


def normal(signature: str) -> str:
    """A signature as tokens: `float  f( vec3 p,float r )` -> `float f ( vec3 p , float r )`."""
    return " ".join(re.findall(r"\w+|[^\w\s]", signature))


def expand(use: str) -> list[str]:
    """The signatures one `use:` line stands for (the i-th choice of every <...> together)."""
    groups = [g.split("|") for g in CHOICE.findall(use)]
    if not groups:
        return [normal(use)]
    counts = {len(g) for g in groups}
    assert len(counts) == 1, f"`use: {use}`: every <...> needs the same number of choices"
    signatures = []
    for k in range(counts.pop()):
        choices = iter([g[k] for g in groups])
        signatures.append(normal(CHOICE.sub(lambda _m, c=choices: next(c), use)))
    return signatures


def definitions(text: str) -> list[tuple[int, str, str, set[str]]]:
    """(line number, name, signature, the signatures its doc block's `use:` lines give) of every
    function definition and function-like macro, in order."""
    found = []
    doc: set[str] = set()
    in_block = False
    for number, line in enumerate(text.split("\n"), 1):
        if line.startswith("//"):
            if not in_block:
                doc = set()
            in_block = True
            m = USE.match(line)
            if m:
                doc.update(expand(m.group(1)))
            continue
        in_block = False
        m = FUNCTION.match(line)
        if m:
            ret, name, params = m.groups()
            found.append((number, name, normal(f"{ret} {name}({params})"), doc))
        m = MACRO.match(line)
        if m and m.group(1) not in INTERNAL_MACROS:
            found.append((number, m.group(1), normal(f"{m.group(1)}({m.group(2)})"), doc))
    return found


def use_signatures(text: str) -> list[str]:
    return [s for line in text.split("\n") if (m := USE.match(line)) for s in expand(m.group(1))]


@pytest.mark.parametrize("path", FILES, ids=[f.name for f in FILES])
def test_include_guard_is_named_after_the_file(path: Path) -> None:
    guard = f"COMMON_{path.stem.upper()}_GLSL"
    text = path.read_text(encoding="utf-8")
    directives = [line.strip() for line in text.split("\n") if line.startswith("#")]
    assert directives[:2] == [f"#ifndef {guard}", f"#define {guard}"], f"{path.name}: guard is not {guard}"
    assert text.rstrip().split("\n")[-1] == f"#endif // {guard}"


@pytest.mark.parametrize("path", FILES, ids=[f.name for f in FILES])
def test_every_function_has_a_use_line_with_its_signature(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    defs = definitions(text)
    assert defs, f"{path.name} defines nothing"
    missing = [f"line {n}: {sig}" for n, _, sig, doc in defs if sig not in doc]
    assert not missing, f"{path.name}: no matching `use:` line in the comment above:\n  " + "\n  ".join(
        missing
    )
    actual = {sig for _, _, sig, _ in defs}
    stale = [s for s in use_signatures(text) if s not in actual]
    assert not stale, f"{path.name}: `use:` lines that match no definition: {stale}"


def test_the_checker_reads_what_it_should() -> None:
    """The parsing itself: alternatives expand in parallel, comment blocks reset, a stale
    parameter name is told apart from the real one."""
    assert expand("<vec2|vec3> f(<vec2|vec3> p, float s)") == [
        "vec2 f ( vec2 p , float s )",
        "vec3 f ( vec3 p , float s )",
    ]
    text = "// use: float a(vec3 p)\nfloat a(vec3 p) { return 0.0; }\n// other\nfloat b(vec3 q) {\n}\n"
    (_, _, sa, da), (_, _, sb, db) = definitions(text)
    assert sa in da and sb not in db
    assert normal("float a(vec3 q)") not in da
