"""Materials and their closures (add_material: colours, IOR, roughness, every number
field, normal maps, tangents), the world, and image textures (add_texture: packed bytes
through odd buffers, truncated and lying files, paths, colour spaces, UDIM tiles)."""
import math
import os
import struct
import tempfile
import zlib

import numpy as np

from fuzz_support import (IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, Lazy, case, quad_scene,
                          render_both_kernels, rng_for, translation)

CLOSURE_TYPES = ("DIFFUSE", "GLOSSY", "GLASS", "REFRACTION", "TRANSLUCENT", "PRINCIPLED", "ANISOTROPIC")
DISTRIBUTIONS = ("SHARP", "BECKMANN", "GGX", "MULTI_GGX")
NUMBER_FIELDS = ("metallic", "specular", "specular_tint", "sheen", "sheen_tint", "clearcoat",
                 "clearcoat_roughness", "transmission", "transmission_roughness", "subsurface",
                 "anisotropic", "anisotropic_rotation")
BAD_COLOURS = {"3e38": (3e38,) * 3, "1e39": (1e39,) * 3, "inf": (math.inf,) * 3, "nan": (math.nan, 0.0, 0.0),
               "negative": (-1.0, 0.5, 0.5), "denormal": (5e-324,) * 3, "length_1": (1.0,), "str": "red"}
BAD_IORS = {"0": 0.0, "1e-30": 1e-30, "denormal": 5e-324, "negative": -1.5, "nan": math.nan, "inf": math.inf,
            "1": 1.0, "1000": 1000.0, "1e30": 1e30}
BAD_ROUGHNESS = {"nan": math.nan, "negative": -1.0, "2": 2.0, "1e-30": 1e-30, "0": 0.0, "1": 1.0}

# ---- materials and closures ---------------------------------------------------------


def render_material(core, closures=None, uvs=False, textures=(), **material_kwargs):
    """The quad with the fuzzed material, its textures added first, rendered with both
    kernels under a lamp and a dim world (so every light component has a value)."""
    scene = core.SceneDesc()
    for index, texture in enumerate(textures):
        scene.add_texture(f"Image{index}", **texture)
    material = scene.add_material("Fuzzed", closures=closures, **material_kwargs)
    corner_uvs = QUAD_POSITIONS[QUAD_TRIANGLES.reshape(-1), :2].reshape(-1, 3, 2) * 0.5 + 0.5 if uvs else None
    mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES, corner_uvs=corner_uvs)
    scene.add_instance("Quad", mesh, IDENTITY, [material])
    # A second, plain quad behind, seen through transmissive closures.
    back = scene.add_material("back")
    scene.add_instance("Back", mesh, translation(0.0, 0.0, -1.0), [back])
    scene.add_light("Lamp", "POINT", translation(0.3, 0.0, 2.0), (200.0,) * 3, radius=0.1)
    scene.set_camera(projection="PERSP", matrix=translation(0.0, 0.0, 5.0), half_width=0.15,
                     half_height=0.15, clip_start=0.1, clip_end=100.0)
    scene.set_world(background=(0.1, 0.1, 0.1))
    render_both_kernels(core, scene)


def closure_field_cases(closure_type):
    prefix = f"closure/{closure_type.lower()}"
    for field in ("color", "weight", "subsurface_color"):
        for label, colour in BAD_COLOURS.items():
            yield case(f"{prefix}/{field}/{label}", render_material,
                       closures=[{"type": closure_type, field: colour}])
    for label, ior in BAD_IORS.items():
        yield case(f"{prefix}/ior/{label}", render_material, closures=[{"type": closure_type, "ior": ior}])
    for distribution in DISTRIBUTIONS:
        for label, roughness in BAD_ROUGHNESS.items():
            closure = {"type": closure_type, "distribution": distribution, "roughness": roughness}
            yield case(f"{prefix}/{distribution.lower()}/roughness_{label}", render_material, closures=[closure])


