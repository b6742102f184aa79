"""`raymarch bench` (accuracy against cost: compute the run, then write its report) and the
measurements beside it: `raymarch bench-harness` (the harness's own cost), `bench-displacement`
(chapter 06's safe steps), `bench-clouds` (chapter 07's one-frame levers), `bench-prepass` (the
cone prepass), `bench-peer-multipass` (real multipass shaders against wgpu-shadertoy) and
`bench-peer-end-to-end` (real shaders rendered as whole processes, against wgpu-shadertoy)."""

from __future__ import annotations

from pathlib import Path

from ..errors import UsageError
from ..paths import docs_dir
from .options import add_verbosity_options


def bench_harness_command(args) -> int:
    from ..bench.peer import run_bench_harness
    from ..files import ensure_folder

    ensure_folder(args.output)
    run_bench_harness(args.output, tuple(args.size), args.repeats)
    return 0


# Each command checks its options before it imports the study (seconds of imports): a mistake is
# told at once.


def bench_command(args) -> int:
    if args.repeats < 2:
        raise UsageError(f"--repeats {args.repeats}: must be 2 or more (the first draw is a warm-up)")
    from ..files import ensure_folder

    ensure_folder(args.output)
    if args.docs:
        docs_dir()  # refuse before the run, not after it, outside a clone
    from ..bench.model import BenchRun
    from ..bench.report import write_outputs
    from ..bench.study import run_bench, select_scenes

    if args.stored:  # no run: the report (and docs) from the scenes stored under --output
        if args.scene or args.quick:
            raise UsageError("--stored runs no scene: it takes neither --scene nor --quick")
        from ..bench.scenes import SCENE_BY_NAME
        from ..bench.store import scene_file

        # the files only: write_outputs loads them (each load preprocesses its shader for the hash)
        if not any(scene_file(args.output, n).is_file() for n in SCENE_BY_NAME):
            where = f"{args.output}/scenes"
            raise UsageError(f"--stored: no scene is stored in {where}; run `raymarch bench` first")
        bench = BenchRun(False, "", args.repeats, [])
    else:
        select_scenes(args.scene)  # an unknown name is told before anything runs
    if args.docs:
        _check_docs_cover_every_scene(args.output, running=None if args.stored else args.scene)
    if not args.stored:
        bench = run_bench(quick=args.quick, scenes=args.scene, repeats=args.repeats, progress=not args.quiet)
    write_outputs(bench, args.output, docs=args.docs)
    if not args.quiet and not args.stored:
        print(f"{len(bench.results)} settings in {bench.seconds:.0f} s: {args.output}/report.md")
    return 0


def _check_docs_cover_every_scene(output, running: list[str] | None) -> None:
    """docs/bench.md's block is written from every stored scene: refuse, before a run, a --docs that
    would drop a scene because this results folder (a fresh clone's, say) has no file for it.
    `running`: the scenes about to run ([] for all of them), None when none runs (--stored)."""
    from ..bench.scenes import SCENE_BY_NAME
    from ..bench.store import scene_file

    ran = [] if running is None else running or list(SCENE_BY_NAME)
    missing = [n for n in SCENE_BY_NAME if n not in ran and not scene_file(output, n).is_file()]
    if missing:
        names = " ".join(f"--scene {n}" for n in missing)
        raise UsageError(
            f"--docs: docs/bench.md covers every scene, and {', '.join(missing)} "
            f"{'has' if len(missing) == 1 else 'have'} no stored results in {output}/scenes; "
            f"run them too ({names}), or leave out --docs"
        )


def bench_displacement_command(args) -> int:
    if args.rounds < 1 or args.global_rounds < 1:
        raise UsageError("--rounds and --global-rounds: 1 or more")
    from ..bench.displacement import run

    print(run(tuple(args.size), args.rounds, args.global_rounds))
    return 0


def bench_prepass_command(args) -> int:
    from ..bench.prepass import SCENES, run

    unknown = [n for n in args.scene if n not in SCENES]
    if unknown:
        raise UsageError(f"--scene {unknown[0]!r}: not one of {', '.join(repr(n) for n in SCENES)}")
    run(args.scene)
    return 0


def bench_peer_multipass_command(args) -> int:
    if args.frame < 0 or min(args.size) < 1:
        raise UsageError(f"--frame {args.frame} --size {args.size[0]} {args.size[1]}: frame >= 0, sizes >= 1")
    from ..bench.peer_multipass import run

    print(run(args.frame, (args.size[0], args.size[1]), args.only, args.output))
    return 0


