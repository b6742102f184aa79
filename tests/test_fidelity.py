"""The harness against the browser (harness.fidelity): the verdict's thresholds, what the browser
is given (the site's JSON of a pass graph, textures as a browser decodes them), the variants that
explain a disagreement, the corpus's integrity, and `raymarch check --browser` with the plugin's
`check(..., browser=True)` end to end (marked browser)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from harness.errors import HarnessError
from harness.fidelity.agreement import agreement
from harness.fidelity.both import browser_textures, graph_json
from harness.fidelity.classify import classify
from harness.fidelity.corpus import CORPUS, SITE_TEXTURES, load_corpus, stand_in_textures, write_shader
from harness.fidelity.experiments import VARIANTS, transform
from harness.graph.multipass import load_graph
from harness.graph.shadertoy_json import load_json

from .cli_in_process import raymarch_in_process

VARIANT = {v.name: v for v in VARIANTS}
PERMISSIVE = {"MIT", "CC0-1.0", "Apache-2.0", "BSD", "ISC", "Unlicense"}

# pow of a negative base with an exponent the compiler cannot fold: NaN on llvmpipe, |x|^y = 0.25
# in SwiftShader (measured). The disagreement `check --browser` exists to report.
POW = """void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    float x = -0.5 - iTime;
    fragColor = vec4(vec3(pow(x, 2.0 + iTime)), 1.0);
}
"""
GRADIENT = """void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    fragColor = vec4(fragCoord / iResolution.xy, 0.5 + 0.5 * sin(iTime), 1.0);
}
"""


def grey(value: float, shape=(90, 160)) -> np.ndarray:
    img = np.full((*shape, 4), value, np.float32)
    img[..., 3] = 1.0
    return img


# --- the verdict -----------------------------------------------------------------------------


def test_identical_renders_agree_with_infinite_psnr():
    a = agreement(grey(0.5), grey(0.5))
    assert a.ok and a.psnr == float("inf") and a.off_share == 0.0 and a.max_diff == 0


def test_a_few_pixels_off_agree_but_more_than_one_percent_do_not():
    ours = grey(0.5)
    theirs = ours.copy()
    flat = theirs.reshape(-1, 4)
    flat[: int(0.009 * len(flat)), :3] += 20 / 255  # 0.9% off by 20 levels: 42.6 dB
    assert agreement(ours, theirs).ok
    flat[: int(0.012 * len(flat)), :3] = 0.5 + 20 / 255  # 1.2%: the share fails (41.4 dB)
    a = agreement(ours, theirs)
    assert a.psnr > 40 and a.off_share > 0.01 and not a.ok


def test_a_uniform_shift_fails_the_psnr_floor_though_no_pixel_is_off_by_more_than_8():
    a = agreement(grey(0.5), grey(0.5 + 7 / 255))
    assert a.off_share == 0.0 and a.psnr < 40 and not a.ok


def test_nan_is_counted_and_compared_as_the_canvas_shows_it():
    ours = grey(0.0)
    ours[0, 0, :3] = np.nan
    a = agreement(ours, grey(0.0))
    assert a.nan_here == 3 and a.nan_there == 0 and a.max_diff == 0 and a.ok


# --- what the browser is given ---------------------------------------------------------------


def texture_json(tmp_path, texture_name: str) -> object:
    white = "void mainImage(out vec4 o, in vec2 f) { o = vec4(1.0); }"
    image = {"type": "image", "name": "Image", "code": white,
             "inputs": [{"channel": 1, "ctype": "texture", "src": texture_name,
                         "sampler": {"filter": "nearest", "wrap": "repeat", "vflip": "false"}},
                        {"channel": 0, "ctype": "buffer", "id": "4dXGR8"},
                        {"channel": 3, "ctype": "keyboard", "id": 33}]}  # fmt: skip
    buf = {"type": "buffer", "name": "Buffer A", "outputs": [{"id": "4dXGR8", "channel": 0}],
           "code": "void mainImage(out vec4 o, in vec2 f) { o = vec4(0.5); }",
           "inputs": [{"channel": 2, "ctype": "buffer", "id": "4dXGR8",
                       "sampler": {"filter": "mipmap"}}]}  # fmt: skip
    common = {"type": "common", "name": "Common", "code": "#define K 1.0", "inputs": []}
    path = tmp_path / "shader.json"
    path.write_text(json.dumps({"Shader": {"info": {"name": "t"}, "renderpass": [image, buf, common]}}))
    return path


def test_the_browser_gets_the_pass_graph_as_the_site_s_json(tmp_path):
    Image.fromarray(np.zeros((4, 8, 4), np.uint8)).save(tmp_path / "tex.png")
    graph = load_graph(texture_json(tmp_path, "tex.png"))
    (tmp_path / "again.json").write_text(json.dumps(graph_json(graph)))
    again = load_json(tmp_path / "again.json")
    assert [p.name for p in again.passes] == ["Buffer A", "Image"]
    for p, q in zip(graph.passes, again.passes, strict=True):
        assert q.program.source.text == p.program.source.text  # Common already in front of each
        assert [repr(c) for c in q.channels] == [repr(c) for c in p.channels]  # buffers, sampler, keys
    assert "#define K 1.0" in again.image.program.source.text


def test_the_browser_decodes_textures_with_straight_alpha(tmp_path):
    rgba = np.zeros((4, 8, 4), np.uint8)
    rgba[...] = (54, 61, 68, 150)
    Image.fromarray(rgba).save(tmp_path / "tex.png")
    graph = load_graph(texture_json(tmp_path, "tex.png"))
    pixels = browser_textures(graph, tmp_path, None)["tex.png"]
    assert pixels.dtype == np.uint8 and pixels[0, 0].tolist() == [54, 61, 68, 150]


# --- the variants that explain a disagreement --------------------------------------------------


def test_a_prelude_goes_into_common_once_or_into_every_pass_without_one():
    pow_abs = VARIANT["pow-abs"]
    with_common = transform(pow_abs, has_common=True)
    assert with_common("x", "common").startswith("#define pow(a, b) pow(abs(a), (b))\n")
    assert with_common("x", "image") == "x" and with_common("x", "buffer") == "x"
    assert transform(pow_abs, has_common=False)("x", "image").startswith("#define pow")
    assert transform(VARIANT["highp"], False)("mediump float a; lowp vec3 b;", "image") == (
        "highp float a; highp vec3 b;"
    )


def test_the_variants_cure_what_they_name(session, tmp_path):
    """pow-abs makes the harness's NaN the browser's |x|^y; exact-trig gives both sides one sin."""
    from harness.render import FrameSettings

    path = tmp_path / "pow.glsl"
    path.write_text(transform(VARIANT["pow-abs"], False)(POW, "image"))
    fixed = session.render_file(path, FrameSettings(4, 2)).image
    assert fixed[0, 0, :3].tolist() == pytest.approx([0.25] * 3)
    trig = tmp_path / "trig.glsl"
    code = "void mainImage(out vec4 o, in vec2 f) { o = vec4(sin(f.x), cos(f.y), sin(vec2(2.0)).y, 1.0); }"
    trig.write_text(transform(VARIANT["exact-trig"], False)(code, "image"))
    image = session.render_file(trig, FrameSettings(8, 4)).image
    x, y = np.meshgrid(np.arange(8) + 0.5, np.arange(4)[::-1] + 0.5)
    np.testing.assert_allclose(image[..., 0], np.sin(x), atol=2e-6)
    np.testing.assert_allclose(image[..., 1], np.cos(y), atol=2e-6)


def test_classification_follows_the_evidence():
    shader = next(s for s in load_corpus() if not s.multipass)
    base = {"psnr": 20.0, "off_share": 0.3, "ok": False}
    cure = {"psnr": 60.0, "off_share": 0.0, "ok": True}
    still = dict(base)
    missing = Path("no-such-picture.png")  # no picture: the blurred test is skipped
    rec = {"agreement": base, "experiments": {"zero-init": still, "pow-abs": cure}}
    assert classify(shader, rec, None, missing).cls == "b"
    rec = {"agreement": base, "experiments": {"harness-textures": cure}}
    assert classify(shader, rec, None, missing).cls == "a"
    rec = {"agreement": base, "experiments": {"pow-abs": still}}
    assert classify(shader, rec, None, missing).cls in ("?", "c")
    note = {"class": "c", "cause": "a hash", "evidence": "line 3"}
    verdict = classify(shader, rec, note, missing)
    assert verdict.cls == "c" and "line 3" in verdict.evidence and "pow-abs" in verdict.evidence


def test_an_undefined_operation_is_named_by_the_portability_check_s_own_line():
    shader = next(s for s in load_corpus() if not s.multipass)
    base = {"psnr": 20.0, "off_share": 0.3, "ok": False}
    rec = {"agreement": base, "experiments": {"pow-abs": {"psnr": 60.0, "off_share": 0.0, "ok": True}}}
    pow_line = "X.glsl:3:5: pow() with a negative base in 34% of pixels: GPUs disagree"
    found = {"lines": ["X.glsl:1:2: division by zero in 1% of pixels: IEEE", pow_line], "error": ""}
    verdict = classify(shader, rec, None, Path("no-such-picture.png"), found)
    assert verdict.cls == "b" and verdict.evidence.startswith(f"check --portability: {pow_line}; plain:")
    assert "division" not in verdict.evidence  # the line of the operation the variant made defined


def test_the_portability_step_runs_the_check_a_user_runs_and_caches_its_lines(tmp_path):
    from harness.fidelity.portability_step import portability_findings

    shader = next(s for s in load_corpus() if s.id == "3dVfz1")  # a reversed smoothstep, found in 2 s
    found = portability_findings(shader, tmp_path, 60.0)
    assert found["error"] == "" and len(found["lines"]) == 1, found
    assert found["lines"][0].startswith(
        "3dVfz1.glsl:34:22: smoothstep() with edge0 >= edge1 in 100% of pixels"
    )
    (tmp_path / "shaders").rename(tmp_path / "gone")  # a second call reads the cache: nothing to write
    assert portability_findings(shader, tmp_path, 60.0) == found


# --- the corpus --------------------------------------------------------------------------------


def test_the_corpus_holds_150_permissive_shaders_of_every_kind_pinned_by_sha256():
    shaders = load_corpus()
    records = [json.loads(line) for line in CORPUS.read_text().splitlines()]
    assert len(shaders) >= 150 and len({s.id for s in shaders}) == len(shaders)
    kinds = {k: sum(s.kind == k for s in shaders) for k in ("single-pass", "multipass", "texture")}
    assert kinds["multipass"] >= 30 and kinds["texture"] >= 30 and kinds["single-pass"] >= 60
    for rec in records:
        assert rec["licence"] in PERMISSIVE and rec["author"] and rec["id"]
        assert rec["licence_text"] in "\n".join(p["code"] for p in rec["shader"]["Shader"]["renderpass"])
        assert re.search(r"MIT|CC0|Apache|BSD|ISC|unlicense|Permission is hereby granted|creativecommons",
                         rec["licence_text"], re.I)  # fmt: skip
        assert re.fullmatch(r"[0-9a-f]{40}", rec["source"]["commit"])
    assert CORPUS.stat().st_size < 3_000_000


def test_an_edited_corpus_shader_fails_its_checksum(tmp_path):
    lines = CORPUS.read_text().splitlines()
    rec = json.loads(lines[0])
    rec["shader"]["Shader"]["renderpass"][-1]["code"] += "\n// edited"
    (tmp_path / "shaders.jsonl").write_text("\n".join([json.dumps(rec), *lines[1:]]) + "\n")
    with pytest.raises(HarnessError, match=f"shaders.jsonl:1: shader {rec['id']} does not match its sha256"):
        load_corpus(tmp_path / "shaders.jsonl")


def test_every_texture_the_corpus_reads_has_a_stand_in_of_the_site_s_size(tmp_path):
    names = {t.rsplit("/", 1)[-1] for s in load_corpus() for t in s.textures}
    assert names <= set(SITE_TEXTURES)
    folder = stand_in_textures(tmp_path / "media")
    for name, (_, w, h, mode) in SITE_TEXTURES.items():
        with Image.open(folder / name) as im:
            assert im.size == (w, h) and im.mode == mode
    first = (folder / "f735bee5b64ef98879dc618b016ecf7939a5756040c2cde21ccb15e69a6e1cfb.png").read_bytes()
    again = stand_in_textures(tmp_path / "again")
    assert (
        again / "f735bee5b64ef98879dc618b016ecf7939a5756040c2cde21ccb15e69a6e1cfb.png"
    ).read_bytes() == first


def test_every_cubemap_and_volume_the_corpus_reads_has_a_stand_in_the_harness_reads(tmp_path):
    from harness.fidelity.corpus import SITE_CUBEMAPS, SITE_VOLUMES
    from harness.graph.inputs import cubemap_input, volume_input

    read = {(i["ctype"], i["src"]) for s in load_corpus() for rp in s.shader["Shader"]["renderpass"]
            for i in rp.get("inputs", []) if i.get("ctype") in ("cubemap", "volume")}  # fmt: skip
    read = {(kind, src) for kind, src in read if not src.startswith("/media/previz")}  # not Cube A
    assert len(read) == 4 and {src.rsplit("/", 1)[-1] for _, src in read} == {*SITE_CUBEMAPS, *SITE_VOLUMES}
    folder = stand_in_textures(tmp_path / "media")
    for kind, src in sorted(read):
        if kind == "cubemap":
            texture = cubemap_input(src, tmp_path, folder, "test")
            size = SITE_CUBEMAPS[src.rsplit("/", 1)[-1]][1]
            assert texture.pixels.shape == (6, size, size, 4)
            assert len({face.tobytes() for face in texture.pixels}) == 6  # six different faces
        else:
            texture = volume_input(src, tmp_path, folder, "test")
            _, size, channels = SITE_VOLUMES[src.rsplit("/", 1)[-1]]
            assert texture.pixels.shape == (size, size, size, channels)


def test_a_plain_image_shader_is_written_as_glsl_anything_else_as_json(tmp_path):
    shaders = load_corpus()
    plain = next(s for s in shaders if s.image_only)
    multi = next(s for s in shaders if s.multipass)
    assert write_shader(plain, tmp_path).suffix == ".glsl"
    path = write_shader(multi, tmp_path, nearest=True)
    assert path.suffix == ".json"
    inputs = [i for p in json.loads(path.read_text())["Shader"]["renderpass"] for i in p["inputs"]]
    assert inputs and all(i["sampler"]["filter"] == "nearest" for i in inputs)


# --- `raymarch check --browser` and the plugin, end to end -------------------------------------


def raymarch(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True,
                          env={**os.environ, **(env or {})})  # fmt: skip


@pytest.mark.browser
def test_check_browser_reports_agreement_and_writes_the_pictures(tmp_path):
    (tmp_path / "gradient.glsl").write_text(GRADIENT)
    out = tmp_path / "out"
    r = raymarch("check", "--browser", str(tmp_path / "gradient.glsl"), "--size", "32", "18",
                 "--time", "0.7", "-o", str(out))  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert re.search(r"gradient\.glsl: agrees with the browser: PSNR (inf|\d+\.\d+) dB", r.stdout)
    assert sorted(p.name for p in out.iterdir()) == [
        "gradient.browser.png", "gradient.diff.png", "gradient.harness.png"]  # fmt: skip
    with Image.open(out / "gradient.diff.png") as im:
        assert im.size == (3 * 32 + 4, 18)


@pytest.mark.browser
def test_check_browser_exits_1_where_the_browser_draws_another_picture(tmp_path):
    (tmp_path / "pow.glsl").write_text(POW)
    r = raymarch("check", "--browser", str(tmp_path / "pow.glsl"), "--size", "8", "4", "-o", str(tmp_path))
    assert r.returncode == 1
    assert "pow.glsl: DIFFERS from the browser: PSNR 12.01 dB" in r.stdout and "NaN here 96" in r.stdout
    assert r.stderr.strip().splitlines()[-1].startswith("raymarch check --browser: 1 of 1 shader(s) differ")


@pytest.mark.browser
def test_check_browser_runs_a_pass_graph_with_its_texture_and_keys(tmp_path):
    rgb = (np.arange(8 * 4 * 3).reshape(4, 8, 3) * 3 % 256).astype(np.uint8)
    Image.fromarray(rgb).save(tmp_path / "tex.png")
    path = texture_json(tmp_path, "tex.png")
    data = json.loads(path.read_text())
    data["Shader"]["renderpass"][0]["code"] = (
        "void mainImage(out vec4 o, in vec2 f) { o = texture(iChannel1, f / iResolution.xy)"
        " + texelFetch(iChannel0, ivec2(f), 0) * 0.1 + texelFetch(iChannel3, ivec2(65, 0), 0).x; }"
    )
    path.write_text(json.dumps(data))
    r = raymarch("check", "--browser", str(path), "--size", "16", "8", "--frame", "3", "--keys", "a:2-5",
                 "-o", str(tmp_path / "out"))  # fmt: skip
    assert r.returncode == 0, r.stdout + r.stderr
    with Image.open(tmp_path / "out" / "shader.browser.png") as im:
        assert np.asarray(im)[0, 0, 0] == 255  # the key is down at frame 3: +1 everywhere


@pytest.mark.parametrize(
    "args, message",
    [(["check", "--browser"], "check --browser needs a SHADER"),
     (["check", "--browser", "x.glsl", "--sizes", "1x1"], "draws one frame")],
)  # fmt: skip
def test_check_browser_usage_errors_exit_2(args, message):
    r = raymarch_in_process(*args)  # refused before any browser starts: main() in this process
    assert r.returncode == 2 and message in r.stderr


def test_check_browser_without_chromium_fails_in_one_line(tmp_path):
    (tmp_path / "gradient.glsl").write_text(GRADIENT)
    r = raymarch("check", "--browser", str(tmp_path / "gradient.glsl"), "--size", "4", "4",
                 env={"RAYMARCH_CHROMIUM": str(tmp_path / "no-chromium")})  # fmt: skip
    assert r.returncode == 1 and r.stdout == ""
    assert (
        r.stderr.strip() == f"raymarch: {tmp_path / 'no-chromium'} not found: install Debian's chromium "
        "(scripts/install-system-deps.sh)"
    )


PLUGIN_TEST = """\
def test_agrees(shader_regression):
    shader_regression.check("gradient.glsl", size=(16, 9), time=0.5, browser=True)

