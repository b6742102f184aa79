"""The golden comparator passes what another CPU may change and fails real changes."""

from __future__ import annotations

import numpy as np
import pytest

from harness.compare import compare_images, write_failure_artifacts
from harness.manifest import load_manifest


@pytest.fixture(scope="module")
def chapter1(session):
    fig = next(f for f in load_manifest() if f.name == "ch01-traced-spheres")
    return session.render_file(fig.shader_path, fig.settings(golden=True), fig.defines).image


def test_identical_passes(chapter1):
    assert compare_images(chapter1, chapter1).ok


def test_one_level_noise_on_edges_passes(chapter1):
    noisy = chapter1.copy()
    rng = np.random.default_rng(1)
    idx = rng.choice(noisy.shape[0] * noisy.shape[1], size=200, replace=False)
    flat = noisy.reshape(-1, 4)
    flat[idx, :3] = np.clip(flat[idx, :3] + rng.choice([-2, 2], size=(200, 3)) / 255, 0, 1)
    result = compare_images(noisy, chapter1)
    assert result.ok, result.summary()


@pytest.mark.parametrize("shift", [2, 3])
def test_a_moved_object_fails(chapter1, shift):
    moved = np.roll(chapter1, shift, axis=1)
    result = compare_images(moved, chapter1)
    assert not result.ok, result.summary()


def test_a_changed_colour_fails(chapter1):
    recoloured = chapter1.copy()
    recoloured[..., 0] *= 0.9
    result = compare_images(recoloured, chapter1)
    assert not result.ok, result.summary()


def test_another_view_of_the_same_shader_fails(session, chapter1):
    fig = next(f for f in load_manifest() if f.name == "ch01-traced-spheres-albedo")
    albedo = session.render_file(fig.shader_path, fig.settings(golden=True), fig.defines).image
    assert not compare_images(albedo, chapter1).ok


def test_size_mismatch_is_reported(chapter1):
    with pytest.raises(ValueError, match="size differs"):
        compare_images(chapter1[:-1], chapter1)


def test_failure_artifacts_are_written(tmp_path, chapter1):
    paths = write_failure_artifacts(tmp_path, "x", np.roll(chapter1, 3, axis=1), chapter1)
    assert [p.name for p in paths] == ["x.actual.png", "x.golden.png", "x.diff.png"]
    assert all(p.is_file() for p in paths)
