"""A declaration-level GLSL parser: split a source into top-level declarations, find what each
defines and references, and keep what `mainImage` reaches.

This is what `raymarch export` needs to drop unused library code, and no more: it does not parse
statements or types. A top-level declaration is a preprocessor line, a function (definition or
prototype), a struct, or a global variable / constant declaration, ending at its `;` or, for a
function body, its closing `}`. Each declaration defines names (a function's name, so overloads
and prototypes share one; a struct's name and declarators; a variable's declarators; a macro's
name) and references every identifier in it that is not a member or swizzle (`.x`). Reachability
over "references a name that another declaration defines" is conservative: a local variable with
a global's name keeps the global, which costs bytes, never correctness.

Run it on text whose conditionals are already resolved (harness.glsl.conditionals), so that every
`#define` left is active and every function body is the one that compiles.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from typing import NamedTuple

# The alternatives are disjoint by their first character, so their order only sets the speed:
# the common kinds first (an export's resolved source is some 60 KB, tokenized for every export).
_TOKEN = re.compile(
    r"(?P<ident>[A-Za-z_]\w*)|(?P<ws>[ \t\r\f\v]+)|(?P<nl>\n)"
    r"|(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?[uUfF]?|0[xX][0-9a-fA-F]+[uU]?)"
    r"|(?P<comment>//[^\n]*|/\*.*?\*/)"
    r"|(?P<directive>#(?:[^\n\\]+|\\\n|\\)*)"
    r"|(?P<punct>.)",
    re.S,
)
_DEFINE = re.compile(r"#\s*define\s+([A-Za-z_]\w*)(\([^)]*\))?(.*)", re.S)
_IDENT = re.compile(r"[A-Za-z_]\w*")

# Type names and keywords of GLSL ES 3.00 that can appear where a declarator could: never
# treated as names a declaration defines.
BUILTIN_TYPES = frozenset(
    "void bool int uint float vec2 vec3 vec4 bvec2 bvec3 bvec4 ivec2 ivec3 ivec4 uvec2 uvec3 uvec4 "
    "mat2 mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 "
    "sampler2D sampler3D samplerCube sampler2DShadow samplerCubeShadow sampler2DArray "
    "sampler2DArrayShadow isampler2D isampler3D isamplerCube isampler2DArray usampler2D "
    "usampler3D usamplerCube usampler2DArray".split()
)
KEYWORDS = frozenset(
    "const uniform in out inout centroid flat smooth invariant layout precision highp mediump lowp "
    "struct if else for while do break continue return discard switch case default true false".split()
)
STORAGE = frozenset({"uniform", "in", "out", "layout", "precision", "invariant"})


class Token(NamedTuple):
    kind: str
    text: str
    start: int  # offset in the source text


@dataclass(frozen=True)
class Decl:
    """One top-level declaration: its text span and what it defines and references. Frozen: the
    split of a text is cached and shared (dataclasses.replace gives a changed copy)."""

    kind: str  # "macro", "directive", "function", "prototype", "struct", "variable", "other"
    start: int  # offset of its first significant character
    end: int  # offset just past it (and past a comment on the same line)
    trivia_start: int  # offset where its leading comments and blank lines begin
    defines: list[str] = field(default_factory=list)
    references: set[str] = field(default_factory=set)
    signature: list[Token] = field(default_factory=list)  # a function's tokens before its body

    @property
    def always_kept(self) -> bool:
        """Declarations that do not define a name but matter: precision, #extension, #pragma."""
        return self.kind in ("directive", "other")


def tokenize(text: str) -> list[Token]:
    return [Token(m.lastgroup or "", m.group(), m.start()) for m in _TOKEN.finditer(text)]


# The same tokens less the spaces within a line, which a declaration's split never looks at:
# each match takes the spaces before its token (a third of an export's tokens are spaces).
_SPACED_TOKEN = re.compile(
    r"[ \t\r\f\v]*+(?:" + _TOKEN.pattern.replace(r"|(?P<ws>[ \t\r\f\v]+)", "") + ")", re.S
)


def _tokens_without_spaces(text: str) -> list[Token]:
    return [
        Token(kind, m.group(kind), m.start(kind))
        for m in _SPACED_TOKEN.finditer(text)
        if (kind := m.lastgroup)
    ]


def _significant(tokens: list[Token]) -> list[Token]:
    return [t for t in tokens if t.kind not in ("ws", "nl", "comment")]


def _references(tokens: list[Token]) -> set[str]:
    refs: set[str] = set()
    prev: Token | None = None
    for tok in _significant(tokens):
        if tok.kind == "ident" and not (prev is not None and prev.text == "."):
            refs.add(tok.text)
        elif tok.kind == "directive":
            refs.update(_IDENT.findall(_strip_comments(tok.text)))
        prev = tok
    return refs - KEYWORDS - BUILTIN_TYPES


def _strip_comments(text: str) -> str:
    return re.sub(r"//[^\n]*|/\*.*?\*/", " ", text, flags=re.S)


def _declarators(sig: list[Token], structs: set[str]) -> list[str]:
    """Names a variable declaration introduces: identifiers at depth 0 followed by = ; , or [
    whose previous token is a type, `]` or `,` (so `float a[2], b = 1.0;` gives a and b)."""
    names: list[str] = []
    depth = 0
    for i, tok in enumerate(sig):
        if tok.text in "([{":
            depth += 1
        elif tok.text in ")]}":
            depth -= 1
        if depth or tok.kind != "ident" or tok.text in KEYWORDS or tok.text in BUILTIN_TYPES:
            continue
        if tok.text in structs and (i + 1 < len(sig) and sig[i + 1].kind == "ident"):
            continue  # `Sphere s` : the struct is the type here
        nxt = sig[i + 1].text if i + 1 < len(sig) else ";"
        prv = sig[i - 1] if i > 0 else None
        if nxt in ("=", ";", ",", "[") and prv is not None and (prv.kind == "ident" or prv.text in "],"):
            names.append(tok.text)
    return names


