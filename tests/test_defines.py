"""`-D` values checked against the shader's own declarations, and `raymarch views`."""

from __future__ import annotations

import re
import subprocess

import pytest

from harness.defines import DefineError, Defines
from harness.errors import UsageError
from harness.glsl.defines import check_defines
from harness.glsl.views import format_views, read_declarations
from harness.manifest import load_manifest
from harness.paths import SHADERS_DIR
from harness.preprocess import preprocess_file

from .cli_in_process import raymarch_in_process

CH02 = SHADERS_DIR / "02_sphere_tracing.glsl"
CH07 = SHADERS_DIR / "07_volumetric_clouds.glsl"
CHAPTERS = sorted(SHADERS_DIR.glob("0*.glsl"))


def raymarch(*args) -> subprocess.CompletedProcess:
    return raymarch_in_process(*args)  # the program's own start and exit: tests/test_cli.py


def test_a_misspelt_name_warns_with_the_closest_knob():
    (warning,) = check_defines(CH02, Defines.parse(["VEIW=2"]))
    assert "never reads VEIW" in warning and "did you mean VIEW?" in warning
    (warning,) = check_defines(CH07, Defines.parse(["CLOUD_STEP=16"]))
    assert "did you mean CLOUD_STEPS?" in warning
    with pytest.raises(UsageError, match="VEIW.*--strict"):
        check_defines(CH02, Defines.parse(["VEIW=2"]), strict=True)
    assert check_defines(CH02, Defines.parse(["VIEW=2", "MAX_MARCH_STEPS=64", "MARCH_STATS"])) == []


@pytest.mark.parametrize("value", ["9", "abc", "-1"])
def test_a_view_outside_the_declared_set_lists_the_views(value):
    with pytest.raises(UsageError) as exc:
        check_defines(CH02, Defines.parse([f"VIEW={value}"]))
    message = str(exc.value)
    assert message.startswith(f"-D VIEW={value}: not one of the views")
    assert len(re.findall(r"^  VIEW \d  ", message, re.M)) == 8
    assert "Figure 4 (unlit, 150 steps, fixed epsilon)" in message


def test_marcher_values_are_the_declared_names_or_their_numbers():
    with pytest.raises(UsageError) as exc:
        check_defines(CH02, Defines.parse(["MARCHER=FIXED"]))
    for name in (
        "MARCHER_FIXED",
        "MARCHER_FIXED_BISECT",
        "MARCHER_SPHERE",
        "MARCHER_OVERRELAXED",
        "MARCHER_PLANAR",
    ):
        assert f"MARCHER {name}" in str(exc.value)
    assert check_defines(CH02, Defines.parse(["MARCHER=MARCHER_FIXED"])) == []
    assert check_defines(CH02, Defines.parse(["MARCHER=3"])) == []
    with pytest.raises(UsageError):
        check_defines(CH02, Defines.parse(["MARCHER=5"]))


def test_a_value_an_if_cannot_read_names_the_define_and_the_if():
    with pytest.raises(UsageError) as exc:
        check_defines(CH07, Defines.parse(["ENERGY_CONSERVING=yes"]))
    assert re.match(
        r"-D ENERGY_CONSERVING=yes: yes is not a number .* read by the #if at "
        r"shaders/07_volumetric_clouds.glsl:\d+",
        str(exc.value),
    )
    with pytest.raises(UsageError, match="0.5 is not an integer"):
        check_defines(CH07, Defines.parse(["JITTER=0.5"]))
    assert (
        check_defines(CH07, Defines.parse(["JITTER=0", "CLOUD_STEPS=16"])) == []
    )  # CLOUD_STEPS is no #if switch


def test_every_manifest_figure_sets_only_defines_its_shader_reads():
    for fig in load_manifest():
        assert check_defines(fig.shader_path, fig.defines) == [], fig.name


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_declared_values_cover_the_default_and_every_value_the_code_tests(path):
    source = preprocess_file(path)
    decls = read_declarations(source)
    with_values = [k for k in decls.knobs.values() if k.values]
    assert with_values, "every chapter declares its views (or outputs)"
    for knob in with_values:
        assert decls.accepts(knob, knob.default), knob.name
        assert all(v.caption for v in knob.values)
        tested = re.findall(rf"\b{knob.name}\s*(?:==|>=|<=)\s*(\d+)", source.text)
        declared = {v.value for v in knob.values}
        assert set(tested) <= declared, f"{knob.name}: the code tests {set(tested) - declared}"


