"""The mixin every Strata panel shares: shown only while Strata is the engine."""

ENGINE = 'STRATA'


class StrataPanel:
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    COMPAT_ENGINES = {ENGINE}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES
