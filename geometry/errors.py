"""Exceptions for problems a user can cause (bad parameter, bad mesh)."""


class GeometryError(ValueError):
    """A user-caused geometry problem; message names the parameter/element and what is valid."""
