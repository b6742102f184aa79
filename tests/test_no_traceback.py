"""Every subcommand meets bad input and unwritable outputs with one line and exit 1 or 2, never a
Python traceback: a catalogue run through main() in-process (a few of its cases through the real
command line too), and the failures a subprocess cannot stage (a full disk, a broken image, a
browser that will not start)."""

from __future__ import annotations

import errno
import os
import stat
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from harness import files
from harness.cli.main import main
from harness.errors import HarnessError
from harness.image import read_image
from harness.paths import REPO_ROOT

CH01 = "shaders/01_canvas_traversal.glsl"
CH02 = "shaders/02_sphere_tracing.glsl"
SMALL = ["--size", "8", "8"]


def _catalogue() -> list[tuple[str, list[str], int, str]]:
    """(id, arguments with {tmp} for the test's folder, exit code, text the message contains)."""
    blocked = "{tmp}/a-file/out"  # a folder path below a regular file: mkdir must fail
    return [
        (
            "render-blocked-folder",
            ["render", CH01, "-o", f"{blocked}/x.png", *SMALL],
            1,
            "is a file, not a folder",
        ),
        (
            "render-into-proc",
            ["render", CH01, "-o", "/proc/no-such/x.png", *SMALL],
            1,
            "cannot create the folder",
        ),
        ("render-onto-folder", ["render", CH01, "-o", "{tmp}/dir.png", *SMALL], 1, "it is a folder"),
        ("render-bad-type", ["render", CH01, "-o", "{tmp}/x.jpg", *SMALL], 2, "unknown output type"),
        ("render-no-field", ["render", CH01, "-o", "{tmp}/x.png", "--frames", "2", *SMALL], 2, "%04d"),
        ("render-missing-shader", ["render", "{tmp}/none.glsl", "-o", "{tmp}/x.png"], 1, "not found"),
        ("render-binary-shader", ["render", "{tmp}/binary.glsl", "-o", "{tmp}/x.png"], 1, "not UTF-8"),
        ("render-folder-shader", ["render", "{tmp}", "-o", "{tmp}/x.png"], 1, "it is a folder"),
        (
            "render-compile-error",
            ["render", "{tmp}/broken.glsl", "-o", "{tmp}/x.png", *SMALL],
            1,
            "broken.glsl:1",
        ),
        ("render-size-zero", ["render", CH01, "-o", "{tmp}/x.png", "--size", "0", "4"], 2, "at least 1"),
        ("render-time-nan", ["render", CH01, "-o", "{tmp}/x.png", "--time", "nan"], 2, "not a finite number"),
        (
            "render-channel-wrap",
            ["render", CH01, "-o", "{tmp}/x.png", "--channel0", "{tmp}/dir.png,wrap=sideways"],
            2,
            "wrap",
        ),
        (
            "render-missing-include-dir",
            ["render", CH01, "-o", "{tmp}/x.png", "-I", "{tmp}/nope"],
            2,
            "no such folder",
        ),
        (
            "render-bad-define",
            ["render", CH01, "-o", "{tmp}/x.png", "-D", "1X=2"],
            2,
            "not a valid macro name",
        ),
        ("render-bad-view", ["render", CH02, "-o", "{tmp}/x.png", "-D", "VIEW=abc"], 2, "VIEW 7"),
        (
            "render-bad-option",
            ["render", CH01, "-o", "{tmp}/x.png", "--size", "x", "2"],
            2,
            "invalid int value",
        ),
        (
            "export-blocked",
            ["export", CH01, "-o", f"{blocked}/x.glsl", "--no-check"],
            1,
            "is a file, not a folder",
        ),
        (
            "export-json-blocked",
            ["export", CH01, "--json", "-o", f"{blocked}/x.json", "--no-check"],
            1,
            "not a folder",
        ),
        ("export-onto-folder", ["export", CH01, "-o", "{tmp}", "--no-check"], 1, "it is a folder"),
        ("export-onto-device", ["export", CH01, "-o", "/dev/full", "--no-check"], 1, "not a regular file"),
        ("export-missing", ["export", "{tmp}/none.glsl"], 1, "not found"),
        ("figures-blocked", ["figures", "-o", blocked, "--only", "fig-06"], 1, "is a file, not a folder"),
        ("figures-only-nothing", ["figures", "-o", "{tmp}/f", "--only", "no-such-figure"], 2, "no figure"),
        ("gallery-blocked", ["gallery", "-o", blocked, "--only", "fig-06"], 1, "is a file, not a folder"),
        ("gallery-only-nothing", ["gallery", "-o", "{tmp}/g", "--only", "no-such-figure"], 2, "no figure"),
        ("book-blocked", ["book", "-o", blocked, "--size", "8", "8"], 1, "is a file, not a folder"),
        ("book-size-zero", ["book", "-o", "{tmp}/b", "--size", "0", "8"], 2, "must be positive"),
        (
            "check-json-blocked",
            ["check", CH01, "--json", f"{blocked}/c.json", "--sizes", "2x2"],
            1,
            "not a folder",
        ),
        ("check-bad-sizes", ["check", CH01, "--sizes", "big"], 2, "big"),
        ("check-missing", ["check", "{tmp}/none.glsl"], 1, "not found"),
        ("effects-only-nothing", ["effects", "--only", "no-such-figure"], 2, "no figure"),
        ("effects-repeats", ["effects", CH01, "--repeats", "0"], 2, "--repeats"),
        (
            "effects-unguarded",
            ["effects", "{tmp}/unguarded.glsl", *SMALL, "--repeats", "1"],
            1,
            "effect-off variant",
        ),
        ("bench-blocked", ["bench", "-o", blocked, "--quick"], 1, "is a file, not a folder"),
        ("serve-missing", ["serve", "{tmp}/none.glsl", "--port", "0"], 1, "not found"),
        ("serve-size-zero", ["serve", CH01, "--size", "0", "4", "--port", "0"], 2, "must be positive"),
        ("bench-repeats", ["bench", "--repeats", "1"], 2, "--repeats"),
        ("bench-harness-blocked", ["bench-harness", "-o", blocked], 1, "is a file, not a folder"),
        ("bench-displacement-rounds", ["bench-displacement", "--rounds", "0"], 2, "--rounds"),
        ("bench-clouds-no-folder", ["bench-clouds", "--figure", "{tmp}/none/steps.png"], 2, "does not exist"),
        ("bench-prepass-scene", ["bench-prepass", "--scene", "nope"], 2, "not one of"),
        ("bench-peer-multipass-frame", ["bench-peer-multipass", "--frame", "-1"], 2, "frame >= 0"),
        ("bench-peer-end-to-end-rounds", ["bench-peer-end-to-end", "--rounds", "0"], 2, "--rounds"),
        ("views-missing", ["views", "{tmp}/none.glsl"], 1, "not found"),
        ("inspect-no-march", ["inspect", CH01, "--pixel", "2", "2", *SMALL], 1, "does not march"),
        ("inspect-off-canvas", ["inspect", CH02, "--pixel", "9", "2", *SMALL], 2, "outside the 8x8"),
        ("inspect-missing", ["inspect", "{tmp}/none.glsl", "--pixel", "0", "0"], 1, "not found"),
        ("views-binary", ["views", "{tmp}/binary.glsl"], 1, "not UTF-8"),
        ("new-bad-name", ["new", "../x"], 2, "name"),
        ("docs-extra-argument", ["docs", "extra"], 2, "unrecognized arguments"),
        ("fidelity-unknown-shader", ["fidelity", "--only", "no-such-id"], 2, "not in the corpus"),
        ("no-command", [], 2, "required"),
    ]


