"""The Shadertoy contract: prologue, uniforms, main() wrapper, and shaders written for the site."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from harness.errors import ShaderError
from harness.render import FrameSettings
from harness.session import load_program
from harness.shadertoy import FOOTER, PROLOGUE

DATA = Path(__file__).parent / "data"


def _pcg_like(x: np.ndarray) -> np.ndarray:
    x = x.astype(np.uint32)
    with np.errstate(over="ignore"):
        x ^= x >> np.uint32(16)
        x *= np.uint32(0x7FEB352D)
        x ^= x >> np.uint32(15)
        x *= np.uint32(0x846CA68B)
        x ^= x >> np.uint32(16)
    return x


def test_prologue_matches_the_site():
    assert PROLOGUE.startswith("#version 300 es\n")
    for decl in [
        "precision highp float;",
        "precision highp int;",
        "precision mediump sampler3D;",
        "#define HW_PERFORMANCE 1",
        "uniform vec3      iResolution;",
        "uniform float     iTime;",
        "uniform float     iTimeDelta;",
        "uniform float     iFrameRate;",
        "uniform int       iFrame;",
        "uniform float     iChannelTime[4];",
        "uniform vec3      iChannelResolution[4];",
        "uniform vec4      iMouse;",
        "uniform vec4      iDate;",
        "uniform float     iSampleRate;",
        "uniform sampler2D iChannel3;",
    ]:
        assert decl in PROLOGUE
    assert "mainImage( color, gl_FragCoord.xy );" in FOOTER and "color.w = 1.0;" in FOOTER


def test_third_party_features_render_exactly(session):
    """Integer/bit ops, HW_PERFORMANCE, ZERO loop guards, non-ASCII comments, overloads, prototypes,
    out/inout parameters; values checked against numpy."""
    img = session.render(load_program(DATA / "features.glsl"), FrameSettings(8, 4)).image
    ys, xs = np.mgrid[0:4, 0:8]
    xs, ys = xs, 3 - ys  # fragCoord.y counts from the bottom; row 0 of the image is the top
    assert np.all(img[..., 0] == 0.5)  # AA = 2 since HW_PERFORMANCE is 1: acc = 2 * 0.25
    expect_bits = (_pcg_like(xs + 4 * ys) & 0xFF).astype(np.float32) / np.float32(255.0)
    assert np.array_equal(img[..., 1], expect_bits)
    m = (xs << 2) | (ys & 3)
    np.testing.assert_allclose(img[..., 2], (m % 7) / 7.0, atol=1e-7)
    assert np.all(img[..., 3] == 1.0)  # the wrapper writes alpha 1 whatever mainImage wrote (-0.5)


def test_uniforms_reach_the_shader(session):
    # Alpha is forced to 1 by the wrapper, so each pixel reports three values in rgb.
    body = """void mainImage(out vec4 c, in vec2 f) {
        int i = int(f.x);
        vec3 v = vec3(0.0);
        if (i == 0) v = iResolution;
        else if (i == 1) v = vec3(iTime, iTimeDelta, iFrameRate);
        else if (i == 2) v = vec3(float(iFrame), iSampleRate, iChannelTime[1]);
        else if (i == 3) v = iMouse.xyz;
        else if (i == 4) v = vec3(iMouse.w, iDate.xy);
        else if (i == 5) v = vec3(iDate.zw, iChannelResolution[2].x);
        else v = texture(iChannel0, vec2(0.5)).rgb + vec3(0.0, 0.0, texture(iChannel3, vec2(0.5)).a);
        c = vec4(v, 1.0);
    }"""
    from harness.session import program_from_string

    s = FrameSettings(7, 1, time=12.5, frame=7, time_delta=0.04, frame_rate=25.0, mouse=(1, 2, 3, 4))
    px = session.render(program_from_string(body), s).image[0, :, :3]
    np.testing.assert_allclose(
        px,
        [
            [7, 1, 1],
            [12.5, 0.04, 25.0],
            [7, 44100.0, 12.5],
            [1, 2, 3],
            [4, 2025, 0],
            [1, 0, 0],  # iDate day 1, second 0; an unbound channel has resolution 0
            [0, 0, 0],  # black texture (alpha 0 too)
        ],
        rtol=1e-6,
    )


def test_unused_uniforms_are_not_an_error(session):
    from harness.session import program_from_string

    img = session.render(
        program_from_string("void mainImage(out vec4 c, in vec2 f){ c = vec4(0.25); }"), FrameSettings(2, 2)
    ).image
    assert np.all(img[..., :3] == 0.25)


def test_redefining_a_site_macro_fails_with_the_line(session):
    from harness.session import program_from_string

    text = "// one\n#define HW_PERFORMANCE 0\nvoid mainImage(out vec4 c, in vec2 f){ c = vec4(1); }\n"
    with pytest.raises(ShaderError, match=r"redefined\.glsl:2:\d+: .*HW_PERFORMANCE"):
        session.render(program_from_string(text, name="redefined.glsl"), FrameSettings(2, 2))


def test_no_main_image_is_a_clear_error():
    from harness.session import program_from_string

    with pytest.raises(ShaderError, match="no `void mainImage"):
        program_from_string("// void mainImage( in a comment only\nvoid main2() {}\n", name="x.glsl")
