"""Float64 references for the hard-case scenes in tests/data/hard (the thesis camera)."""

from __future__ import annotations

import numpy as np


def thesis_rays(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Ray origin and unit directions per pixel, row 0 at the top, in float64 (Code 1's camera)."""
    ys, xs = np.mgrid[0:height, 0:width].astype(np.float64)
    frag = np.stack([xs + 0.5, (height - 1 - ys) + 0.5], axis=-1)
    uv = (frag - 0.5 * np.array([width, height])) / height
    d = np.concatenate([uv, np.full((height, width, 1), -1.0)], axis=-1)  # (uv, 0) - (0, 0, 1)
    return np.array([0.0, 0.0, 1.0]), d / np.linalg.norm(d, axis=-1, keepdims=True)


def sphere_hits(width: int, height: int, center, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """(hit mask, t) of the rays against a sphere, exactly (t = inf where missed)."""
    ro, rd = thesis_rays(width, height)
    oc = ro - np.asarray(center, dtype=np.float64)
    b = rd @ oc
    c = oc @ oc - radius * radius
    disc = b * b - c
    hit = disc >= 0
    t = np.where(hit, -b - np.sqrt(np.maximum(disc, 0)), np.inf)
    hit &= t > 0
    return hit, np.where(hit, t, np.inf)


def plane_hits(width: int, height: int, height_of_plane: float, max_distance: float):
    """(hit mask, t) of the rays against the plane y = height_of_plane within max_distance."""
    ro, rd = thesis_rays(width, height)
    with np.errstate(divide="ignore"):
        t = (height_of_plane - ro[1]) / rd[..., 1]
    hit = (rd[..., 1] < 0) & (t <= max_distance)
    return hit, np.where(hit, t, np.inf)