UNGUARDED = """#ifndef EFFECT_SHADOWS
#define EFFECT_SHADOWS 1
#endif
#include "common/sdf3d.glsl"
float map(vec3 p) { return min(sdSphere(p, 1.0), p.y + 1.0); }
#include "common/march.glsl"
#include "common/shade.glsl"
void mainImage(out vec4 c, in vec2 f) {
    c = vec4(softShadow(vec3(0.0), vec3(0.0, 1.0, 0.0), 0.01, 9.0, 8.0));
}
"""


@pytest.fixture(scope="module")
def staged(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("catalogue")
    (tmp / "a-file").write_text("a regular file where a folder is expected")
    (tmp / "dir.png").mkdir()
    (tmp / "binary.glsl").write_bytes(b"\xff\xfe\x00 not text")
    (tmp / "broken.glsl").write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(nothing); }\n")
    (tmp / "unguarded.glsl").write_text(UNGUARDED)
    return tmp


def _argv(case, staged: Path) -> list[str]:
    return [a.replace("{tmp}", str(staged)) for a in case[1]]


def _check_outcome(case, code: int, stdout: str, stderr: str) -> None:
    _, _, expected, text = case
    output = stdout + stderr
    assert "Traceback" not in output, output
    assert code == expected, output
    assert text in stderr, stderr
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)  # a device is never replaced by an output


