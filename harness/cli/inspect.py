"""`raymarch inspect SHADER --pixel X Y`: one pixel's march, step by step, as the shader ran it
(harness.inspect)."""

from __future__ import annotations

import json
from pathlib import Path

from .options import add_shader_options, finite_float
from .views import warn_defines

PIXEL_HELP = (
    "the pixel, as fragCoord: X from the left, Y from the BOTTOM (row 0 at the bottom, as on "
    "Shadertoy); the saved PNG's row R (row 0 at the top) is Y = H - 1 - R"
)


def inspect_command(args) -> int:
    from ..render import FrameSettings
    from ..session import Session

    warn_defines(args, args.shader)
    from ..inspect import inspect_ray
    from ..inspect.volume import VolumeInspection  # numpy and the graph: not at the CLI's start

    settings = FrameSettings(width=args.size[0], height=args.size[1], time=args.time, frame=args.frame)
    with Session(timeout=args.timeout) as session:
        pixel = (args.pixel[0], args.pixel[1])
        result = inspect_ray(session, args.shader, pixel, settings, args.defines, args.include_dirs)
    if args.output is not None:
        if isinstance(result, VolumeInspection):
            from ..inspect.volume_plot import plot_volume_inspection

            plot_volume_inspection(result, args.output)
        else:
            from ..inspect.plot import plot_inspection

            plot_inspection(result, args.output)
    if args.json:
        print(json.dumps(result.to_json(), indent=1))
    else:
        print(_summary(result))
        if args.output is not None:
            print(args.output)
    return 0


def _summary(r) -> str:
    from ..inspect.volume import VolumeInspection

    if isinstance(r, VolumeInspection):
        return _volume_summary(r)
    lines = [
        f"{r.shader}: pixel ({r.pixel[0]}, {r.pixel[1]}) of {r.size[0]}x{r.size[1]} (PNG row {r.png_row}), "
        f"{r.marcher} marcher: {r.end} at t = {r.t:.9g} after {len(r.steps)} steps, "
        f"{r.evaluations} evaluations ({r.marches} march{'es' if r.marches != 1 else ''} in the pixel)",
        f"{'k':>5} {'t':>14} {'d':>14} {'threshold':>12}  test",
    ]
    for k, s in enumerate(r.steps + r.bisection):
        lines.append(f"{k:5} {s.t:14.9g} {s.d:14.9g} {s.threshold:12.4g}  {s.test}")
    return "\n".join(lines)


def _volume_summary(r) -> str:
    where = "" if r.pass_name == "Image" else f", {r.pass_name}'s march"
    lines = [
        f"{r.shader}: pixel ({r.pixel[0]}, {r.pixel[1]}) of {r.size[0]}x{r.size[1]} "
        f"(PNG row {r.png_row}){where}, volume march: {r.end} at t = {r.t:.9g} after {r.step_count} "
        f"steps, transmittance {r.transmittance:.6g}, "
        f"{r.evaluations} density evaluations ({r.light_taps} light taps, {r.coarse_samples} coarse)",
        f"{'k':>5} {'kind':>7} {'i':>4} {'t':>12} {'dt':>12} {'sigma_t':>12} {'T after':>12}",
    ]
    for k, s in enumerate(r.steps):
        numbers = f"{s.t:12.7g} {s.dt:12.6g} {s.sigma_t:12.6g} {s.transmittance:12.6g}"
        lines.append(f"{k:5} {s.kind:>7} {s.index:4} {numbers}")
    return "\n".join(lines)


def register(sub) -> None:
    p = sub.add_parser("inspect", help="one pixel's march step by step (t, d, the test that ended it)")
    p.add_argument("shader", type=Path)
    p.add_argument("--pixel", nargs=2, type=int, required=True, metavar=("X", "Y"), help=PIXEL_HELP)
    p.add_argument(
        "--size", nargs=2, type=int, default=[640, 360], metavar=("W", "H"), help="the canvas the pixel is in"
    )
    p.add_argument("--time", type=finite_float, default=0.0, help="iTime in seconds")
    p.add_argument("--frame", type=int, default=0, help="iFrame")
    p.add_argument("--json", action="store_true", help="print the march as JSON (docs/inspect.md)")
    p.add_argument(
        "-o", "--output", type=Path, help="draw the march to this image (matplotlib: .png, .svg, .pdf)"
    )
    add_shader_options(p)
    p.set_defaults(func=inspect_command)
