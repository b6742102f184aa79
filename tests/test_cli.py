"""The `raymarch` command: outputs, sequences, exit codes and messages for bad input, Ctrl-C."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from harness.image import read_image
from harness.paths import REPO_ROOT

from .cli_in_process import raymarch_in_process
from .test_render import ENDLESS


def sigint_as_python_expects() -> None:
    """For a child that is sent Ctrl-C: SIGINT at its default, whatever this process inherited (a
    test run started in the background ignores SIGINT, and its children would too)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


DATA = Path(__file__).parent / "data"
CHAPTER1 = REPO_ROOT / "shaders" / "01_canvas_traversal.glsl"


def raymarch(*args: object) -> subprocess.CompletedProcess:
    """A command through main(), in this process (tests/cli_in_process.py)."""
    return raymarch_in_process(*args)


def raymarch_program(*args: object, timeout: float = 120) -> subprocess.CompletedProcess:
    """A command through the `raymarch` program itself, a fresh interpreter."""
    return subprocess.run(
        [sys.executable, "-m", "harness.cli", *map(str, args)],
        capture_output=True, text=True, timeout=timeout, cwd=REPO_ROOT,
    )  # fmt: skip


def test_render_png_and_exr(tmp_path):
    r = raymarch("render", CHAPTER1, "-o", tmp_path / "a.exr", "--size", 32, 18)
    assert r.returncode == 0, r.stderr
    img = read_image(tmp_path / "a.exr")
    assert img.shape == (18, 32, 4)
    assert img[0, 0, :3].tolist() == [0, 0, 0]  # black sky at the top left
    assert img[-1, 16, 0] > 0.3  # lit white ground at the bottom
    assert raymarch("render", CHAPTER1, "-o", tmp_path / "a.png", "--size", 32, 18).returncode == 0
    assert read_image(tmp_path / "a.png").shape == (18, 32, 4)


def test_defines_reach_the_shader(tmp_path):
    r = raymarch("render", CHAPTER1, "-o", tmp_path / "v.exr", "--size", 32, 18, "-D", "VIEW=1")
    assert r.returncode == 0, r.stderr
    assert read_image(tmp_path / "v.exr")[-1, 16, 0] == 1.0  # albedo view: pure white ground


def test_sequence_writes_numbered_frames(tmp_path):
    shader = tmp_path / "t.glsl"
    shader.write_text(
        "void mainImage(out vec4 c, in vec2 f){ c = vec4(iTime, float(iFrame), iTimeDelta, 1.0); }"
    )
    r = raymarch("render", shader, "-o", tmp_path / "f-%04d.exr", "--size", 2, 2, "--frames", 3, "--fps", 4,
                 "--time", 1, "--frame", 5)  # fmt: skip
    assert r.returncode == 0, r.stderr
    values = [read_image(tmp_path / f"f-{i:04d}.exr")[0, 0, :3].tolist() for i in range(3)]
    assert values == [[1.0, 5.0, 0.25], [1.25, 6.0, 0.25], [1.5, 7.0, 0.25]]


@pytest.mark.slow
def test_exit_codes_and_messages(tmp_path):
    out = tmp_path / "x.png"
    cases = [
        (["render", DATA / "missing.glsl", "-o", out], 1, "shader file not found"),
        (["render", DATA / "inc" / "cycle_a.glsl", "-o", out], 1, "include cycle"),
        (["render", DATA / "inc" / "deep_error.glsl", "-o", out], 1, "tests/data/inc/sub/broken.glsl:4:"),
        (["render", CHAPTER1, "-o", out, "--size", 0, 5], 2, "must be at least 1"),
        (["render", CHAPTER1, "-o", out, "--size", -3, 5], 2, "must be at least 1"),
        (["render", CHAPTER1, "-o", out, "--size", 99999, 5], 2, "at most 16384x16384"),
        (["render", CHAPTER1, "-o", tmp_path / "x.jpg"], 2, "use .png or .exr"),
        (["render", CHAPTER1, "-o", out, "--frames", 3], 2, "%04d-style field"),
        (["render", CHAPTER1], 2, "-o/--output"),
        (["frobnicate"], 2, "invalid choice"),
    ]
    nomain = tmp_path / "nomain.glsl"
    nomain.write_text("float f() { return 1.0; }\n")
    cases.append((["render", nomain, "-o", out], 1, "no `void mainImage"))
    for args, code, message in cases:
        r = raymarch(*args)
        assert r.returncode == code, (args, r.returncode, r.stderr)
        assert message in r.stderr, (args, r.stderr)
    assert not out.exists()