def bench_peer_end_to_end_command(args) -> int:
    if args.rounds < 1:
        raise UsageError(f"--rounds {args.rounds}: must be 1 or more")
    from ..bench.peer_end_to_end import run

    print(run(args.rounds, args.before, args.output), end="")
    return 0


def bench_clouds_command(args) -> int:
    if args.figure is not None and not args.figure.parent.is_dir():
        raise UsageError(f"--figure {args.figure}: the folder {args.figure.parent} does not exist")
    from ..bench.cloud_levers import run

    print(run(args.figure))
    return 0


def register(sub) -> None:
    b = sub.add_parser("bench-harness", help="time the harness itself against the draw (and wgpu-shadertoy)")
    b.add_argument("--repeats", type=int, default=7, metavar="N", help="draws per timing (median)")
    b.add_argument("--size", nargs=2, type=int, default=[640, 360], metavar=("W", "H"), help="render size")
    b.add_argument(
        "-o", "--output", type=Path, default=Path("out/bench-harness"), metavar="DIR", help="results folder"
    )
    b.set_defaults(func=bench_harness_command)

    d = sub.add_parser(
        "bench-displacement", help="chapter 06's safe steps: draw time, steps, holes, depth error (a table)"
    )
    d.add_argument("--size", nargs=2, type=int, default=[1280, 720], metavar=("W", "H"), help="render size")
    d.add_argument("--rounds", type=int, default=5, metavar="N", help="interleaved timed draws of each step")
    d.add_argument("--global-rounds", type=int, default=1, metavar="N", help="timed draws of the global step")
    d.set_defaults(func=bench_displacement_command)

    c = sub.add_parser("bench-clouds", help="chapter 07's one-frame levers at 64 steps: RMSE and time")
    c.add_argument("--figure", type=Path, default=None, metavar="PNG", help="also plot the step distribution")
    c.set_defaults(func=bench_clouds_command)

    p = sub.add_parser(
        "bench-prepass", help="the cone-marching prepass against the single-pass march (a table)"
    )
    p.add_argument("--scene", action="append", default=[], metavar="NAME", help="one scene (repeatable)")
    p.set_defaults(func=bench_prepass_command)

    q = sub.add_parser(
        "bench-peer-multipass", help="real multipass shaders here and in wgpu-shadertoy (a table)"
    )
    q.add_argument(
        "--frame", type=int, default=30, metavar="N", help="the frame rendered (0..N run in order)"
    )
    q.add_argument("--size", nargs=2, type=int, default=[160, 90], metavar=("W", "H"), help="render size")
    q.add_argument("--only", action="append", default=[], metavar="NAME", help="one shader (repeatable)")
    q.add_argument(
        "-o", "--output", type=Path, default=None, metavar="FILE", help="also write the table here"
    )
    q.set_defaults(func=bench_peer_multipass_command)

    e = sub.add_parser(
        "bench-peer-end-to-end",
        help="nine real shaders rendered twice at 640x360, one process each, here and in wgpu-shadertoy",
    )
    e.add_argument("--rounds", type=int, default=2, metavar="N", help="renders of each shader by each tool")
    e.add_argument(
        "--before", type=Path, default=None, metavar="DIR", help="also time another source folder's harness"
    )
    e.add_argument(
        "-o", "--output", type=Path, default=None, metavar="FILE", help="also write the table here"
    )
    e.set_defaults(func=bench_peer_end_to_end_command)

    m = sub.add_parser("bench", help="accuracy against cost for every marcher and the clouds (report, plots)")
    m.add_argument("--quick", action="store_true", help="fewer settings at smaller sizes (a few minutes)")
    m.add_argument(
        "-o", "--output", type=Path, default=Path("out/bench"), metavar="DIR", help="results folder"
    )
    m.add_argument("--scene", action="append", default=[], metavar="NAME", help="one scene (repeatable)")
    m.add_argument("--repeats", type=int, default=6, metavar="N", help="draws per timing, 1st a warm-up")
    m.add_argument("--docs", action="store_true", help="also update docs/bench.md and docs/img/bench-*.png")
    m.add_argument(
        "--stored", action="store_true", help="run nothing: write the report from the scenes stored in DIR"
    )
    add_verbosity_options(m)
    m.set_defaults(func=bench_command)
