"""Image files: PNG as the site displays it, EXR raw, and atomic writes that never lose a file."""

from __future__ import annotations

import numpy as np
import OpenImageIO as oiio
import pytest

from harness.errors import HarnessError, UsageError
from harness.image import read_image, to_display, write_image


def test_png_is_clamped_and_rounded_like_a_canvas(tmp_path):
    img = np.array([[[-1.0, 0.5, 2.0, 1.0], [0.2, 1 / 255 * 0.49, 1 / 255 * 0.51, 1.0]]], dtype=np.float32)
    assert to_display(img)[0].tolist() == [[0, 128, 255, 255], [51, 0, 1, 255]]
    path = write_image(tmp_path / "a.png", img)
    back = read_image(path)
    assert np.array_equal(np.round(back * 255).astype(int), to_display(img))


def test_exr_keeps_raw_floats(tmp_path):
    img = np.array([[[-3.5, 1e6, 0.123456789, np.inf]]], dtype=np.float32)
    back = read_image(write_image(tmp_path / "a.exr", img))
    assert back.dtype == np.float32 and np.array_equal(back, img)


def test_unknown_format_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="use .png or .exr"):
        write_image(tmp_path / "a.jpg", np.zeros((1, 1, 4), np.float32))


def test_an_interrupted_write_keeps_the_old_file_and_leaves_no_temp(tmp_path, monkeypatch):
    path = write_image(tmp_path / "keep.png", np.full((4, 4, 4), 0.5, np.float32))
    before = path.read_bytes()

    class Boom(KeyboardInterrupt):
        pass

    real_create = oiio.ImageOutput.create

    def create(name):
        out = real_create(name)

        class Half:
            def open(self, *a):
                return out.open(*a)

            def write_image(self, data):
                out.write_scanline(0, 0, data[0])  # part of the file, then the interrupt
                raise Boom()

            def close(self):
                return out.close()

            def geterror(self):
                return out.geterror()

        return Half()

    monkeypatch.setattr(oiio.ImageOutput, "create", create)
    with pytest.raises(Boom):
        write_image(path, np.zeros((4, 4, 4), np.float32))
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.png"]


def test_reading_a_missing_image_is_clear(tmp_path):
    with pytest.raises(HarnessError, match="no such image"):
        read_image(tmp_path / "nope.png")


def test_written_files_get_normal_permissions(tmp_path):
    import os
    import stat

    path = write_image(tmp_path / "p.png", np.zeros((2, 2, 4), np.float32))
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