@pytest.mark.slow
@pytest.mark.parametrize("case", _catalogue(), ids=lambda c: c[0])
def test_catalogue_one_line_and_exit_code(staged, case, capfd, monkeypatch):
    """In-process, through main() as the `raymarch` program calls it (an interpreter's start per
    case cost most of this catalogue's time); what reaches the file descriptors, a render
    worker's included, is what is checked. The real program runs a few of them below."""
    monkeypatch.chdir(REPO_ROOT)
    try:
        code = main(_argv(case, staged))
    except SystemExit as exc:  # argparse's exit for bad usage, as the program would exit
        code = exc.code if isinstance(exc.code, int) else 1
    captured = capfd.readouterr()
    _check_outcome(case, code, captured.out, captured.err)


# Through a real `python -m harness.cli`: a usage error, a missing file, a compile error (which
# goes through the render worker), and no command at all.
THROUGH_THE_PROGRAM = ["render-bad-option", "export-missing", "render-compile-error", "no-command"]


@pytest.mark.slow
@pytest.mark.parametrize("case", [c for c in _catalogue() if c[0] in THROUGH_THE_PROGRAM], ids=lambda c: c[0])
def test_catalogue_through_the_real_command_line(staged, case):
    r = subprocess.run(
        [sys.executable, "-m", "harness.cli", *_argv(case, staged)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=120,
    )
    _check_outcome(case, r.returncode, r.stdout, r.stderr)


def test_every_subcommand_is_in_the_catalogue():
    from harness.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    tested = {args[0] for _, args, _, _ in _catalogue() if args}
    assert set(sub.choices) - {"info", "list"} <= tested


def test_a_full_disk_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    def full(tmp: str, path: Path) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files, "publish", full)
    out = tmp_path / "chick.glsl"
    assert main(["export", "shaders/08_chick.glsl", "-o", str(out), "--no-check"]) == 1
    err = capsys.readouterr().err
    assert err.strip() == f"raymarch: cannot write {out}: No space left on device; nothing was written"
    assert list(tmp_path.iterdir()) == []  # no partial file, no temporary left behind


def test_an_unexpected_error_is_one_line_with_the_debug_hint(monkeypatch, capsys):
    import harness.cli.views as views

    def boom(args):
        raise ValueError("something no module expected")

    monkeypatch.setattr(views, "views_command", boom)  # register() reads it when main() builds the parser
    monkeypatch.delenv("RAYMARCH_DEBUG", raising=False)
    assert main(["views", CH01]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "RAYMARCH_DEBUG=1" in err and "ValueError" in err


def test_a_broken_image_and_a_browser_that_will_not_start(tmp_path, monkeypatch):
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"\x89PNG\r\n\x1a\n truncated")
    with pytest.raises(HarnessError, match="broken.png: cannot read"):
        read_image(broken)
    import harness.web.browser as browser

    monkeypatch.setattr(browser, "CHROMIUM", "/bin/false")
    # In a thread of its own: the run's browser fixture may hold this worker's thread's Playwright.
    with (
        ThreadPoolExecutor(1) as thread,
        pytest.raises(HarnessError, match=r"headless Chromium \(/bin/false\) did not start"),
    ):
        thread.submit(browser.Browser).result()


def test_help_of_every_command_shows_its_defaults():
    from harness.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name, parser in sub.choices.items():
        text = " ".join(parser.format_help().split())
        for action in parser._actions:
            d = action.default
            if action.option_strings and d not in (None, [], "==SUPPRESS==") and d is not False:
                shown = " ".join(map(str, d)) if isinstance(d, list) else str(d)
                explicit = "default" in (action.help or "")  # e.g. --timeout: "(default 60)"
                assert explicit or f"default: {shown}" in text, (name, action.dest)
