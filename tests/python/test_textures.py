"""Image textures and normal maps through the bindings: a textured quad under a
uniform white world renders its texels (albedo x 1), sRGB images are linearised and
Non-Color ones are not, packed bytes decode without a file, a missing file renders
pink with a warning naming the image, bad bindings raise, and a normal map at
strength 0 renders the smooth result."""
import struct
import zlib

import numpy as np
import pytest

from conftest import IDENTITY, QUAD_TRIANGLES, translation

BLENDER_OCIO = "/usr/share/blender/datafiles/colormanagement/config.ocio"

# Quad at z = 0 facing +Z with UVs (0,0) at (-1,-1) and (1,1) at (1,1).
POSITIONS = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
UV_OF_VERTEX = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)
CORNER_UVS = UV_OF_VERTEX[QUAD_TRIANGLES.reshape(-1)].reshape(-1, 3, 2)


def png_bytes(rgb8):
    """A minimal 8-bit RGB PNG of an (h, w, 3) uint8 array (row 0 at the top)."""
    h, w, _ = rgb8.shape
    raw = b"".join(b"\x00" + rgb8[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


# 2x2 image: top row red, green; bottom row blue, (128,128,128).
TEXELS = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [128, 128, 128]]], dtype=np.uint8)


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def textured_quad(core, texture_kwargs, closure_extra=None, normal_map=None, corner_normals=None,
                  corner_tangents=None):
    scene = core.SceneDesc()
    scene.color_config = BLENDER_OCIO
    tex = scene.add_texture("Checker", **texture_kwargs)
    closure = {"type": "DIFFUSE", "roughness": 0.0, "textures": {"color": tex}}
    closure.update(closure_extra or {})
    kwargs = {}
    if normal_map is not None:
        nm = dict(normal_map)
        nm["texture"] = scene.add_texture("Normals", **nm.pop("image"))
        kwargs["normal_map"] = nm
    mat = scene.add_material("Textured", closures=[closure], **kwargs)
    mesh = scene.add_mesh("quad", POSITIONS, QUAD_TRIANGLES, corner_uvs=CORNER_UVS,
                          corner_normals=corner_normals, corner_tangents=corner_tangents)
    scene.add_instance("Quad", mesh, IDENTITY, [mat])
    # Orthographic camera at z = 5 seeing exactly the quad.
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1.0,
                     half_height=1.0, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(1.0, 1.0, 1.0))
    return scene


def render(core, scene, samples=16, size=8):
    session = core.Session(scene, core.RenderSettings(samples=samples, threads=2, max_bounces=1,
                                                      filter="BOX", filter_width=1.0),
                           core.FilmDesc(size, size))
    session.start()
    assert session.wait(60.0)
    return session