def test_differs(shader_regression):
    shader_regression.check("pow.glsl", size=(16, 9), browser=True)
"""


@pytest.mark.browser
def test_the_plugin_s_browser_check_fails_a_golden_the_browser_disagrees_with(pytester):
    (pytester.path / "tests").mkdir()
    (pytester.path / "tests" / "gradient.glsl").write_text(GRADIENT)
    (pytester.path / "tests" / "pow.glsl").write_text(POW)
    (pytester.path / "tests" / "test_scene.py").write_text(PLUGIN_TEST)
    result = pytester.runpytest_subprocess("tests", "--update-goldens")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*pow.glsl: the browser's WebGL2 draws another picture: PSNR 12.01 dB*"])
    goldens = sorted(p.name for p in (pytester.path / "tests" / "golden").iterdir())
    assert goldens == ["test_agrees.png"]  # no golden written for the shader the browser disagrees with
    pytester.runpytest_subprocess("tests", "-k", "agrees").assert_outcomes(passed=1)


def test_the_hash_variant_rewrites_the_sin_hash_forms_and_leaves_the_rest():
    rewrite = VARIANT["int-hash"].rewrite
    assert rewrite is not None
    assert rewrite("return fract(sin(dot(p, vec2(12.9898, 78.233))) * 43758.5453);") == (
        "return st_hash(dot(p, vec2(12.9898, 78.233)));"
    )
    assert rewrite("h = fract(43758.5 * cos(x)) + fract(sin(n)*1e4);") == "h = st_hash(x) + st_hash(n);"
    kept = "fract(sin(v) * vec2(43758.5, 22578.1)) + fract(sin(x)) + sin(x) * 43758.5"
    assert rewrite(kept) == kept  # a vector factor, no factor, no fract: other shapes


def test_the_out_zero_variant_applies_where_the_colour_is_read_before_it_is_written():
    out_zero = VARIANT["out-zero"]
    golfed = "void mainImage(out vec4 O,vec2 U){\nO += vec4(U, 0, 1);}"
    assert out_zero.applies(golfed) and out_zero.rewrite is not None
    assert out_zero.rewrite(golfed).startswith("void mainImage(out vec4 O,vec2 U){ O = vec4(0.0);")
    assert not out_zero.applies("void mainImage( out vec4 c, in vec2 f ) { vec2 u = f; c = vec4(u, 0, 1); }")
    assert out_zero.applies("void mainImage( out vec4 c, in vec2 f ) { c.xy = f; }")


def test_a_cached_result_depends_on_the_pass_graph_and_the_runner_but_not_the_book(tmp_path, monkeypatch):
    # harness/graph renders the passes here and runner.js/graph.js in the browser: an edit to
    # either must re-render; the book's figures.js draws no comparison.
    import shutil

    from harness.fidelity import run as fidelity_run

    package = tmp_path / "harness"
    shutil.copytree(fidelity_run.PACKAGE_DIR, package, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(fidelity_run, "PACKAGE_DIR", package)
    before = fidelity_run.code_digest()
    for name, counts in [
        ("graph/cube.py", True),
        ("web/static/graph.js", True),
        ("web/static/runner.js", True),
        ("web/static/figures.js", False),
    ]:
        path = package / name
        path.write_text(path.read_text() + "\n// edited\n")
        assert (fidelity_run.code_digest() != before) == counts, name
        before = fidelity_run.code_digest()
