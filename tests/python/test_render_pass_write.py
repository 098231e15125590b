"""write_render_pass: the fast copy into Blender 3.x's RenderPass struct. A ctypes
struct laid out as RE_pipeline.h declares it stands in for Blender's: a matching
header is written exactly (the same pixels read_pass returns); a null address or
any mismatch in channels, size, name or rect returns False and writes nothing."""
import ctypes

import numpy as np
import pytest


class RenderPass(ctypes.Structure):
    """Blender 3.x source/blender/render/RE_pipeline.h, struct RenderPass."""


RenderPass._fields_ = [
    ("next", ctypes.POINTER(RenderPass)),
    ("prev", ctypes.POINTER(RenderPass)),
    ("channels", ctypes.c_int),
    ("name", ctypes.c_char * 64),
    ("chan_id", ctypes.c_char * 8),
    ("rect", ctypes.POINTER(ctypes.c_float)),
    ("rectx", ctypes.c_int),
    ("recty", ctypes.c_int),
    ("fullname", ctypes.c_char * 64),
    ("view", ctypes.c_char * 64),
    ("view_id", ctypes.c_int),
    ("pad", ctypes.c_int),
]

W, H, C = 24, 16, 4
SENTINEL = -7.0


def test_module_agrees_with_the_ctypes_layout(core):
    assert core.RENDER_PASS_STRUCT_SIZE == ctypes.sizeof(RenderPass) == 248
    assert core.RENDER_PASS_RECT_OFFSET == RenderPass.rect.offset == 96


@pytest.fixture(scope="module")
def session(core):
    from conftest import quad_scene
    s = core.Session(quad_scene(core), core.RenderSettings(samples=2), core.FilmDesc(W, H))
    s.start()
    assert s.wait(60.0)
    return s


def make_pass(name=b"Combined", channels=C, width=W, height=H, with_rect=True):
    buffer = np.full(width * height * channels, SENTINEL, dtype=np.float32)
    rp = RenderPass()
    rp.channels = channels
    rp.name = name
    rp.chan_id = b"RGBA"
    rp.rectx, rp.recty = width, height
    rp.fullname = b"ViewLayer.Combined"
    if with_rect:
        rp.rect = buffer.ctypes.data_as(ctypes.POINTER(ctypes.c_float))
    return rp, buffer


def test_matching_header_is_written(session):
    rp, buffer = make_pass()
    assert session.write_render_pass("Combined", ctypes.addressof(rp), W, H, C) is True
    expected = session.read_pass("Combined").ravel()
    np.testing.assert_array_equal(buffer, expected)
    assert not (buffer == SENTINEL).any()


def test_null_pointer_is_rejected(session):
    assert session.write_render_pass("Combined", 0, W, H, C) is False


@pytest.mark.parametrize("field,value", [
    ("channels", 3),
    ("rectx", W - 1),
    ("recty", H + 1),
    ("name", b"Combine"),
    ("name", b"Diffuse Direct"),
])
def test_mismatched_header_is_rejected(session, field, value):
    rp, buffer = make_pass()
    setattr(rp, field, value)
    assert session.write_render_pass("Combined", ctypes.addressof(rp), W, H, C) is False
    assert (buffer == SENTINEL).all(), "a rejected header must not be written"


def test_unterminated_name_is_rejected(session):
    rp, buffer = make_pass()
    ctypes.memmove(ctypes.addressof(rp) + RenderPass.name.offset, b"X" * 64, 64)
    assert session.write_render_pass("Combined", ctypes.addressof(rp), W, H, C) is False
    assert (buffer == SENTINEL).all()


def test_null_rect_is_rejected(session):
    rp, _ = make_pass(with_rect=False)
    assert session.write_render_pass("Combined", ctypes.addressof(rp), W, H, C) is False


def test_caller_size_must_match_the_session(session):
    rp, buffer = make_pass(width=W + 2)
    with pytest.raises(ValueError, match="write_render_pass: pass 'Combined' is 24 x 16 x 4"):
        session.write_render_pass("Combined", ctypes.addressof(rp), W + 2, H, C)
    assert (buffer == SENTINEL).all()


def test_unknown_pass_name_raises(session):
    rp, _ = make_pass(name=b"Nope")
    with pytest.raises(ValueError):
        session.write_render_pass("Nope", ctypes.addressof(rp), W, H, C)


def test_negative_pointer_is_type_error(session):
    with pytest.raises(TypeError):
        session.write_render_pass("Combined", -1, W, H, C)
