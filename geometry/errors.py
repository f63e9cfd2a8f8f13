"""The one root of every error a user can cause, and the geometry errors under it.

The root lives here, at the bottom of the dependency graph, so that geometry/ (which never
imports the viewer) and viewer/ share it: boundaries (the CLI, the window, the build worker)
catch `TesseraError` and nothing broader. It deliberately does not subclass ValueError: a
`except ValueError` written for numpy or int() must not swallow a user error, nor the reverse.
"""


class TesseraError(Exception):
    """Base of every user-facing error: the message alone must tell what is wrong and what is valid."""


class GeometryError(TesseraError):
    """A user-caused geometry problem; message names the parameter/element and what is valid."""