@pytest.mark.slow
def test_timeout_exits_1_and_writes_nothing(tmp_path):
    shader = tmp_path / "slow.glsl"
    shader.write_text(ENDLESS)
    r = raymarch_program("render", shader, "-o", tmp_path / "s.png", "--size", 1024, 1024, "--timeout", 2)
    assert r.returncode == 1 and "no result after 2 s" in r.stderr
    assert not (tmp_path / "s.png").exists()


@pytest.mark.slow
def test_ctrl_c_stops_cleanly(tmp_path):
    shader = tmp_path / "slow.glsl"
    shader.write_text(ENDLESS)
    good = tmp_path / "s.png"
    good.write_bytes(b"previous good file")
    cmd = ["render", str(shader), "-o", str(good), "--size", "1024", "1024"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "harness.cli", *cmd],
        cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=sigint_as_python_expects,
    )  # fmt: skip
    # Ready when its render worker runs (then the render is under way, not still starting up): a
    # child process, forked from the CLI or a fresh interpreter.
    deadline = time.monotonic() + 120
    while not (workers := children(proc.pid)):
        assert proc.poll() is None and time.monotonic() < deadline, "the render worker never started"
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    assert good.read_bytes() == b"previous good file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.png", "slow.glsl"]
    deadline = time.monotonic() + 10  # the worker is gone (an orphan would be reaped by init)
    while (alive := [w for w in workers if is_alive(w)]) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert alive == [], "the render worker outlived the CLI"


def children(pid: int) -> list[int]:
    r = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(p) for p in r.stdout.split()]


def is_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


# Sends itself a Ctrl-C in the middle of the CLI's imports (as the first import of a command module
# starts), then starts the program as the `raymarch` script does.
CTRL_C_WHILE_IMPORTING = """
import importlib.abc, os, signal, sys

class Trip(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "harness.cli.bench":
            os.kill(os.getpid(), signal.SIGINT)
        return None

sys.meta_path.insert(0, Trip())
sys.argv = ["raymarch", "render", "x.glsl", "-o", "x.png"]
from harness.cli import main
sys.exit(main())
"""


def test_ctrl_c_while_the_cli_imports_is_one_line_and_exit_130(tmp_path):
    r = subprocess.run([sys.executable, "-c", CTRL_C_WHILE_IMPORTING], cwd=tmp_path, capture_output=True,
                       text=True, timeout=60, env=os.environ | {"PYTHONPATH": str(REPO_ROOT)},
                       preexec_fn=sigint_as_python_expects)  # fmt: skip
    assert r.returncode == 130, r.stderr
    assert r.stderr == "raymarch: interrupted; no partial output was written\n"
    assert list(tmp_path.iterdir()) == []


def test_importing_the_cli_leaves_ctrl_c_to_the_importer():
    r = subprocess.run(
        [sys.executable, "-c", "import signal, harness.cli; print(signal.getsignal(signal.SIGINT).__name__)"],
        capture_output=True, text=True, timeout=60, env=os.environ | {"PYTHONPATH": str(REPO_ROOT)},
        preexec_fn=sigint_as_python_expects,
    )  # fmt: skip
    assert r.stdout.strip() == "default_int_handler", r.stderr


