"""Image files: PNG (8-bit, clamped, as the site displays it) and EXR (raw float32), written
atomically (harness.files)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from .errors import HarnessError, UsageError
from .files import write_atomic

FORMATS = {".png": "uint8", ".exr": "float"}


def to_display(image: np.ndarray) -> np.ndarray:
    """Float RGBA to the 8-bit values a WebGL canvas shows: clamp to [0,1], round to nearest."""
    rgba = np.nan_to_num(np.asarray(image, dtype=np.float32), nan=0.0, posinf=1.0, neginf=0.0)
    return (np.clip(rgba, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def check_output_path(path: str | Path) -> Path:
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise UsageError(f"{path}: unknown image type {path.suffix!r}; use .png or .exr")
    return path


def write_image(path: str | Path, image: np.ndarray) -> Path:
    """Write H x W x C `image` (row 0 at top) to .png or .exr atomically; return the path."""
    path = check_output_path(path)
    data = to_display(image) if path.suffix.lower() == ".png" else np.asarray(image, dtype=np.float32)

    def write(tmp: str) -> None:
        h, w = data.shape[:2]
        channels = 1 if data.ndim == 2 else data.shape[2]
        out = oiio.ImageOutput.create(tmp)
        if out is None:
            raise HarnessError(f"{path}: OpenImageIO cannot write this format: {oiio.geterror()}")
        spec = oiio.ImageSpec(w, h, channels, FORMATS[path.suffix.lower()])
        if path.suffix.lower() == ".exr":
            spec.attribute("compression", "zip")
        if not out.open(tmp, spec) or not out.write_image(data) or not out.close():
            raise HarnessError(f"{path}: write failed: {out.geterror()}")

    return write_atomic(path, write)


def read_image(path: str | Path) -> np.ndarray:
    """Read an image as float32 H x W x C (PNG values in [0,1]); row 0 at top."""
    path = Path(path)
    if not path.is_file():
        raise HarnessError(f"{path}: no such image")
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise HarnessError(f"{path}: cannot read: {oiio.geterror()}")
    try:
        data = inp.read_image("float")
    finally:
        inp.close()
    if data is None:
        raise HarnessError(f"{path}: cannot read pixels")
    return np.asarray(data, dtype=np.float32)