def quadrant_means(image):
    """Mean RGB of the four quadrants of an (H, W, C) image whose row 0 is the bottom
    (Blender's order): returns {(col, row_from_top): rgb}."""
    h, w = image.shape[:2]
    out = {}
    for col in (0, 1):
        for row_top in (0, 1):
            y0 = (1 - row_top) * h // 2  # bottom-origin rows
            block = image[y0 + 1:y0 + h // 2 - 1, col * w // 2 + 1:(col + 1) * w // 2 - 1, :3]
            out[(col, row_top)] = block.reshape(-1, 3).mean(axis=0)
    return out


@pytest.fixture
def checker_png(tmp_path):
    path = tmp_path / "checker.png"
    path.write_bytes(png_bytes(TEXELS))
    return str(path)


@pytest.mark.parametrize("colorspace", ["sRGB", "Non-Color"])
def test_texels_at_known_pixels(core, checker_png, colorspace):
    scene = textured_quad(core, dict(path=checker_png, colorspace=colorspace, interpolation="Closest"))
    session = render(core, scene)
    assert session.warnings() == []
    q = quadrant_means(session.read_pass("Combined"))
    stored = TEXELS / 255.0
    expected = srgb_to_linear(stored) if colorspace == "sRGB" else stored
    for col in (0, 1):
        for row in (0, 1):
            np.testing.assert_allclose(q[(col, row)], expected[row, col], atol=0.02,
                                       err_msg=f"texel ({col}, {row}) in {colorspace}")


def test_srgb_and_non_color_differ_on_grey(core, checker_png):
    grey = {}
    for cs in ("sRGB", "Non-Color"):
        session = render(core, textured_quad(core, dict(path=checker_png, colorspace=cs,
                                                        interpolation="Closest")))
        grey[cs] = quadrant_means(session.read_pass("Combined"))[(1, 1)]
    np.testing.assert_allclose(grey["Non-Color"], 128 / 255, atol=0.02)
    np.testing.assert_allclose(grey["sRGB"], srgb_to_linear(128 / 255), atol=0.02)


def test_packed_bytes_decode_in_memory(core, checker_png):
    data = open(checker_png, "rb").read()
    scene = textured_quad(core, dict(path="//missing/but/packed.png", data=data,
                                     colorspace="Non-Color", interpolation="Closest"))
    session = render(core, scene)
    assert session.warnings() == []
    q = quadrant_means(session.read_pass("Combined"))
    np.testing.assert_allclose(q[(0, 0)], [1, 0, 0], atol=0.02)


def test_missing_file_renders_pink_and_names_the_image(core, tmp_path):
    scene = textured_quad(core, dict(path=str(tmp_path / "nope.png")))
    session = render(core, scene)
    warnings = session.warnings()
    assert any("'Checker'" in w and "pink" in w for w in warnings), warnings
    image = session.read_pass("Combined")[..., :3].reshape(-1, 3).mean(axis=0)
    np.testing.assert_allclose(image, [1, 0, 1], atol=0.02)


def test_clip_extension_is_black_outside(core, checker_png):
    scene = core.SceneDesc()
    tex = scene.add_texture("Checker", path=checker_png, colorspace="Non-Color", extension="CLIP",
                            interpolation="Closest")
    mat = scene.add_material("T", closures=[{"type": "DIFFUSE", "roughness": 0.0,
                                             "textures": {"color": tex}}])
    mesh = scene.add_mesh("quad", POSITIONS, QUAD_TRIANGLES, corner_uvs=CORNER_UVS * 2.0)
    scene.add_instance("Quad", mesh, IDENTITY, [mat])
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1.0,
                     half_height=1.0, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(1.0, 1.0, 1.0))
    q = quadrant_means(render(core, scene).read_pass("Combined"))
    np.testing.assert_allclose(q[(1, 0)], [0, 0, 0], atol=0.02)   # uv in (1..2, 1..2): outside
    # uv in (0..1, 0..1): the whole image in the bottom-left quadrant, its mean.
    np.testing.assert_allclose(q[(0, 1)], (TEXELS / 255.0).reshape(-1, 3).mean(axis=0), atol=0.02)