def test_info_prints_the_renderer():
    r = raymarch("info")
    assert r.returncode == 0
    assert (
        "renderer" in r.stdout
        and "max_framebuffer" in r.stdout
        and np.char.isnumeric(r.stdout.split("max_framebuffer")[1].split()[0])
    )


HEAVY = ("numpy", "OpenImageIO", "tqdm", "moderngl", "skimage", "matplotlib")


@pytest.mark.parametrize("argv", [["--help"], ["render", "--help"], ["--version"]])
def test_help_imports_nothing_heavy(argv):
    """Start-up: the command line imports what a command uses, once it knows the command; `--help`
    needs argparse only (a check that holds on any machine, unlike a timing)."""
    probe = (
        "import sys\nfrom harness.cli.main import main\n"
        f"try:\n    main({argv!r})\nexcept SystemExit:\n    pass\n"
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    )
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=REPO_ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]", r.stdout[-300:]


def test_version_names_the_package():
    from importlib.metadata import version

    r = subprocess.run([sys.executable, "-m", "harness.cli", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == f"raymarch {version('raymarch-thesis')}", r.stdout


def test_the_program_flushes_its_output_and_runs_exit_handlers_before_it_leaves(capsys):
    """`raymarch` (`run` in harness/cli/main.py) leaves without tearing the interpreter down (a render's
    start-up is shorter by about 50 ms): the output must still arrive whole through a pipe, the
    exit code must be main()'s, and the exit handlers must have run."""
    from harness.cli.main import main

    assert main(["views", str(CHAPTER1)]) == 0
    expected = capsys.readouterr().out
    buffered = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # as a pipe buffers it

    def program(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [sys.executable, *args], capture_output=True, text=True, cwd=REPO_ROOT, env=buffered
        )

    r = program("-m", "harness.cli", "views", str(CHAPTER1))
    assert (r.returncode, r.stdout) == (0, expected)
    r = program("-m", "harness.cli", "views", str(CHAPTER1.with_name("no-such-shader.glsl")))
    assert r.returncode == 1 and "no-such-shader.glsl" in r.stderr and r.stderr.count("\n") == 1
    probe = (
        "import atexit, sys\nfrom harness.cli.main import run\n"
        "atexit.register(lambda: print('exit handler ran'))\n"
        f"sys.argv = ['raymarch', 'views', {str(CHAPTER1)!r}]\nrun()"
    )
    r = program("-c", probe)
    assert r.returncode == 0 and r.stdout.endswith("exit handler ran\n"), (r.stdout[-200:], r.stderr)


def test_help_names_docs_that_exist():
    from harness.cli.main import docs_epilog
    from harness.paths import DOCS_DIR

    text = docs_epilog()
    named = [w for w in text.split() if w.endswith(".md")]
    assert str(DOCS_DIR) in text and len(named) == 4
    assert [n for n in named if not (DOCS_DIR / n).is_file()] == []


def test_figures_only_merges_into_the_index_and_its_commands_run(tmp_path):
    import html
    import re
    import shlex

    from harness.chapters.figures import render_figures

    out = tmp_path / "figs"
    render_figures(out, only=["fig-08"], quiet=True)
    render_figures(out, only=["fig-06"], quiet=True)
    page = (out / "index.html").read_text()
    shown = re.findall(r'<figure id="([^"]+)"', page)
    assert any(n.startswith("fig-08") for n in shown) and any(n.startswith("fig-06") for n in shown), shown
    commands = [html.unescape(c) for c in re.findall(r"<code>(raymarch render [^<]*)</code>", page)]
    fig08 = next(c for c in commands if "fig-08" in c)
    assert f"-o {out}/fig-08" in fig08, fig08
    argv = shlex.split(fig08)[1:]
    argv[argv.index("-o") + 1] = str(tmp_path / "pasted.png")
    argv[argv.index("--size") + 1 : argv.index("--size") + 3] = ["32", "18"]
    r = raymarch(*argv, "-q")
    assert r.returncode == 0 and (tmp_path / "pasted.png").is_file(), r.stderr


@pytest.mark.slow
def test_render_watch_rerenders_on_every_save(tmp_path):
    shader = tmp_path / "w.glsl"
    shader.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(1.0, 0.0, 0.0, 1.0); }\n")
    out = tmp_path / "w.png"
    proc = subprocess.Popen(
        [sys.executable, "-m", "harness.cli", "render", str(shader), "-o", str(out), "--size", "8", "8",
         "--watch"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=REPO_ROOT,
        preexec_fn=sigint_as_python_expects,
    )  # fmt: skip

    def wait_for(check, what: str) -> None:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            if check():
                return
            time.sleep(0.2)
        proc.kill()
        raise AssertionError(f"{what}: {proc.stdout.read() if proc.stdout else ''}")

    def red() -> float | None:
        try:
            return float(read_image(out)[4, 4, 0])
        except Exception:
            return None

    try:
        wait_for(lambda: red() == 1.0, "first render")
        time.sleep(0.5)
        shader.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(0.0, 1.0, 0.0, 1.0); }\n")
        wait_for(lambda: red() == 0.0, "re-render after a save")
        shader.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(nope); }\n")
        time.sleep(3)
        assert proc.poll() is None  # a compile error is printed, and the watch goes on
        shader.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(1.0, 0.0, 0.0, 1.0); }\n")
        wait_for(lambda: red() == 1.0, "re-render after the fix")
    finally:
        proc.send_signal(signal.SIGINT)
        output, _ = proc.communicate(timeout=30)
    assert proc.returncode == 0, output
    assert "w.glsl:1:" in output and "undeclared" in output and "Traceback" not in output, output


