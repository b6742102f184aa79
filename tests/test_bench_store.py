"""The bench's stored scenes (harness/bench/store.py): each scene in its own file, read back exactly,
merged with the scenes a run left alone, flagged when its shader changed, written atomically.

Fake results on 8x8 pictures: no render, so these run in a second or two.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from harness.bench import store
from harness.bench.model import BenchResult, BenchRun, Reference, SceneRun
from harness.bench.report import BLOCK_START, write_outputs
from harness.bench.scenes import SCENE_BY_NAME, SPHERE
from harness.errors import OutputError

LABELS = ["sphere cap 64 eps 1e-3", "sphere cap 1024 eps 1e-3"]


def _result(scene: str, label: str, psnr: float, ms: float) -> BenchResult:
    costs = {"time_ms": ms, "time_ms_min": ms, "time_ms_max": ms, "steps_mean": 9.0, "steps_p95": 12.0,
             "steps_max": 64.0, "steps_tile_max_mean": 11.0, "evaluations_mean": 10.0}  # fmt: skip
    depth = 0.1 if ms > 2.0 else float("nan")  # a NaN to read back
    errors = {"step_cap_share": 0.0, "hit_share": 0.5, "mismatch": 0.0, "lost_hits": 0.0, "extra_hits": 0.0,
              "depth_error_mean": depth, "depth_error_p95": 0.2, "depth_gross": 0.0}  # fmt: skip
    rest = {"psnr": psnr, "ssim": 0.99, "flip": None, "psnr_accumulated": None}
    defines = f"MARCHER=MARCHER_SPHERE MAX_STEPS={label.split()[2]} EPSILON=1e-3"
    return BenchResult(scene, SPHERE, label, defines, "8x8", **costs, **errors, **rest)


def fake_scene(name: str, psnr: float = 30.0, shader_hash: str | None = None) -> SceneRun:
    """A stored-able scene of two settings on 8x8 pictures, its hash the current one unless given."""
    rng = np.random.default_rng(len(name))
    scene = SCENE_BY_NAME[name]
    hit = rng.random((8, 8)) > 0.5
    reference = Reference(hit, np.where(hit, 3.0, np.inf), rng.random((8, 8, 3)), 0.01)
    run = SceneRun(scene, (8, 8), reference, "fake reference")
    run.results = [_result(name, LABELS[0], psnr, 2.0), _result(name, LABELS[1], psnr + 10.0, 3.0)]
    for label in LABELS:
        run.steps[label] = rng.integers(1, 64, (8, 8)).astype(np.float32)
        run.step_caps[label] = rng.random((8, 8)) > 0.9
        run.pictures[label] = rng.random((8, 8, 4)).astype(np.float32)
    run.seconds, run.map_cost_ns = 12.0, 0.5
    run.conditions = {"date": "2026-12-18T19:30+00:00", "commit": "abc", "load": [4.0, 5.0], "cores": 2,
                      "renderer": "llvmpipe (LLVM 15.0.6, 256 bits)", "gl_version": "4.5 Mesa 22.3.6",
                      "mode": "quick", "repeats": 2, "timing_passes": 1,
                      "shader_hash": shader_hash or store.shader_hash(scene, quick=True)}  # fmt: skip
    return run


def _bench(*scenes: SceneRun) -> BenchRun:
    return BenchRun(True, "test machine", 2, list(scenes), seconds=1.0)


def test_a_stored_scene_reads_back_exactly(tmp_path):
    run = fake_scene("spheres")
    path = store.save_scene(run, tmp_path)
    assert path == tmp_path / "scenes" / "spheres.npz"
    back = store.load_scene(path)
    assert back.stale == ""
    assert back.scene == run.scene and back.size == run.size and back.conditions == run.conditions
    assert back.results[1] == run.results[1]
    assert math.isnan(back.results[0].depth_error_mean)  # NaN survives (JSON would have made it None)
    assert np.array_equal(back.reference.t, run.reference.t)
    assert np.array_equal(back.reference.hit, run.reference.hit)
    for kind in ("steps", "step_caps", "pictures"):
        assert list(getattr(back, kind)) == LABELS
        for label in LABELS:
            assert np.array_equal(getattr(back, kind)[label], getattr(run, kind)[label])


def test_a_run_of_one_scene_keeps_the_others_in_the_results_and_the_docs(tmp_path):
    out, docs = tmp_path / "bench", tmp_path / "docs"
    write_outputs(_bench(fake_scene("spheres", 30.0), fake_scene("plane", 20.0)), out, True, docs)
    write_outputs(_bench(fake_scene("spheres", 33.0)), out, True, docs)  # spheres again, alone
    doc = json.loads((out / "results.json").read_text())
    assert [s["name"] for s in doc["scenes"]] == ["spheres", "plane"]
    psnr = {(r["scene"], r["label"]): r["psnr"] for r in doc["results"]}
    assert psnr[("spheres", LABELS[0])] == 33.0 and psnr[("plane", LABELS[0])] == 20.0
    page = (docs / "bench.md").read_text()
    block = page.split(BLOCK_START)[1]
    assert "| spheres | quick | 8x8 | 2 |" in block and "| plane | quick | 8x8 | 2 |" in block
    assert "Stale" not in block and "**stale**" not in block
    assert (docs / "img" / "bench-heatmaps.png").is_file()


def test_a_scene_stored_from_an_older_shader_is_flagged_stale(tmp_path):
    out, docs = tmp_path / "bench", tmp_path / "docs"
    write_outputs(_bench(fake_scene("spheres"), fake_scene("plane", shader_hash="0" * 16)), out, True, docs)
    assert store.load_scene(store.scene_file(out, "spheres")).stale == ""
    plane = store.load_scene(store.scene_file(out, "plane"))
    assert "ran shader and settings 0000000000000000, now" in plane.stale
    block = (docs / "bench.md").read_text().split(BLOCK_START)[1]
    assert "**Stale:** plane ran an older shader" in block
    (plane_row,) = [line for line in block.splitlines() if line.startswith("| plane | quick")]
    assert "**stale**" in plane_row
    doc = json.loads((out / "results.json").read_text())
    assert [bool(s["stale"]) for s in doc["scenes"]] == [False, True]


@pytest.mark.parametrize("name", list(SCENE_BY_NAME))
def test_every_scene_has_a_hash_in_both_modes(name):
    """The clouds' temporal settings draw a multipass folder (chapter 09): hashed too."""
    scene = SCENE_BY_NAME[name]
    assert len({store.shader_hash(scene, quick=True), store.shader_hash(scene, quick=False)}) == 2