def _analyse(tokens: list[Token], structs: set[str]) -> tuple[str, list[str], list[Token]]:
    """(kind, names defined, signature tokens) of one declaration's tokens."""
    sig = _significant(tokens)
    first = sig[0]
    if first.kind == "directive":
        m = _DEFINE.match(first.text)
        if m:
            return "macro", [m.group(1)], []
        return "directive", [], []
    texts = [t.text for t in sig]
    if "struct" in texts:
        k = texts.index("struct")
        names = [sig[k + 1].text] if k + 1 < len(sig) and sig[k + 1].kind == "ident" else []
        close = len(texts) - 1 - texts[::-1].index("}") if "}" in texts else len(texts)
        names += [t.text for t in sig[close + 1 :] if t.kind == "ident"]
        return "struct", names, []
    if texts[0] in STORAGE:
        return "other", [], []
    depth = 0
    for i, tok in enumerate(sig):
        if tok.text == "=" and depth == 0:
            break
        if tok.text == "(" and depth == 0:
            if i > 0 and sig[i - 1].kind == "ident" and sig[i - 1].text not in BUILTIN_TYPES:
                body = "{" in texts[i:]
                signature = sig[: texts.index("{")] if body else sig
                return ("function" if body else "prototype"), [sig[i - 1].text], signature
            break
        if tok.text in "([":
            depth += 1
        elif tok.text in ")]":
            depth -= 1
    return "variable", _declarators(sig, structs), []


def split_declarations(text: str) -> list[Decl]:
    """Split `text` (conditionals resolved) into its top-level declarations, in order."""
    return list(_split_declarations(text))


# An export splits the same few texts many times over (a book build: 473 splits of 86 texts).
@functools.lru_cache(maxsize=128)
def _split_declarations(text: str) -> tuple[Decl, ...]:
    tokens = _tokens_without_spaces(text)
    decls: list[Decl] = []
    structs: set[str] = set()
    i = 0
    trivia_start = 0
    while i < len(tokens):
        tok = tokens[i]
        if tok.kind in ("ws", "nl", "comment"):
            i += 1
            continue
        start_index = i
        if tok.kind == "directive":
            i += 1
        else:
            i = _end_of_declaration(tokens, i)
        i = _take_trailing_comment(tokens, i)
        body = tokens[start_index:i]
        kind, names, signature = _analyse(body, structs)
        if kind == "struct":
            structs.update(names[:1])
        end = body[-1].start + len(body[-1].text)
        references = _macro_references(tok.text) if kind == "macro" else _references(body) - set(names)
        decls.append(Decl(kind, tok.start, end, trivia_start, names, references, signature))
        trivia_start = end
    return tuple(decls)


def _macro_references(directive: str) -> set[str]:
    m = _DEFINE.match(_strip_comments(directive))
    if m is None:
        return set()
    params = set(_IDENT.findall(m.group(2) or ""))
    return set(_IDENT.findall(m.group(3))) - params - KEYWORDS - BUILTIN_TYPES


def _end_of_declaration(tokens: list[Token], i: int) -> int:
    """Index just past the declaration starting at token i: its `;` at depth 0, or the `}` that
    closes a function body (a `{` at depth 0 right after a `)`)."""
    depth = 0
    last_significant = ""
    struct_seen = False
    while i < len(tokens):
        tok = tokens[i]
        i += 1
        if tok.kind in ("ws", "nl", "comment", "directive"):
            continue
        if tok.text == "struct":
            struct_seen = True
        if tok.text == "{" and depth == 0 and last_significant == ")" and not struct_seen:
            return _skip_block(tokens, i)
        if tok.text in "([{":
            depth += 1
        elif tok.text in ")]}":
            depth -= 1
        elif tok.text == ";" and depth == 0:
            return i
        last_significant = tok.text
    return i


def _skip_block(tokens: list[Token], i: int) -> int:
    depth = 1
    while i < len(tokens) and depth:
        if tokens[i].text == "{":
            depth += 1
        elif tokens[i].text == "}":
            depth -= 1
        i += 1
    return i


def _take_trailing_comment(tokens: list[Token], i: int) -> int:
    """Include a comment that follows the declaration on the same line."""
    j = i
    while j < len(tokens) and tokens[j].kind == "ws":
        j += 1
    if j < len(tokens) and tokens[j].kind == "comment" and "\n" not in tokens[j].text:
        return j + 1
    return i


def reachable(decls: list[Decl], roots: set[str]) -> set[int]:
    """Indices of the declarations reached from `roots` (names) by references, plus the ones
    that are always kept. Every declaration of a reached name is kept (overloads, prototypes)."""
    by_name: dict[str, list[int]] = {}
    for index, decl in enumerate(decls):
        for name in decl.defines:
            by_name.setdefault(name, []).append(index)
    kept: set[int] = set()
    todo = [i for name in roots for i in by_name.get(name, [])]
    todo += [i for i, d in enumerate(decls) if d.always_kept]
    seen_names = set(roots)
    while todo:
        index = todo.pop()
        if index in kept:
            continue
        kept.add(index)
        for ref in decls[index].references:
            if ref in seen_names:
                continue
            seen_names.add(ref)
            todo.extend(by_name.get(ref, []))
    return kept