def test_channel_options_give_a_single_file_its_textures(tmp_path):
    from harness.image import write_image

    texture = np.zeros((2, 2, 4), np.float32)  # row 0 is the image's top: red on top, blue below
    texture[0, :, 0] = 1.0
    texture[1, :, 2] = 1.0
    texture[..., 3] = 1.0
    write_image(tmp_path / "t.png", texture)
    shader = tmp_path / "tex.glsl"
    shader.write_text(
        "void mainImage(out vec4 c, in vec2 f) {\n"
        "    vec4 t = texelFetch(iChannel1, ivec2(0, 0), 0);\n"
        "    c = vec4(t.r, iChannelResolution[1].x / 10.0, t.b, 1.0);\n}\n"
    )
    tex = str(tmp_path / "t.png")

    def render(*options: str) -> subprocess.CompletedProcess:
        return raymarch("render", shader, "-o", tmp_path / "o.exr", "--size", 2, 2, "-q", *options)

    assert render("--channel1", tex).returncode == 0
    flipped = read_image(tmp_path / "o.exr")[1, 0]  # the site flips textures: texel row 0 is the bottom
    assert tuple(flipped[:3]) == pytest.approx((0.0, 0.2, 1.0))
    assert render("--channel1", f"{tex},vflip=false,filter=nearest,wrap=repeat").returncode == 0
    assert tuple(read_image(tmp_path / "o.exr")[1, 0, :3]) == pytest.approx((1.0, 0.2, 0.0))
    r = render("--channel1", f"{tex},wrap=sideways")
    assert r.returncode == 2 and "wrap" in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_serve_tells_the_terminal_of_a_compile_error(tmp_path, capsys):
    from harness.defines import NO_DEFINES
    from harness.web.serve import build

    shader = tmp_path / "s.glsl"
    shader.write_text("void mainImage(out vec4 c, in vec2 f) {\n    c = vec4(nope);\n}\n")
    result, _ = build(shader, NO_DEFINES, [], 1)
    assert result.error == "" and result.code  # the page still gets the code (WebGL says it there)
    assert f"{shader}:2: 'nope' : undeclared identifier" in result.compile_log, result.compile_log
    shader.write_text("void mainImage(out vec4 c, in vec2 f) { c = vec4(1.0); }\n")
    assert build(shader, NO_DEFINES, [], 2)[0].compile_log == ""