def principled_number_cases():
    for field in NUMBER_FIELDS:
        for label, value in {"nan": math.nan, "inf": math.inf, "3e38": 3e38, "1e39": 1e39,
                             "negative": -1.0, "1e300": 1e300}.items():
            for closure_type in ("PRINCIPLED", "ANISOTROPIC"):
                # Half transmissive, so the transmission lobes see the value too.
                closure = {"type": closure_type, "transmission": 0.5, field: value}
                yield case(f"closure/{closure_type.lower()}/{field}/{label}", render_material, closures=[closure])


def closure_structure_cases():
    structures = {"str": "DIFFUSE", "dict": {"type": "DIFFUSE"}, "int_item": [1], "empty_dict": [{}],
                  "type_int": [{"type": 5}], "type_unknown": [{"type": "VELVET"}],
                  "unknown_field": [{"type": "DIFFUSE", "colour": (1, 1, 1)}],
                  "distribution_unknown": [{"type": "GLOSSY", "distribution": "PHONG"}],
                  "zero_weights": [{"type": "DIFFUSE", "weight": (0.0, 0.0, 0.0)}],
                  "thousand_closures": [{"type": "GLOSSY", "roughness": 0.5, "weight": (1e-3,) * 3}] * 1000,
                  "weights_3e38_each": [{"type": "DIFFUSE", "weight": (3e38,) * 3}] * 4,
                  "glass_sharp_ior_1": [{"type": "GLASS", "distribution": "SHARP", "ior": 1.0}],
                  "non_str_key": [{"type": "DIFFUSE", 5: 1.0}]}
    for label, closures in structures.items():
        yield case(f"closure/structure/{label}", render_material, closures=closures)


def material_colour_cases():
    for field in ("base_color", "emission"):
        for label, colour in BAD_COLOURS.items():
            yield case(f"material/{field}/{label}", render_material, **{field: colour})
    for label, index in {"minus_1": -1, "2_31": 2**31}.items():
        yield case(f"material/pass_index/{label}", render_material, pass_index=index)


def normal_map_cases():
    image = dict(data=png_bytes(np.full((2, 2, 3), 128, np.uint8)), path="n.png", colorspace="Non-Color")
    for label, strength in {"nan": math.nan, "inf": math.inf, "1e39": 1e39, "3e38": 3e38, "negative": -1.0,
                            "1e30": 1e30, "0": 0.0}.items():
        yield case(f"normal_map/strength/{label}", render_material, uvs=True, textures=[image],
                   normal_map={"texture": 0, "strength": strength})
    for label, texture in {"minus_1": -1, "99": 99, "2_63": 2**63, "str": "0", "float": 0.5, "bool": True}.items():
        yield case(f"normal_map/texture/{label}", render_material, textures=[image], normal_map={"texture": texture})
    for label, normal_map in {"not_dict": 0, "no_texture": {"strength": 1.0}, "space_uv": {"texture": 0, "space": "UV"},
                              "unknown_key": {"texture": 0, "scale": 1}}.items():
        yield case(f"normal_map/{label}", render_material, textures=[image], normal_map=normal_map)
    for space in ("TANGENT", "OBJECT", "WORLD"):
        yield case(f"normal_map/{space.lower()}_without_uvs", render_material, textures=[image],
                   normal_map={"texture": 0, "space": space})
    for label, tangent in {"uv_map": "UV_MAP", "radial_x": "RADIAL_X", "lowercase": "uv_map", "empty": ""}.items():
        yield case(f"material/tangent/{label}", render_material, tangent=tangent,
                   closures=[{"type": "ANISOTROPIC", "anisotropic": 0.9, "roughness": 0.3}])


def render_world(core, background):
    scene = quad_scene(core)
    scene.set_world(background=background)
    render_both_kernels(core, scene)


def world_cases():
    for label, colour in BAD_COLOURS.items():
        yield case(f"world/background/{label}", render_world, background=colour)


# ---- image textures -----------------------------------------------------------------


def png_bytes(rgb8):
    """A minimal 8-bit RGB PNG of an (h, w, 3) uint8 array."""
    height, width, _ = rgb8.shape
    raw = b"".join(b"\x00" + rgb8[y].tobytes() for y in range(height))
    return png_file(width, height, zlib.compress(raw))


def png_file(width, height, idat):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


CHECKER = png_bytes(np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [128, 128, 128]]], np.uint8))


