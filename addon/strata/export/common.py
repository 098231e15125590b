"""Small pieces every exporter shares: the error that fails a render, the list of
warnings shown to the user, and matrix conversion."""


class ExportError(Exception):
    """A scene Strata cannot render; the message names the object and the problem."""


class Warnings:
    """Collects warnings for `RenderEngine.report({'WARNING'}, ...)`, each once, in
    the order they were first raised."""

    def __init__(self):
        self._seen = set()
        self.messages = []

    def __call__(self, message):
        if message not in self._seen:
            self._seen.add(message)
            self.messages.append(message)


def matrix_rows(matrix):
    """A mathutils.Matrix as a tuple of 4 row tuples (row-major), as the core takes it."""
    return tuple(tuple(row) for row in matrix)


def rgb(value):
    """The first three components of a colour socket value or property as floats."""
    return (float(value[0]), float(value[1]), float(value[2]))
