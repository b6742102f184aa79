"""The instrumented program of the ray inspector: the shader compiled with `-D RAY_INSPECT` and a
`main()` that runs one pixel's `mainImage` in every fragment of a strip.

common/march.glsl, under RAY_INSPECT, lets the pixel's first march keep one evaluation of `map`
(the one whose index the fragment set in `rayInspectIndex`) and the march's settings and end.
This main() numbers the canvas's fragments row by row from the bottom left, slot = y * W + x:
slots 0-2 write the header (end, settings, step settings), slot 3 + k writes evaluation
RAY_INSPECT_FIRST + k. Fragments past RAY_INSPECT_SLOTS write zeros without running the shader.
Every working fragment marches the same ray and keeps one of its numbers; one render reads a
whole march, and a march longer than a page is read in further pages (RAY_INSPECT_FIRST).

The inspected pixel is RAY_INSPECT_X, RAY_INSPECT_Y (fragCoord, row 0 at the bottom, as on
the site) and the page's first evaluation RAY_INSPECT_FIRST; without those defines, the uniforms
`rayInspectPixel` and `rayInspectFirst`, which a page sets per click without recompiling.
"""

from __future__ import annotations

from ..errors import ShaderError
from ..preprocess import Source
from ..shadertoy import PROLOGUE, Program, check_main_image

DEFINE = "RAY_INSPECT"
HEADER = ("rayInspectEnd", "rayInspectSettings", "rayInspectSteps")  # common/march.glsl's record
HEADER_SLOTS = len(HEADER)
DEFAULT_SLOTS = HEADER_SLOTS + 1024  # a page: the header and 1024 evaluations


def strip_footer(index: str, header: tuple[str, ...], sample: str) -> str:
    """The strip's main(): it runs the inspected pixel's mainImage in every fragment of a strip of
    RAY_INSPECT_SLOTS; slot k < len(header) writes header[k], and every later slot sets the
    recorder's `index` to keep one sample (rayInspectFirst on) and writes `sample`."""
    outputs = "\n                        : ".join(f"slot == {k} ? {value}" for k, value in enumerate(header))
    return f"""
#ifndef RAY_INSPECT_SLOTS
#define RAY_INSPECT_SLOTS {DEFAULT_SLOTS}
#endif
#ifdef RAY_INSPECT_X
const vec2 rayInspectPixel = vec2(float(RAY_INSPECT_X), float(RAY_INSPECT_Y));
const int rayInspectFirst = RAY_INSPECT_FIRST;
#else
uniform vec2 rayInspectPixel;
uniform int rayInspectFirst;
#endif
void main( void )
{{
    int slot = int(gl_FragCoord.y) * int(iResolution.x) + int(gl_FragCoord.x);
    shadertoy_out_color = vec4(0.0);
    if (slot >= RAY_INSPECT_SLOTS) return;
    {index} = rayInspectFirst + slot - {len(header)};
    vec4 color = vec4(0.0, 0.0, 0.0, 1.0);
    mainImage( color, floor(rayInspectPixel) + 0.5 );
    shadertoy_out_color = {outputs} : {sample};
}}
"""


FOOTER = strip_footer("rayInspectIndex", HEADER, "rayInspectSample")
# Names only a recording march declares: common/march.glsl's marchers, common/volume.glsl's view march.
SURFACE_RECORD = "rayInspectSample"
VOLUME_RECORD = "volumeInspectSample"


def recorded_kind(text: str) -> str:
    """What a text preprocessed or exported with RAY_INSPECT records: "surface" (the marchers of
    common/march.glsl), "volume" (common/volume.glsl's view march), or "" (nothing)."""
    if SURFACE_RECORD in text:
        return "surface"
    return "volume" if VOLUME_RECORD in text else ""


def inspectable(source: Source) -> bool:
    """Whether the shader marches with a common/march.glsl that records under RAY_INSPECT."""
    return recorded_kind(source.text) == "surface"


def inspect_defines(pixel: tuple[int, int], first: int, slots: int) -> dict[str, str]:
    x, y = pixel
    return {
        DEFINE: "1",
        "RAY_INSPECT_X": str(int(x)),
        "RAY_INSPECT_Y": str(int(y)),
        "RAY_INSPECT_FIRST": str(int(first)),
        "RAY_INSPECT_SLOTS": str(int(slots)),
    }


def inspect_program(source: Source, footer: str = FOOTER) -> Program:
    """The site's prologue, the shader (preprocessed with the defines above) and the strip's
    main() (`footer`: this one for a surface march, harness.inspect.volume's for a volume march).
    Refuses, with one line, a shader whose marches the library does not record."""
    check_main_image(source)
    if footer == FOOTER and not inspectable(source):
        raise ShaderError(
            f"{source.main_path}: nothing to inspect: the shader does not march with the library's "
            'marchers (#include "common/march.glsl" and call march(), sphereTrace(), ...) or '
            "common/volume.glsl's instrumented view march (chapter 07)"
        )
    first = PROLOGUE.count("\n") + 1
    return Program(PROLOGUE + source.text + "\n" + footer, source, first)