def textured(core, **texture):
    """The quad with a diffuse colour read from the fuzzed image."""
    closures = [{"type": "DIFFUSE", "textures": {"color": 0, "roughness": {"texture": 0, "output": "ALPHA"}}}]
    render_material(core, closures=closures, uvs=True, textures=[texture])


def packed_buffer_variants():
    """The checker PNG's bytes behind buffers the packed-file reader must copy correctly."""
    as_array = np.frombuffer(CHECKER, np.uint8)
    padded = np.frombuffer(CHECKER + b"\0" * (-len(CHECKER) % 4), np.uint8)
    yield "bytes", CHECKER
    yield "bytearray", bytearray(CHECKER)
    yield "memoryview", memoryview(CHECKER)
    yield "numpy_uint8", as_array.copy()
    yield "reversed_view", as_array[::-1]
    # Large enough to be a mapping of its own, so reading past its end faults.
    yield "reversed_view_64mb", Lazy(lambda: np.frombuffer(CHECKER + bytes(64 << 20), np.uint8)[::-1])
    yield "strided_view", np.repeat(as_array, 2)[::2]
    yield "memoryview_strided", memoryview(np.repeat(as_array, 2))[::2]
    yield "two_dimensional", padded.reshape(-1, 4)
    yield "fortran_2d", np.asfortranarray(padded.reshape(-1, 4))
    yield "transposed_2d", padded.reshape(-1, 4).T
    yield "float32_items", padded.view(np.float32)
    yield "reversed_float32_items", padded.view(np.float32)[::-1]
    yield "broadcast_million", np.broadcast_to(as_array[:1], (1_000_000,))
    yield "str", CHECKER.decode("latin-1")
    yield "int", 5


def garbage(label, length):
    return bytes(rng_for(label).integers(0, 256, length, np.uint8))


