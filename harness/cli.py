"""`raymarch`: a thin command line over the harness's functions.

Exit codes: 0 done; 1 shader, compile or render error (message names file:line); 2 bad usage;
130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import HarnessError, UsageError
from .render import FrameSettings
from .worker import DEFAULT_TIMEOUT


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own exit code for bad usage is 2 already
        self.print_usage(sys.stderr)
        self.exit(2, f"raymarch: error: {message}\n")


def _add_shader_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "-D",
        dest="defines",
        action="append",
        default=[],
        metavar="NAME[=VALUE]",
        help="define a macro before the shader (repeatable)",
    )
    p.add_argument(
        "-I",
        dest="include_dirs",
        action="append",
        default=[],
        metavar="DIR",
        help="extra folder to search for #include files (repeatable)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=DEFAULT_TIMEOUT,
        metavar="S",
        help=f"abandon a render after S seconds (default {DEFAULT_TIMEOUT:g})",
    )


def _add_frame_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", nargs=2, type=int, default=[640, 360], metavar=("W", "H"))
    p.add_argument("--time", type=float, default=0.0, help="iTime in seconds")
    p.add_argument("--frame", type=int, default=0, help="iFrame")
    p.add_argument(
        "--mouse",
        nargs=4,
        type=float,
        default=[0, 0, 0, 0],
        metavar=("X", "Y", "Z", "W"),
        help="iMouse in pixels",
    )
    p.add_argument("--ssaa", type=int, default=1, metavar="N", help="render N times larger, average down")


def _add_effect_options(p: argparse.ArgumentParser) -> None:
    on_help = "turn a declared effect on: -D EFFECT_NAME=1 (shadows, ao, fog, ...; repeatable)"
    p.add_argument("--effect", dest="effects_on", action="append", default=[], metavar="NAME", help=on_help)
    off_help = "turn an effect off: -D EFFECT_NAME=0 (repeatable)"
    p.add_argument(
        "--no-effect", dest="effects_off", action="append", default=[], metavar="NAME", help=off_help
    )


def _frame_settings(args) -> FrameSettings:
    return FrameSettings(
        width=args.size[0],
        height=args.size[1],
        time=args.time,
        frame=args.frame,
        mouse=tuple(args.mouse),
        ssaa=args.ssaa,
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="raymarch", description="Render and check the ray-marching shader collection.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    r = sub.add_parser("render", help="render a Shadertoy Image shader to PNG or EXR")
    r.add_argument("shader", type=Path)
    r.add_argument(
        "-o",
        "--output",
        required=True,
        type=Path,
        help="output .png (8-bit, as the site shows it) or .exr (raw float32); "
        "with --frames, a name with a %%04d-style field",
    )
    _add_frame_options(r)
    r.add_argument("--frames", type=int, default=1, metavar="N", help="render N frames of a sequence")
    r.add_argument("--fps", type=float, default=30.0, metavar="F", help="frame rate of a sequence")
    _add_shader_options(r)
    _add_effect_options(r)

    sub.add_parser("info", help="print the renderer, GL version and limits")

    f = sub.add_parser("figures", help="render every figure of the thesis and an index page")
    f.add_argument("-o", "--output", type=Path, default=Path("out/figures"), metavar="DIR")
    f.add_argument(
        "--only",
        action="append",
        default=[],
        metavar="NAME",
        help="render only figures whose name contains NAME (repeatable)",
    )

    c = sub.add_parser("check", help="count NaN/Inf and step-cap rays at awkward sizes and times")
    c.add_argument("shaders", nargs="+", type=Path, metavar="SHADER")
    c.add_argument(
        "--sizes", default=None, metavar="WxH,...", help="default 1x1,7x3,33x17,640x4,4x480,320x180"
    )
    c.add_argument("--times", default=None, metavar="T,...", help="iTime values, default 0,1e3,1e5")
    c.add_argument("--json", type=Path, default=None, metavar="FILE", help="also write the rows as JSON")
    _add_shader_options(c)

    x = sub.add_parser("export", help="one self-contained Shadertoy Image tab (or --json with a Common tab)")
    x.add_argument("shader", type=Path)
    x.add_argument("-o", "--output", type=Path, default=None, help="write here (default: print)")
    x.add_argument(
        "--json", action="store_true", help="Shadertoy's JSON format, the library in a Common pass"
    )
    x.add_argument("--no-check", action="store_true", help="skip the glslangValidator GLSL ES 3.00 check")
    _add_shader_options(x)
    _add_effect_options(x)

    e = sub.add_parser("effects", help="cost and image change of each effect a shader declares")
    e.add_argument(
        "shader", type=Path, nargs="?", help="default: every manifest figure that declares effects"
    )
    e.add_argument("--size", nargs=2, type=int, default=[160, 90], metavar=("W", "H"))
    e.add_argument("--time", type=float, default=0.0, help="iTime in seconds (with SHADER)")
    e.add_argument("--repeats", type=int, default=5, metavar="N", help="draws per timing (median)")
    e.add_argument(
        "--only", action="append", default=[], metavar="NAME", help="manifest figures matching NAME"
    )
    _add_shader_options(e)

    g = sub.add_parser("gallery", help="a static page with every figure's export running live in WebGL2")
    g.add_argument("-o", "--output", type=Path, default=Path("out/gallery"), metavar="DIR")
    g.add_argument("--size", nargs=2, type=int, default=None, metavar=("W", "H"), help="default: golden size")
    g.add_argument("--only", action="append", default=[], metavar="NAME", help="figures matching NAME")

    b = sub.add_parser("bench-harness", help="time the harness itself against the draw (and wgpu-shadertoy)")
    b.add_argument("--repeats", type=int, default=7)
    b.add_argument("--size", nargs=2, type=int, default=[640, 360], metavar=("W", "H"))
    b.add_argument("-o", "--output", type=Path, default=Path("out/bench-harness"), metavar="DIR")

    m = sub.add_parser("bench", help="accuracy against cost for every marcher and the clouds (report, plots)")
    m.add_argument("--quick", action="store_true", help="fewer settings at smaller sizes (a few minutes)")
    m.add_argument("-o", "--output", type=Path, default=Path("out/bench"), metavar="DIR")
    m.add_argument("--scene", action="append", default=[], metavar="NAME", help="one scene (repeatable)")
    m.add_argument("--repeats", type=int, default=6, metavar="N", help="draws per timing, 1st a warm-up")
    m.add_argument("--docs", action="store_true", help="also update docs/bench.md and docs/img/bench-*.png")
    return parser


def _cmd_render(args) -> int:
    from .cli_export import apply_effect_options
    from .cli_render import render_command

    apply_effect_options(args)
    return render_command(args, _frame_settings(args))


def _cmd_info(args) -> int:
    from .session import Session

    with Session() as s:
        for key, value in s.info().items():
            print(f"{key:18} {value}")
    return 0


def _cmd_figures(args) -> int:
    from .figures import render_figures

    render_figures(args.output, only=args.only)
    return 0


def _cmd_check(args) -> int:
    import json

    from .check import (
        DEFAULT_SIZES,
        DEFAULT_TIMES,
        check_shader,
        format_rows,
        parse_sizes,
        parse_times,
        rows_as_dicts,
    )
    from .files import write_text_atomic
    from .session import Session

    sizes = parse_sizes(args.sizes) if args.sizes else DEFAULT_SIZES
    times = parse_times(args.times) if args.times else DEFAULT_TIMES
    rows = []
    with Session(timeout=args.timeout) as session:
        for shader in args.shaders:
            rows += check_shader(session, shader, sizes, times, args.defines)
    print(format_rows(rows))
    if args.json:
        write_text_atomic(args.json, json.dumps(rows_as_dicts(rows), indent=2))
    bad = [r for r in rows if not r.ok]
    if bad:
        print(f"raymarch check: {len(bad)} of {len(rows)} renders have NaN or Inf pixels", file=sys.stderr)
        return 1
    print(f"{len(rows)} renders, no NaN or Inf")
    return 0


def _cmd_export(args) -> int:
    from .cli_export import export_command

    return export_command(args)


def _cmd_effects(args) -> int:
    from .cli_export import effects_command

    return effects_command(args)


def _cmd_gallery(args) -> int:
    from .cli_export import gallery_command

    return gallery_command(args)


def _cmd_bench_harness(args) -> int:
    from .bench_harness import run_bench_harness

    run_bench_harness(args.output, tuple(args.size), args.repeats)
    return 0


def _cmd_bench(args) -> int:
    from .bench import run_bench

    if args.repeats < 2:
        raise UsageError(f"--repeats {args.repeats}: must be 2 or more (the first draw is a warm-up)")
    bench = run_bench(args.output, quick=args.quick, scenes=args.scene, repeats=args.repeats, docs=args.docs)
    print(f"{len(bench.results)} settings in {bench.seconds:.0f} s: {args.output}/report.md")
    return 0


COMMANDS = {
    "render": _cmd_render,
    "info": _cmd_info,
    "figures": _cmd_figures,
    "check": _cmd_check,
    "export": _cmd_export,
    "effects": _cmd_effects,
    "gallery": _cmd_gallery,
    "bench-harness": _cmd_bench_harness,
    "bench": _cmd_bench,
}


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except UsageError as exc:
        print(f"raymarch: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except HarnessError as exc:
        print(f"raymarch: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("raymarch: interrupted; no partial output was written", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