def test_views_prints_views_and_knobs_with_defaults_and_descriptions():
    source = preprocess_file(CH02)
    text = format_views(source, read_declarations(source))
    assert text.splitlines()[0].startswith("shaders/02_sphere_tracing.glsl: Chapter 2.3")
    assert "  3  steps per ray of view 0" in text
    assert re.search(r"MAX_MARCH_STEPS = 150 +the thesis's step cap", text)
    assert re.search(r"MARCHER = MARCHER_SPHERE +one of the 5 values above", text)


def test_cli_warns_refuses_and_lists(tmp_path):
    out = tmp_path / "a.png"
    r = raymarch("render", CH02, "-o", out, "--size", 8, 8, "-D", "VEIW=2")
    assert r.returncode == 0 and "did you mean VIEW?" in r.stderr
    r = raymarch("render", CH02, "-o", out, "--size", 8, 8, "-D", "VEIW=2", "--strict")
    assert r.returncode == 2 and "--strict" in r.stderr
    r = raymarch("export", CH02, "-D", "VIEW=9", "--no-check")
    assert r.returncode == 2 and "VIEW 7" in r.stderr and "Traceback" not in r.stderr
    r = raymarch("views", SHADERS_DIR / "08_chick.glsl")
    assert r.returncode == 0 and "  1  the ambient-occlusion term alone" in r.stdout


BARE_IF = """void mainImage(out vec4 c, in vec2 f) {
#if NAME == 1
    c = vec4(1.0, 0.0, 0.0, 1.0);
#else
    c = vec4(0.0, 0.0, 1.0, 1.0);
#endif
}
"""


def test_a_define_is_visible_to_a_bare_if_that_is_its_only_use(tmp_path):
    """Issue 18's regression: `-D NAME=1` where the shader's only use of NAME is `#if NAME == 1`."""
    shader = tmp_path / "bare_if.glsl"
    shader.write_text(BARE_IF, encoding="utf-8")
    assert check_defines(shader, Defines.parse(["NAME=1"])) == []
    out = tmp_path / "a.exr"
    r = raymarch("render", shader, "-o", out, "--size", 2, 2, "-D", "NAME=1", "-q")
    assert r.returncode == 0, r.stderr
    r = raymarch("export", shader, "-D", "NAME=1", "--no-check")
    assert (
        r.returncode == 0
        and "c = vec4(1.0, 0.0, 0.0, 1.0);" in r.stdout
        and "vec4(0.0, 0.0, 1.0" not in r.stdout
    )
    r = raymarch("export", shader, "-D", "NAME=2", "--no-check")
    assert r.returncode == 0 and "vec4(0.0, 0.0, 1.0, 1.0)" in r.stdout


@pytest.mark.parametrize("spec", ["1X=2", "A-B", "=3", ""])
def test_a_malformed_define_is_one_usage_error_everywhere(spec, tmp_path):
    with pytest.raises(DefineError, match="not a valid macro name"):
        Defines.parse([spec])
    assert issubclass(DefineError, UsageError)
    for command in (
        ["render", CH02, "-o", tmp_path / "a.png", "--size", 2, 2],
        ["export", CH02, "--no-check"],
    ):
        r = raymarch(*command, "-D", spec)
        assert r.returncode == 2 and "not a valid macro name" in r.stderr and "Traceback" not in r.stderr


def test_defines_keep_order_and_the_last_value_of_a_name():
    d = Defines.parse(["B=2", "A", "B=3"])
    assert d.pairs == (("B", "3"), ("A", "1"))
    assert Defines.from_mapping({"X": 1}) == Defines.parse(["X=1"])
    assert (d | {"A": "0", "C": "4"}).pairs == (("B", "3"), ("A", "0"), ("C", "4"))
    assert dict(d) == {"B": "3", "A": "1"} and d["A"] == "1" and "B" in d and bool(Defines()) is False
    assert hash(d) == hash(Defines.parse(["B=3", "A=1"]))