def lying_files():
    """Truncated, garbage and lying image files: (label, extension, bytes, needs tens of GB)."""
    for length in (1, 8, 16, 33, len(CHECKER) // 2, len(CHECKER) - 1):
        yield f"png_truncated_{length}", ".png", CHECKER[:length], False
    yield "png_claims_2e9_square", ".png", png_file(2_000_000_000, 2_000_000_000, zlib.compress(bytes(64))), True
    yield "png_claims_zero_size", ".png", png_file(0, 0, zlib.compress(b"")), False
    yield "png_bad_idat", ".png", png_file(2, 2, b"not zlib data"), False
    hdr = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"
    yield "hdr_claims_2e9_square", ".hdr", hdr + b"-Y 2000000000 +X 2000000000\n" + bytes(64), True
    yield "hdr_truncated", ".hdr", hdr + b"-Y 4 +X 4\n\x02\x02", False
    yield "ppm_claims_2e9_square", ".ppm", b"P6\n2000000000 2000000000\n255\n" + bytes(64), True
    yield "exr_magic_garbage", ".exr", b"\x76\x2f\x31\x01" + garbage("exr", 200), False
    yield "jpeg_magic_garbage", ".jpg", b"\xff\xd8\xff\xe0" + garbage("jpeg", 200), False
    yield "tiff_magic_garbage", ".tif", b"II*\0" + garbage("tiff", 200), False
    yield "random_10k", ".png", garbage("random_10k", 10_000), False
    yield "text", ".png", b"hello, world", False
    yield "empty", ".png", b"", False


def textured_file(core, extension, data):
    """The image written to a file of its own and read from its path."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "image" + extension)
        with open(path, "wb") as file:
            file.write(data)
        textured(core, path=path)


def texture_data_cases():
    for label, data in packed_buffer_variants():
        yield case(f"texture/data/{label}", textured, path="packed.png", data=data,
                   wrong_type=label in ("str", "int"))
    for label, extension, data, big in lying_files():
        yield case(f"texture/file/{label}/packed", textured, path="packed" + extension, data=data, big_memory=big)
        yield case(f"texture/file/{label}/packed_no_extension", textured, path="packed", data=data,
                   big_memory=big)
        yield case(f"texture/file/{label}/on_disk", textured_file, extension=extension, data=data, big_memory=big)
        yield case(f"texture/file/{label}/on_disk_no_extension", textured_file, extension="", data=data,
                   big_memory=big)
    yield case("texture/file/valid_png/packed_no_extension", textured, path="packed", data=CHECKER)
    yield case("texture/file/valid_png/packed_empty_path", textured, path="", data=CHECKER)
    yield case("texture/file/valid_png/on_disk_no_extension", textured_file, extension="", data=CHECKER)


def texture_path_cases():
    paths = {"missing": "/nonexistent/image.png", "directory": "/tmp", "dev_null": "/dev/null",
             "dev_zero": "/dev/zero", "nul_inside": "/tmp/a\0b.png", "long_100k": "/tmp/" + "a" * 100_000 + ".png",
             "surrogate": "/tmp/\udcff.png", "relative_blender": "//textures/x.png",
             "proc_self_status": "/proc/self/status"}
    for label, path in paths.items():
        yield case(f"texture/path/{label}", textured, path=path)
    for label, colorspace in {"empty": "", "unknown": "NoSuchSpace", "non_ascii": "sRGB é"}.items():
        yield case(f"texture/colorspace/{label}", textured, data=CHECKER, path="c.png", colorspace=colorspace)
    for field in ("extension", "interpolation"):
        yield case(f"texture/{field}/unknown", textured, data=CHECKER, path="c.png", **{field: "MIRROR"})


def render_udim(core, tiles):
    scene = core.SceneDesc()
    scene.add_texture("Tile", data=CHECKER, path="t.png")
    scene.add_texture("Udim", udim_tiles=tiles)
    closures = [{"type": "DIFFUSE", "textures": {"color": scene.texture_count - 1}}]
    material = scene.add_material("Fuzzed", closures=closures)
    uvs = QUAD_POSITIONS[QUAD_TRIANGLES.reshape(-1), :2].reshape(-1, 3, 2) * 5.0
    mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES, corner_uvs=uvs)
    scene.add_instance("Quad", mesh, IDENTITY, [material])
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1.0, half_height=1.0)
    scene.set_world(background=(1.0, 1.0, 1.0))
    render_both_kernels(core, scene)


def udim_cases():
    tiles = {"valid": [(1001, 0)], "negative_texture": [(1001, -1)], "tile_2_31": [(2**31, 0)],
             "texture_2_63": [(1001, 2**63)], "duplicate_tiles": [(1001, 0), (1001, 0)],
             "thousand_tiles": [(1001 + i, 0) for i in range(1000)], "tile_1000000": [(1000000, 0)]}
    for label, value in tiles.items():
        yield case(f"texture/udim/{label}", render_udim, tiles=value)
    for label, value in {"str_tile": [("a", 0)], "short_tuple": [(1001,)], "not_a_list": 1001}.items():
        yield case(f"texture/udim/{label}", render_udim, tiles=value, wrong_type=True)


def render_with_color_config(core, color_config):
    scene = core.SceneDesc()
    scene.color_config = color_config
    scene.add_texture("Image", data=CHECKER, path="c.png", colorspace="sRGB")
    material = scene.add_material("Fuzzed", closures=[{"type": "DIFFUSE", "textures": {"color": 0}}])
    mesh = scene.add_mesh("quad", QUAD_POSITIONS, QUAD_TRIANGLES)
    scene.add_instance("Quad", mesh, IDENTITY, [material])
    scene.set_camera(projection="ORTHO", matrix=translation(0.0, 0.0, 5.0), half_width=1.0, half_height=1.0)
    render_both_kernels(core, scene)


def color_config_cases():
    for label, path in {"missing": "/nonexistent/config.ocio", "directory": "/tmp", "not_ocio": "/etc/hostname",
                        "dev_null": "/dev/null", "surrogate": "/tmp/\udcff.ocio"}.items():
        yield case(f"texture/color_config/{label}", render_with_color_config, color_config=path)


def cases():
    for closure_type in CLOSURE_TYPES:
        yield from closure_field_cases(closure_type)
    yield from principled_number_cases()
    yield from closure_structure_cases()
    yield from material_colour_cases()
    yield from normal_map_cases()
    yield from world_cases()
    yield from texture_data_cases()
    yield from texture_path_cases()
    yield from udim_cases()
    yield from color_config_cases()
