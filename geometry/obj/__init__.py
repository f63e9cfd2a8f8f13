"""Wavefront OBJ meshes: readers and a writer.

Read: `v x y z [w]` or `v x y z r g b` (per-vertex colours), `vt u [v [w]]`, `vn x y z`,
`f` with corners `v`, `v/vt`, `v//vn` or `v/vt/vn` and polygons of any size (kept as
polygons), negative (relative) indices, `l` polylines, and the statements `o`, `g`,
`usemtl`, `mtllib`, `s` (recorded per face; the .mtl file is never opened, so a missing one
is no error). Comments start with a `#` at the start of a token, `\\` at the end of a line
continues it, CRLF line ends and a UTF-8 byte order mark at the start are fine. Free-form
geometry statements (`vp`, `curv`, `surf`, ...) and `p` are counted and otherwise ignored. An
index must refer to an element defined on an earlier line. The format is Wavefront's,
Appendix B1 of the Advanced Visualizer manual.

Modules: `mesh` (ObjMesh, ObjError), `text` (continuations, comments), `values` (statement
values and their rules), `assemble` (the ObjMesh from a tier's arrays), `reference` (the
line-by-line reader that defines the format and reports errors), `fast` + `blocks` +
`vectorized` (the fast tiers), `reader` (the tier chain), `writer`.

Numbers always go through a correctly rounded parser (numpy's `np.fromstring` in the fast
tiers, `float` in the reference), so every tier gives the same arrays bit for bit.
"""

from .mesh import ObjError, ObjMesh
from .reader import parse_obj, read_obj
from .values import IGNORED_STATEMENTS
from .writer import format_obj, write_obj

__all__ = ["IGNORED_STATEMENTS", "ObjError", "ObjMesh", "format_obj", "parse_obj", "read_obj", "write_obj"]
