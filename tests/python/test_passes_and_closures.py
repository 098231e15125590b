"""Passes and materials at the binding boundary: requested passes come back with the
right names and channels and sum as promised; bad expressions and closure dicts raise
ValueError naming the pass or material, never crash."""
import numpy as np
import pytest

from conftest import IDENTITY, QUAD_POSITIONS, QUAD_TRIANGLES, translation


def _scene(core, closures=None):
    s = core.SceneDesc()
    mesh = s.add_mesh("Quad", QUAD_POSITIONS * 5, QUAD_TRIANGLES)
    mat = s.add_material("Mat", closures=closures, pass_index=3)
    s.add_instance("Quad", mesh, IDENTITY, [mat], pass_index=9)
    s.add_light("Lamp", "POINT", translation(0, 0, 2), (50, 50, 50), radius=0.2)
    s.set_camera(projection="PERSP", matrix=translation(0, 0, 4), half_width=0.5, half_height=0.5,
                 clip_start=0.1, clip_end=100)
    s.set_world(background=(0.1, 0.1, 0.1))
    return s


def _render(core, scene, passes, samples=8, size=12):
    session = core.Session(scene, core.RenderSettings(samples=samples, passes=passes), core.FilmDesc(size, size))
    session.start()
    while not session.wait(0.5):
        pass
    return session


def test_default_path_passes_sum_to_combined(core):
    passes = [(name, "PATH", expr) for name, expr, _ in core.default_path_passes()]
    assert len(passes) == 7
    session = _render(core, _scene(core, [{"type": "PRINCIPLED", "color": (0.7, 0.5, 0.3), "roughness": 0.4}]),
                      passes)
    combined = session.read_pass("Combined")[..., :3]
    total = sum(session.read_pass(name) for name, _, _ in passes)
    assert np.allclose(total, combined, rtol=1e-5, atol=1e-7)
    assert session.read_pass("Glossy Direct").max() > 0  # the Principled specular lobe


def test_cycles_and_data_passes(core):
    names = [n for n, _ in core.cycles_pass_names()]
    for expected in ("DiffDir", "DiffInd", "DiffCol", "GlossDir", "Emit", "Env", "Depth", "Normal",
                     "IndexOB", "IndexMA", "UV", "Denoising Albedo", "Denoising Normal"):
        assert expected in names
    session = _render(core, _scene(core), [("Depth", "Depth", ""), ("IndexOB", "IndexOB", ""),
                                           ("IndexMA", "IndexMA", ""), ("DiffCol", "DiffCol", "")])
    assert session.pass_channels("Depth") == 1
    assert session.read_pass("Depth").shape == (12, 12, 1)
    assert np.allclose(session.read_pass("Depth"), 4.0, atol=1e-3)  # the quad fills the view, 4 m away
    assert np.all(session.read_pass("IndexOB") == 9)
    assert np.all(session.read_pass("IndexMA") == 3)
    assert np.allclose(session.read_pass("DiffCol"), 0.8)


def test_bad_passes_raise(core):
    ok, message, position = core.check_light_path_expression("C D (L")
    assert not ok and position == 6 and "')'" in message
    assert core.check_light_path_expression("C <RD> [LB]")[0]
    with pytest.raises(ValueError, match="Broken"):
        _render(core, _scene(core), [("Broken", "PATH", "C D (L")])
    with pytest.raises(ValueError, match="unknown kind"):
        core.RenderSettings(passes=[("X", "NOPE", "")])
    for bad in (42, "DiffDir", ("A", "PATH")):
        with pytest.raises(ValueError, match="must be a .name, kind, expression. tuple"):
            core.RenderSettings(passes=[bad])
    with pytest.raises(ValueError, match="used twice"):
        _render(core, _scene(core), [("A", "PATH", "C L"), ("A", "PATH", "C B")])


def test_bad_closures_raise(core):
    s = core.SceneDesc()
    with pytest.raises(ValueError, match="Mat.*metalic"):
        s.add_material("Mat", closures=[{"type": "PRINCIPLED", "metalic": 1.0}])
    with pytest.raises(ValueError, match="Mat.*type"):
        s.add_material("Mat", closures=[{"type": "VELVET"}])
    with pytest.raises(ValueError, match="needs a 'type'"):
        s.add_material("Mat", closures=[{"roughness": 0.5}])
    with pytest.raises(ValueError, match="roughness"):
        s.add_material("Mat", closures=[{"type": "GLOSSY", "roughness": float("nan")}])
    with pytest.raises(TypeError):
        s.add_material("Mat", closures=["GLOSSY"])


def test_glass_and_mirror_render_finite(core):
    for closures in ([{"type": "GLASS", "roughness": 0.0, "ior": 1.5}],
                     [{"type": "GLOSSY", "roughness": 0.0, "distribution": "SHARP"}],
                     [{"type": "GLASS", "roughness": 0.3, "ior": 1.45, "distribution": "BECKMANN"}],
                     [{"type": "PRINCIPLED", "transmission": 1.0, "roughness": 0.1},
                      {"type": "DIFFUSE", "weight": (0.5, 0.5, 0.5), "roughness": 0.5}]):
        c = _render(core, _scene(core, closures), None).read_pass("Combined")
        assert np.all(np.isfinite(c)), closures
