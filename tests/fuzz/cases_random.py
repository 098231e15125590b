"""Random scenes from the fixed seed: meshes with coordinates over the whole float range
(some NaN or Inf), out-of-range indices, random object transforms, lamps, closures and
settings, each drawn mostly inside what the bindings accept so that they reach the
engine. What the bindings refuse is left out of the scene; the rest must render finite.

The extremes that issue-tracked root causes already cover (zero-scaled objects,
cameras beyond 1e18) stay out, so a random failure points at something new."""
import numpy as np

from fuzz_support import case, render, rng_for

RANDOM_SCENES = 80
REFUSALS = (ValueError, TypeError, IndexError, OverflowError)


def log_uniform(rng, low_exponent, high_exponent, size=None):
    return 10.0 ** rng.uniform(low_exponent, high_exponent, size)


def random_positions(rng, count):
    """Vertices at a random scale between 1e-40 and 1e38, a few poisoned."""
    scale = log_uniform(rng, -40, 38)
    with np.errstate(over="ignore", under="ignore"):
        positions = (rng.normal(size=(count, 3)) * scale).astype(np.float32)
    poison = rng.random(count) < 0.05
    positions[poison, rng.integers(0, 3)] = rng.choice([np.nan, np.inf, -np.inf, 1e-45])
    return positions


def random_triangles(rng, vertex_count, count):
    """Indices mostly in range, now and then one past the end or negative."""
    triangles = rng.integers(0, vertex_count, size=(count, 3))
    if rng.random() < 0.2:
        triangles[rng.integers(0, count), rng.integers(0, 3)] = rng.choice([vertex_count, -1])
    return triangles.astype(np.int32)


def random_matrix(rng):
    """A random rotation, per-axis scale in [1e-3, 1e3] and translation: never singular."""
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    matrix = np.eye(4)
    matrix[:3, :3] = rotation * log_uniform(rng, -3, 3, 3)
    matrix[:3, 3] = rng.uniform(-10, 10, 3)
    return tuple(map(tuple, matrix))


def random_colour(rng, high_exponent=3):
    return tuple(log_uniform(rng, -6, high_exponent, 3) * (rng.random(3) < 0.9))


def random_closure(rng):
    closure_type = str(rng.choice(["DIFFUSE", "GLOSSY", "GLASS", "REFRACTION", "TRANSLUCENT", "PRINCIPLED",
                                   "ANISOTROPIC"]))
    return {"type": closure_type, "color": random_colour(rng, 0), "weight": random_colour(rng, 1),
            "roughness": float(rng.choice([0.0, 1e-7, rng.random(), 1.0])),
            "ior": float(rng.choice([1.0, 1.0 + 1e-7, 1.45, log_uniform(rng, -3, 3)])),
            "distribution": str(rng.choice(["SHARP", "BECKMANN", "GGX", "MULTI_GGX"])),
            "anisotropic": float(rng.uniform(-1, 1)), "metallic": float(rng.random()),
            "transmission": float(rng.random()), "clearcoat": float(log_uniform(rng, -3, 2)),
            "sheen": float(log_uniform(rng, -3, 2)), "specular": float(log_uniform(rng, -3, 2))}


def try_add(add, *args, **kwargs):
    """Calls an add_* method; the bindings refusing it just leaves it out."""
    try:
        return add(*args, **kwargs)
    except REFUSALS:
        return None


def add_random_objects(rng, scene):
    materials = [m for m in (try_add(scene.add_material, f"M{i}", closures=[random_closure(rng)],
                                     emission=random_colour(rng, 1) if rng.random() < 0.2 else (0, 0, 0))
                             for i in range(int(rng.integers(1, 4)))) if m is not None]
    for index in range(int(rng.integers(1, 4))):
        vertex_count = int(rng.integers(3, 40))
        mesh = try_add(scene.add_mesh, f"mesh{index}", random_positions(rng, vertex_count),
                       random_triangles(rng, vertex_count, int(rng.integers(1, 60))))
        if mesh is None:
            continue
        for copy in range(int(rng.integers(1, 3))):
            try_add(scene.add_instance, f"obj{index}.{copy}", mesh, random_matrix(rng), materials[:1])


def add_random_lights(rng, scene):
    for index in range(int(rng.integers(0, 4))):
        light_type = str(rng.choice(["POINT", "SPOT", "SUN", "AREA"]))
        try_add(scene.add_light, f"L{index}", light_type, random_matrix(rng), random_colour(rng, 6),
                radius=float(log_uniform(rng, -6, 2)), spot_size=float(rng.uniform(1e-3, np.pi)),
                spot_blend=float(rng.random()), angle=float(rng.uniform(0, np.pi)),
                shape=str(rng.choice(["SQUARE", "RECTANGLE", "DISK", "ELLIPSE"])),
                size_x=float(log_uniform(rng, -6, 3)), size_y=float(log_uniform(rng, -6, 3)))


def set_random_camera(rng, scene):
    projection = str(rng.choice(["PERSP", "ORTHO"]))
    dof = rng.random() < 0.3
    try_add(scene.set_camera, projection=projection, matrix=random_matrix(rng),
            half_width=float(log_uniform(rng, -3, 3)), half_height=float(log_uniform(rng, -3, 3)),
            shift_x=float(rng.normal()), shift_y=float(rng.normal()), clip_start=float(log_uniform(rng, -6, 0)),
            clip_end=float(log_uniform(rng, 1, 8)), aperture_radius=float(log_uniform(rng, -4, 0)) if dof else 0.0,
            focus_distance=float(log_uniform(rng, -2, 3)), aperture_blades=int(rng.integers(0, 9)),
            aperture_rotation=float(rng.uniform(-10, 10)), aperture_ratio=float(log_uniform(rng, -1, 1)))


def random_settings(rng, core):
    return core.RenderSettings(samples=int(rng.integers(1, 5)), seed=int(rng.integers(0, 2**32)), threads=1,
                               max_bounces=int(rng.integers(0, 20)), filter_width=float(rng.uniform(0.01, 4)),
                               sampler=str(rng.choice(["SOBOL", "INDEPENDENT"])),
                               shading_normals=str(rng.choice(["INTERPOLATED", "VALID_REFLECTION", "CONSISTENT"])),
                               light_sampling=str(rng.choice(["TREE", "POWER"])),
                               watertight_intersection=bool(rng.random() < 0.5),
                               flatten_meshes=bool(rng.random() < 0.5), film_transparent=bool(rng.random() < 0.2),
                               passes=[("DiffDir", "DiffDir", ""), ("Depth", "Depth", ""),
                                       ("Glossy Indirect", "PATH", "C [GS] .+ [LB]")])


def render_random_scene(core, name):
    rng = rng_for(name)
    scene = core.SceneDesc()
    add_random_objects(rng, scene)
    add_random_lights(rng, scene)
    set_random_camera(rng, scene)
    scene.set_world(background=random_colour(rng, 1))
    film = core.FilmDesc(int(rng.integers(1, 12)), int(rng.integers(1, 12)))
    render(core, scene, random_settings(rng, core), film)


def cases():
    for index in range(RANDOM_SCENES):
        name = f"random/scene_{index:03d}"
        yield case(name, render_random_scene, name=name)
