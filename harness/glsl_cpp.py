"""Resolving a GLSL source's `#if` blocks for given defines, without expanding macros in the code.

`raymarch export` needs the code one view of a shader compiles, with its knobs still readable as
`#define`s. A full preprocessor (`glslangValidator -E`, `cpp`) expands every macro and so turns
`CLOUD_STEPS` into `64`; this module only evaluates the conditionals (`#if`, `#ifdef`, `#ifndef`,
`#elif`, `#else`, `#endif`) as the GLSL ES 3.00 preprocessor would, keeps the active lines
(`#define` and `#undef` included) and drops the rest, each line keeping its origin.

It follows GLSL ES 3.00 section 3.4 as glslang implements it: integer expressions with C's
operators and precedence (but no `?:`, which section 3.4 leaves out), `defined X` / `defined(X)`,
object-like macros expanded inside `#if`, and an error for an identifier that is not a macro
(the ES profile refuses it; a `&&` or `||` whose left side decides the result does not evaluate
its right side, so the convention `#if defined(EFFECT_X) && EFFECT_X` is fine).

It also records the shader's knobs: each `#ifndef X` / `#define X value` / `#endif` block (the
project's style for a tweakable default), whether or not the block was taken.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .errors import ShaderError
from .preprocess import Origin, Source

_DIRECTIVE = re.compile(r"^\s*#\s*(\w*)\s*(.*)$", re.S)
_MACRO_HEAD = re.compile(r"^([A-Za-z_]\w*)(\([^)]*\))?\s*(.*)$", re.S)
_EXPR_TOKEN = re.compile(
    r"\s*(?:(?P<num>0[xX][0-9a-fA-F]+[uU]?|\d+[uU]?)|(?P<id>[A-Za-z_]\w*)"
    r"|(?P<op><<|>>|<=|>=|==|!=|&&|\|\||[-+*/%<>&|^!~()?:]))"
)
_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


@dataclass
class Macro:
    name: str
    body: str  # replacement text, comments removed
    params: list[str] | None = None  # None for an object-like macro
    origin: Origin | None = None


@dataclass
class Knob:
    """A guarded default: `#ifndef NAME` / `#define NAME default` / `#endif`."""

    name: str
    default: str
    origin: Origin  # the `#define` line
    comment: list[str] = field(default_factory=list)  # comment lines just above the `#ifndef`
    comment_origins: list[Origin] = field(default_factory=list)
    trailing: str = ""  # the `// ...` comment on the `#define` line itself, if any


@dataclass
class Resolved:
    """The active lines of a source after its conditionals are evaluated."""

    lines: list[str]
    origins: list[Origin]
    macros: dict[str, Macro]  # defined at the end of the source
    knobs: dict[str, Knob]  # in first-seen order
    defined_twice: set[str]  # macros defined more than once on the active path
    switches: set[str] = field(default_factory=set)  # macros an evaluated #if/#ifdef read

    @property
    def text(self) -> str:
        return "\n".join(self.lines)


def strip_comments(text: str) -> str:
    return _COMMENTS.sub(" ", text)


def parse_macro(rest: str, origin: Origin | None = None) -> Macro:
    """The text after `#define` into a Macro (a function-like macro has `(` right after its name)."""
    m = _MACRO_HEAD.match(strip_comments(rest).strip())
    if not m:
        raise ShaderError(f"{origin}: malformed #define {rest.strip()!r}")
    params = None
    if m.group(2) is not None:
        params = [p.strip() for p in m.group(2)[1:-1].split(",") if p.strip()]
    return Macro(m.group(1), m.group(3).strip(), params, origin)


class _Expression:
    """An `#if` expression: tokens after macro expansion, evaluated with C semantics."""

    _BINARY = [
        ("||",),
        ("&&",),
        ("|",),
        ("^",),
        ("&",),
        ("==", "!="),
        ("<", ">", "<=", ">="),
        ("<<", ">>"),
        ("+", "-"),
        ("*", "/", "%"),
    ]

    def __init__(self, tokens: list[tuple[str, object]], where: Origin, text: str):
        self.tokens, self.pos, self.where, self.text = tokens, 0, where, text

    def fail(self, message: str) -> ShaderError:
        return ShaderError(f"{self.where}: #if {self.text.strip()}: {message}")

    def peek(self) -> tuple[str, object] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self, op: str | None = None) -> tuple[str, object]:
        tok = self.peek()
        if tok is None or (op is not None and tok != ("op", op)):
            raise self.fail(f"expected {op!r}" if op else "unexpected end of expression")
        self.pos += 1
        return tok

    # Each parse_* returns a thunk, so that && and || evaluate only the operand they need.
    def parse(self):
        if ("op", "?") in self.tokens or ("op", ":") in self.tokens:
            raise self.fail("GLSL ES 3.00 (section 3.4) has no ?: in #if")
        node = self.parse_binary(0)
        if self.peek() is not None:
            raise self.fail(f"unexpected {self.peek()[1]!r}")
        return node

    def parse_binary(self, level: int):
        if level == len(self._BINARY):
            return self.parse_unary()
        left = self.parse_binary(level + 1)
        while (tok := self.peek()) is not None and tok[0] == "op" and tok[1] in self._BINARY[level]:
            self.take()
            right = self.parse_binary(level + 1)
            left = self._combine(str(tok[1]), left, right)
        return left

    def _combine(self, op: str, a, b):
        def divide(x: int, y: int, mod: bool) -> int:
            if y == 0:
                raise self.fail("division by zero")
            q = abs(x) // abs(y) * (1 if (x < 0) == (y < 0) else -1)  # C truncates towards zero
            return x - q * y if mod else q

        table = {
            "||": lambda: int(bool(a()) or bool(b())),
            "&&": lambda: int(bool(a()) and bool(b())),
            "|": lambda: a() | b(),
            "^": lambda: a() ^ b(),
            "&": lambda: a() & b(),
            "==": lambda: int(a() == b()),
            "!=": lambda: int(a() != b()),
            "<": lambda: int(a() < b()),
            ">": lambda: int(a() > b()),
            "<=": lambda: int(a() <= b()),
            ">=": lambda: int(a() >= b()),
            "<<": lambda: a() << b(),
            ">>": lambda: a() >> b(),
            "+": lambda: a() + b(),
            "-": lambda: a() - b(),
            "*": lambda: a() * b(),
            "/": lambda: divide(a(), b(), False),
            "%": lambda: divide(a(), b(), True),
        }
        return table[op]

    def parse_unary(self):
        tok = self.take()
        if tok[0] == "op" and tok[1] in ("+", "-", "!", "~"):
            inner = self.parse_unary()
            ops = {
                "+": lambda: inner(),
                "-": lambda: -inner(),
                "!": lambda: int(not inner()),
                "~": lambda: ~inner(),
            }
            return ops[str(tok[1])]
        if tok == ("op", "("):
            inner = self.parse_binary(0)
            self.take(")")
            return inner
        if tok[0] == "num":
            value = int(tok[1])
            return lambda: value
        if tok[0] == "undefined":
            name = tok[1]

            def undefined() -> int:
                raise self.fail(
                    f"{name} is not a defined macro (GLSL ES refuses undefined names in #if; "
                    f"write `defined({name}) && {name}` or define it)"
                )

            return undefined
        raise self.fail(f"unexpected {tok[1]!r}")


class _Resolver:
    def __init__(self, source: Source):
        self.source = source
        self.macros: dict[str, Macro] = {}
        self.knobs: dict[str, Knob] = {}
        self.defined_twice: set[str] = set()
        self.switches: set[str] = set()
        self.lines: list[str] = []
        self.origins: list[Origin] = []
        self.physical = source.text.split("\n")

    # -- #if expressions -----------------------------------------------------------------------
    def expand(
        self, text: str, where: Origin, seen: frozenset[str] = frozenset()
    ) -> list[tuple[str, object]]:
        out: list[tuple[str, object]] = []
        pos = 0
        text = strip_comments(text)
        raw: list[tuple[str, str]] = []
        while pos < len(text.rstrip()):
            m = _EXPR_TOKEN.match(text, pos)
            if not m:
                raise ShaderError(f"{where}: #if {text.strip()}: cannot read {text[pos:].strip()!r}")
            pos = m.end()
            kind = m.lastgroup
            raw.append((kind, m.group(kind)))
        i = 0
        while i < len(raw):
            kind, value = raw[i]
            if kind == "id" and value == "defined":
                name, i = self._defined_operand(raw, i + 1, where, text)
                self.switches.add(name)
                out.append(("num", int(name in self.macros)))
                continue
            if kind == "id":
                self.switches.add(value)
                macro = self.macros.get(value)
                if macro is None or value in seen:
                    out.append(("undefined", value))
                elif macro.params is not None:
                    raise ShaderError(f"{where}: #if {text.strip()}: function-like macro {value} in #if")
                else:
                    out.extend(self.expand(macro.body, where, seen | {value}))
            elif kind == "num":
                out.append(("num", _int_literal(value)))
            else:
                out.append(("op", value))
            i += 1
        return out

    @staticmethod
    def _defined_operand(raw, i, where, text) -> tuple[str, int]:
        if i < len(raw) and raw[i] == ("op", "("):
            if i + 2 < len(raw) and raw[i + 1][0] == "id" and raw[i + 2] == ("op", ")"):
                return raw[i + 1][1], i + 3
        elif i < len(raw) and raw[i][0] == "id":
            return raw[i][1], i + 1
        raise ShaderError(f"{where}: #if {text.strip()}: `defined` needs a macro name")

    def evaluate(self, text: str, where: Origin) -> bool:
        tokens = self.expand(text, where)
        if not tokens:
            raise ShaderError(f"{where}: #if with no expression")
        return bool(_Expression(tokens, where, text).parse()())

    # -- lines ---------------------------------------------------------------------------------
    def logical_lines(self) -> list[tuple[list[int], str, bool]]:
        """(indices of physical lines, joined text, is a directive), joining `\\` continuations."""
        physical = self.physical
        out: list[tuple[list[int], str, bool]] = []
        in_comment = False
        i = 0
        while i < len(physical):
            starts_in_comment = in_comment
            idx = [i]
            text = physical[i]
            is_directive = not starts_in_comment and text.lstrip().startswith("#")
            while is_directive and text.endswith("\\") and i + 1 < len(physical):
                i += 1
                idx.append(i)
                text = text[:-1] + "\n" + physical[i]
            for j in idx:
                in_comment = _ends_in_block_comment(physical[j], in_comment)
            out.append((idx, text, is_directive))
            i += 1
        return out

    def knob_at(self, logical, k: int) -> Knob | None:
        """If logical line k is the `#ifndef X` of an `#ifndef X / #define X v / #endif` block."""
        name = _directive_arg(logical[k][1], "ifndef")
        if name is None:
            return None
        found: list[tuple[int, str]] = []
        j = k + 1
        while j < len(logical) and len(found) < 2:
            idx, text, is_dir = logical[j]
            if is_dir:
                found.append((j, text))
            elif strip_comments(text).strip():
                return None
            j += 1
        if len(found) < 2 or _directive_arg(found[1][1], "endif", any_arg=True) is None:
            return None
        m = _DIRECTIVE.match(found[0][1])
        if not m or m.group(1) != "define":
            return None
        origin = self.source.line_map[logical[found[0][0]][0][0]]
        macro = parse_macro(m.group(2), origin)
        if macro.name != name or not macro.body:
            return None  # an include guard defines its name empty
        comment: list[str] = []
        comment_origins: list[Origin] = []
        c = k - 1
        while c >= 0 and not logical[c][2] and logical[c][1].strip().startswith("//"):
            comment.insert(0, logical[c][1].strip())
            comment_origins.insert(0, self.source.line_map[logical[c][0][0]])
            c -= 1
        define_text = found[0][1]
        trailing = define_text[define_text.index("//") :].strip() if "//" in define_text else ""
        return Knob(name, macro.body, origin, comment, comment_origins, trailing)

    def run(self) -> Resolved:
        logical = self.logical_lines()
        stack: list[list] = []  # [parent_active, active, taken, seen_else, origin]
        active = True
        for k, (idx, text, is_directive) in enumerate(logical):
            where = self.source.line_map[idx[0]]
            if not is_directive:
                if active:
                    self._emit(idx)
                continue
            m = _DIRECTIVE.match(text)
            name, rest = m.group(1), m.group(2)
            if name in ("if", "ifdef", "ifndef"):
                if name == "ifndef" and (knob := self.knob_at(logical, k)) and knob.name not in self.knobs:
                    self.knobs[knob.name] = knob
                cond = False
                if active:
                    if name == "if":
                        cond = self.evaluate(rest, where)
                    else:
                        macro = _directive_arg(text, name)
                        if macro is None:
                            raise ShaderError(f"{where}: #{name} needs one macro name")
                        cond = (macro in self.macros) == (name == "ifdef")
                        if not _guards_itself(logical, k, macro):
                            self.switches.add(macro)
                stack.append([active, active and cond, cond, False, where])
                active = active and cond
            elif name in ("elif", "else"):
                if not stack or stack[-1][3]:
                    raise ShaderError(f"{where}: #{name} without a matching #if")
                frame = stack[-1]
                cond = False
                if frame[0] and not frame[2]:
                    cond = True if name == "else" else self.evaluate(rest, where)
                frame[1] = frame[0] and not frame[2] and cond
                frame[2] = frame[2] or cond
                frame[3] = name == "else"
                active = frame[1]
            elif name == "endif":
                if not stack:
                    raise ShaderError(f"{where}: #endif without a matching #if")
                active = stack.pop()[0]
            elif not active:
                continue
            elif name == "define":
                macro = parse_macro(rest, where)
                if macro.name in self.macros:
                    self.defined_twice.add(macro.name)
                self.macros[macro.name] = macro
                self._emit(idx)
            elif name == "undef":
                self.macros.pop(strip_comments(rest).strip(), None)
                self.defined_twice.add(strip_comments(rest).strip())
                self._emit(idx)
            elif name == "error":
                raise ShaderError(f"{where}: #error {strip_comments(rest).strip()}")
            else:  # pragma, extension, version, line, or an empty `#`
                self._emit(idx)
        if stack:
            raise ShaderError(f"{stack[-1][4]}: #if without a matching #endif")
        return Resolved(self.lines, self.origins, self.macros, self.knobs, self.defined_twice, self.switches)

    def _emit(self, idx: list[int]) -> None:
        for j in idx:
            self.lines.append(self.physical[j])
            self.origins.append(self.source.line_map[j])


def _ends_in_block_comment(line: str, in_comment: bool) -> bool:
    """Whether a `/* ... */` comment is still open at the end of `line`."""
    i = 0
    while i < len(line):
        if in_comment:
            end = line.find("*/", i)
            if end < 0:
                return True
            in_comment, i = False, end + 2
        else:
            slash = line.find("/", i)
            if slash < 0 or slash + 1 >= len(line):
                return False
            nxt = line[slash + 1]
            if nxt == "/":
                return False
            if nxt == "*":
                in_comment, i = True, slash + 2
            else:
                i = slash + 1
    return in_comment


def _guards_itself(logical, k: int, name: str) -> bool:
    """Whether the directive after logical line k is `#define name`: an include guard or a knob's
    default, not a switch that selects code."""
    for _, text, is_directive in logical[k + 1 :]:
        if is_directive:
            m = _DIRECTIVE.match(text)
            return bool(m and m.group(1) == "define" and parse_macro(m.group(2)).name == name)
        if strip_comments(text).strip():
            return False
    return False


def _int_literal(text: str) -> int:
    """A GLSL integer literal: decimal, 0x hexadecimal or 0 octal, with an optional u suffix."""
    digits = text.rstrip("uU")
    if digits[:2].lower() == "0x":
        return int(digits, 16)
    return int(digits, 8) if len(digits) > 1 and digits.startswith("0") else int(digits)


def _directive_arg(text: str, directive: str, any_arg: bool = False) -> str | None:
    m = _DIRECTIVE.match(text)
    if not m or m.group(1) != directive:
        return None
    arg = strip_comments(m.group(2)).strip()
    if any_arg:
        return arg
    return arg if re.fullmatch(r"[A-Za-z_]\w*", arg) else None


def resolve_conditionals(source: Source) -> Resolved:
    """Evaluate `source`'s conditionals with the macros it defines (its `-D` lines included)."""
    return _Resolver(source).run()