def test_the_hash_does_not_depend_on_where_the_clone_is(tmp_path, monkeypatch):
    import shutil

    clouds = SCENE_BY_NAME["clouds"]
    here = store.shader_hash(clouds, quick=True)
    for folder in ("shaders", "common"):
        shutil.copytree(store.LIBRARY_ROOT / folder, tmp_path / folder)
    monkeypatch.setattr(store, "LIBRARY_ROOT", tmp_path)
    assert store.shader_hash(clouds, quick=True) == here


def test_the_hash_changes_with_the_defines_a_scene_runs():
    scene = SCENE_BY_NAME["spheres"]
    assert store.shader_hash(scene, quick=True) != store.shader_hash(scene, quick=False)  # other sweeps
    assert store.shader_hash(scene, True) != store.shader_hash(SCENE_BY_NAME["plane"], True)


def test_a_failed_write_leaves_the_stored_scene_as_it_was(tmp_path, monkeypatch):
    store.save_scene(fake_scene("spheres", 30.0), tmp_path)

    def half_written(buffer, allow_pickle=True, **arrays):
        buffer.write(b"PK\x03\x04 half a zip")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(store.np, "savez_compressed", half_written)
    with pytest.raises(OutputError, match="nothing was written"):
        store.save_scene(fake_scene("spheres", 40.0), tmp_path)
    assert [p.name for p in (tmp_path / "scenes").iterdir()] == ["spheres.npz"]  # no temporary left
    assert store.load_scene(tmp_path / "scenes" / "spheres.npz").results[0].psnr == 30.0


def test_a_file_that_is_not_a_stored_scene_is_refused_with_its_name(tmp_path):
    path = store.scene_file(tmp_path, "spheres")
    path.parent.mkdir()
    path.write_bytes(b"not a zip")
    with pytest.raises(OutputError, match=r"spheres.npz: not a stored bench scene"):
        store.load_all(tmp_path)


def test_the_report_from_stored_scenes_needs_one_stored(tmp_path, capsys):
    from harness.cli.main import main as cli_main

    assert cli_main(["bench", "--stored", "-o", str(tmp_path)]) == 2
    assert "no scene is stored in" in capsys.readouterr().err
    store.save_scene(fake_scene("plane"), tmp_path)
    assert cli_main(["bench", "--stored", "-o", str(tmp_path)]) == 0
    assert "| plane | quick | 8x8 | 2 |" in (tmp_path / "report.md").read_text()


def test_docs_are_refused_when_a_scene_they_cover_has_no_stored_results(tmp_path, capsys, monkeypatch):
    """A fresh results folder and `--scene plane --docs` would rewrite docs/bench.md's block from
    plane alone: refused before anything runs, naming the missing scenes."""
    from harness.bench import report, study
    from harness.cli.main import main as cli_main

    def no_run(**_kwargs):
        raise AssertionError("the bench ran")

    monkeypatch.setattr(study, "run_bench", no_run)  # were the check gone: no run, and
    monkeypatch.setattr(report, "docs_dir", lambda: tmp_path / "docs")  # no write into docs/
    out = tmp_path / "out"
    assert cli_main(["bench", "--scene", "plane", "--docs", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no stored results in" in err and "--scene spheres" in err and "--scene plane" not in err
    store.save_scene(fake_scene("plane"), out)
    assert cli_main(["bench", "--stored", "--docs", "-o", str(out)]) == 2
    assert "--scene spheres" in capsys.readouterr().err
    assert not (tmp_path / "docs").exists()
