"""tessera's viewer: everything OpenGL (context, GPU buffers, renderer, scenes, CLI).

tessera installs two top-level packages, `geometry` and `viewer`, the folders a reader sees in
the repository (the design card fixes them). Other distributions use the same names (PyPI has
a `geometry`), so before anything imports it, make sure the `geometry` found is tessera's own,
the sibling of this package, and say so in one line if it is not.
"""

from importlib.util import find_spec as _find_spec
from pathlib import Path as _Path


def _check_geometry() -> None:
    spec = _find_spec("geometry")
    origin = _Path(spec.origin).resolve() if spec is not None and spec.origin else None
    ours = _Path(__file__).resolve().parent.parent
    if origin is None or origin.parent.parent != ours or not (origin.parent / "connectivity").is_dir():
        raise ImportError(
            f"tessera's `viewer` needs tessera's own `geometry` package next to it in {ours}, but "
            f"`import geometry` finds {origin or 'nothing'}: another distribution of that name is "
            "installed or shadows it; install tessera in its own virtual environment"
        )


_check_geometry()
