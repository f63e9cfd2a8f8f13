"""Errors a user can cause. The CLI prints them on one line and exits 2; the window shows them.

`TesseraError`, the root, is defined in geometry.errors (geometry/ cannot import the viewer)."""

from geometry.errors import GeometryError, TesseraError

__all__ = ["TesseraError", "GeometryError", "SettingsError", "ContextError"]


class SettingsError(TesseraError):
    """A bad key, value, or settings file."""


class ContextError(TesseraError):
    """No OpenGL context could be created with the requested backend."""
