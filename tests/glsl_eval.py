"""Evaluate GLSL library functions on many points on the GPU, for numeric tests against numpy.

The points are made inside the shader from an integer hash of the point's index (PCG, over uint),
which `random_signed` reproduces bit for bit in numpy: a texture would carry them at lowp
(~1e-3) precision. Each hashed coordinate is a multiple of 2^-23 in [-1, 1), built with exact
float32 operations only, so scaling it by a power of two keeps GPU and numpy points identical.

One render evaluates `functions` functions at `n` points each: pixel k (counted from the bottom
left, row by row) is point k % n of function k // n. The GLSL `body` defines

    vec3 compute(int fn, uint i)   // fn in [0, functions), i in [0, n)

and may call `hashSigned(i, stream)` (one coordinate in [-1, 1)), `hashPoint2/3/4(i, stream)`.
Only three outputs per point come back: Shadertoy's main() forces alpha to 1.

    out = eval_glsl(session, body, n=4096, functions=3, includes=["common/sdf3d.glsl"])
    out.shape == (3, 4096, 3)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from harness.render import FrameSettings
from harness.session import Session

WIDTH = 128

PRELUDE = """
// PCG hash (Jarzynski and Olano 2020, "Hash Functions for GPU Rendering"), one uint to one uint.
uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
// A coordinate in [-1, 1), an exact multiple of 2^-23 (24 hash bits, exact float operations).
float hashSigned(uint i, uint stream) {
    uint h = pcgHash(i + pcgHash(stream));
    return (float(h >> 8u) - 8388608.0) / 8388608.0;
}
vec2 hashPoint2(uint i, uint s) { return vec2(hashSigned(i, s), hashSigned(i, s + 1u)); }
vec3 hashPoint3(uint i, uint s) { return vec3(hashPoint2(i, s), hashSigned(i, s + 2u)); }
vec4 hashPoint4(uint i, uint s) { return vec4(hashPoint3(i, s), hashSigned(i, s + 3u)); }
"""

MAIN = """
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    int k = int(fragCoord.x) + int(fragCoord.y) * int(iResolution.x);
    int fn = k / GLSL_EVAL_N;
    uint i = uint(k - fn * GLSL_EVAL_N);
    fragColor = vec4(fn < GLSL_EVAL_FUNCTIONS ? compute(fn, i) : vec3(0.0), 1.0);
}
"""


def pcg_hash(v: np.ndarray) -> np.ndarray:
    """The PRELUDE's pcgHash in uint32 numpy arithmetic (wrapping like GLSL's uint)."""
    v = np.asarray(v, dtype=np.uint32)
    state = v * np.uint32(747796405) + np.uint32(2891336453)
    word = ((state >> ((state >> np.uint32(28)) + np.uint32(4))) ^ state) * np.uint32(277803737)
    return (word >> np.uint32(22)) ^ word


def random_signed(n: int, stream: int) -> np.ndarray:
    """`hashSigned(i, stream)` for i in [0, n), as float64 (the values are exact in float32)."""
    i = np.arange(n, dtype=np.uint32)
    h = pcg_hash(i + pcg_hash(np.array([stream], dtype=np.uint32)))
    return ((h >> np.uint32(8)).astype(np.float64) - 8388608.0) / 8388608.0


def random_points(n: int, stream: int, dim: int) -> np.ndarray:
    """`hashPoint<dim>(i, stream)` for i in [0, n): an (n, dim) float64 array."""
    return np.stack([random_signed(n, stream + c) for c in range(dim)], axis=1)


def shader_text(body: str, n: int, functions: int, includes: Sequence[str]) -> str:
    lines = [f'#include "{path}"' for path in includes]
    lines += [f"#define GLSL_EVAL_N {n}", f"#define GLSL_EVAL_FUNCTIONS {functions}", PRELUDE, body, MAIN]
    return "\n".join(lines)


def eval_glsl(
    session: Session,
    body: str,
    n: int,
    functions: int = 1,
    includes: Sequence[str] = (),
    defines: dict[str, str] | None = None,
) -> np.ndarray:
    """Render `body`'s `compute` at n points for each of `functions` functions: (functions, n, 3) float32."""
    total = n * functions
    height = -(-total // WIDTH)
    text = shader_text(body, n, functions, includes)
    image = session.render_string(text, FrameSettings(WIDTH, height), defines, name="tests/glsl_eval").image
    flat = image[::-1].reshape(-1, 4)[:total, :3]  # row 0 of the image is the top: count from the bottom
    return flat.reshape(functions, n, 3)
