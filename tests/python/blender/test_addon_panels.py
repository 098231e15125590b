"""The add-on's panels draw with real data (a fake layout: there is no UILayout under
`-b`), each prop() naming a real RNA property."""
import bpy

from harness import AddonTestCase, add_camera, check, reset, section


class _FakeLayout:
    """Stands in for UILayout (none exists under -b): records prop() calls, checking
    that each names a real RNA property, and accepts everything else."""

    def __init__(self, errors):
        self._errors = errors
        self.props = []

    def prop(self, data, name, **kwargs):
        if data is None or name not in data.bl_rna.properties:
            self._errors.append(f"prop({type(data).__name__}, {name!r}) is not an RNA property")
        self.props.append(name)
        return self

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return lambda *args, **kwargs: self

    def __setattr__(self, name, value):
        object.__setattr__(self, name, value)


class _FakeContext:
    def __init__(self, **kwargs):
        self.__dict__.update(kwargs)


class PanelTest(AddonTestCase):
    """The add-on's panels' draw code."""

    def test_panels_draw(self):
        """Every registered STRATA_ panel that polls true draws for each light type without
        an exception or a prop() of a non-RNA name (at least 10 draws), and so does the
        light path pass list.
        """
        section("panels draw with real data (fake layout)")
        scene = reset()
        add_camera(scene)
        errors = []
        mat = bpy.data.materials.new("PanelMat")
        mat.use_nodes = True
        scene.world.use_nodes = True
        lights = [bpy.data.lights.new(k, k) for k in ('POINT', 'SPOT', 'SUN', 'AREA')]
        lights[3].shape = 'RECTANGLE'
        layer = bpy.context.view_layer
        layer.strata.light_path_passes.add().expression = "C D (L"
        ob = bpy.data.objects.new("PanelObject", bpy.data.meshes.new("PanelMesh"))
        drawn = 0
        for cls in bpy.types.Panel.__subclasses__():
            if not cls.__name__.startswith("STRATA_") or not getattr(cls, "is_registered", False):
                continue
            for light in lights:
                ctx = _FakeContext(scene=scene, engine='STRATA', light=light, material=mat,
                                   world=scene.world, view_layer=layer, camera=scene.camera.data, object=ob)
                fake = _FakeContext(layout=_FakeLayout(errors))
                if not cls.poll(ctx):
                    continue
                try:
                    if hasattr(cls, "draw_header"):
                        cls.draw_header(fake, ctx)
                    cls.draw(fake, ctx)
                    drawn += 1
                except Exception as exc:  # noqa: BLE001 - any failure is a finding
                    errors.append(f"{cls.__name__}.draw: {exc!r}")
        list_cls = bpy.types.STRATA_UL_light_path_passes
        list_cls.draw_item(None, None, _FakeLayout(errors), layer.strata, layer.strata.light_path_passes[0],
                           0, None, None, 0)
        check(drawn >= 10, f"only {drawn} panel draws ran")
        check(not errors, "panel draw problems:\n  " + "\n  ".join(sorted(set(errors))))
        print(f"  {drawn} panel draws")
