"""Errors a user can cause. The CLI prints them on one line and exits 2; the window shows them."""


class TesseraError(Exception):
    """Base of every user-facing error: the message alone must tell what is wrong and what is valid."""


class SettingsError(TesseraError):
    """A bad key, value, or settings file."""


class ContextError(TesseraError):
    """No OpenGL context could be created with the requested backend."""