def test_bad_texture_bindings_raise(core, checker_png):
    scene = core.SceneDesc()
    with pytest.raises(ValueError, match="out of range"):
        scene.add_material("M", closures=[{"type": "DIFFUSE", "textures": {"color": 0}}])
    tex = scene.add_texture("T", path=checker_png)
    with pytest.raises(ValueError, match="textures"):
        scene.add_material("M", closures=[{"type": "DIFFUSE", "textures": {"weight": tex}}])
    with pytest.raises(TypeError, match="dict"):
        scene.add_material("M", closures=[{"type": "DIFFUSE", "textures": [tex]}])
    with pytest.raises(ValueError, match="output"):
        scene.add_material("M", closures=[{"type": "DIFFUSE",
                                           "textures": {"roughness": {"texture": tex, "output": "X"}}}])
    with pytest.raises(ValueError, match="out of range"):
        scene.add_material("M", normal_map={"texture": 3})
    with pytest.raises(ValueError, match="space"):
        scene.add_material("M", normal_map={"texture": tex, "space": "UV"})
    with pytest.raises(ValueError, match="extension"):
        scene.add_texture("U", path=checker_png, extension="MIRROR")
    with pytest.raises(ValueError, match="path or packed"):
        scene.add_texture("U")
    with pytest.raises(ValueError, match="corner_tangents"):
        scene.add_mesh("m", POSITIONS, QUAD_TRIANGLES, corner_tangents=np.zeros((2, 3, 3), np.float32))
    with pytest.raises(ValueError, match="not a tile number"):
        scene.add_texture("U", udim_tiles=[(1000, tex)])
    with pytest.raises(ValueError, match="added before it"):
        scene.add_texture("U", udim_tiles=[(1001, tex + 1)])
    udim = scene.add_texture("U", udim_tiles=[(1001, tex)])
    with pytest.raises(ValueError, match="added before it"):  # a UDIM image is no tile
        scene.add_texture("V", udim_tiles=[(1002, udim)])
    with pytest.raises(ValueError, match="empty"):
        scene.add_texture("V", udim_tiles=[])
    info = scene.texture_info(0)
    assert info["name"] == "T" and info["colorspace"] == "sRGB" and info["extension"] == "REPEAT"


def _lit_quad_luminance(core, normal_png, strength, tangents):
    """A quad under a grazing sun-like point light, normal-mapped."""
    scene = core.SceneDesc()
    scene.color_config = BLENDER_OCIO
    nm = scene.add_texture("Normals", path=normal_png, colorspace="Non-Color")
    mat = scene.add_material("N", closures=[{"type": "DIFFUSE", "roughness": 0.0,
                                             "color": (0.8, 0.8, 0.8)}],
                             normal_map={"texture": nm, "space": "TANGENT", "strength": strength})
    normals = np.tile(np.array([0, 0, 1], np.float32), (2, 3, 1))
    mesh = scene.add_mesh("quad", POSITIONS, QUAD_TRIANGLES, corner_uvs=CORNER_UVS,
                          corner_normals=normals, corner_tangents=tangents)
    scene.add_instance("Quad", mesh, IDENTITY, [mat])
    scene.add_light("Lamp", "POINT", translation(4.0, 0.0, 1.0), (2000.0,) * 3)
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1.0,
                     half_height=1.0, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(0.0, 0.0, 0.0))
    image = render(core, scene, samples=32, size=8).read_pass("Combined")[..., :3]
    return float(image.mean())


def test_normal_map_strength(core, tmp_path):
    # A map tilting normals towards +X (tangent), where the lamp is: brighter at strength 1.
    tilt = np.full((4, 4, 3), 0, np.uint8)
    tilt[..., 0], tilt[..., 1], tilt[..., 2] = 218, 128, 218  # ~ (0.71, 0, 0.71)
    path = tmp_path / "tilt.png"
    path.write_bytes(png_bytes(tilt))
    tangents = np.zeros((2, 3, 4), np.float32)
    tangents[..., 0], tangents[..., 3] = 1.0, 1.0
    flat_png = tmp_path / "flat.png"
    flat = np.zeros((4, 4, 3), np.uint8)
    flat[..., 0], flat[..., 1], flat[..., 2] = 128, 128, 255
    flat_png.write_bytes(png_bytes(flat))
    smooth = _lit_quad_luminance(core, str(flat_png), 1.0, tangents)
    zero = _lit_quad_luminance(core, str(path), 0.0, tangents)
    one = _lit_quad_luminance(core, str(path), 1.0, tangents)
    assert abs(zero - smooth) < 0.02 * smooth, (zero, smooth)
    assert one > 1.5 * smooth, (one, smooth)
    # The tangent reversed (-X, as a mirrored UV island gives) turns the normals away.
    mirrored = tangents.copy()
    mirrored[..., 0] = -1.0
    away = _lit_quad_luminance(core, str(path), 1.0, mirrored)
    assert away < 0.8 * smooth, (away, smooth)
