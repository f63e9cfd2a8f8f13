"""OBJ text from a TriMesh, PolyMesh or ObjMesh (Wavefront OBJ, Appendix B1 of the Advanced
Visualizer manual), written so that reading it back gives the same arrays bit for bit."""

from __future__ import annotations

import io

import numpy as np

from ..errors import GeometryError
from ..mesh import as_positions
from ..polymesh import as_polymesh
from .mesh import ObjMesh


def _rows(prefix: str, values: np.ndarray, fmt) -> str:
    """One `prefix x y ...` line per row of `values`, numbers formatted by `fmt`."""
    if len(values) == 0:
        return ""
    k = values.shape[1]
    line = prefix + " {}" * k + "\n"
    return (line * len(values)).format(*map(fmt, values.ravel().tolist()))


def _faces_text(prefix: str, sizes: np.ndarray, corners: list) -> str:
    """`prefix` lines (f or l) of `sizes[i]` corner strings each, taken in order from `corners`."""
    if len(sizes) == 0:
        return ""
    sep = np.full(len(corners), " ", dtype=object)
    ends = np.cumsum(sizes) - 1
    sep[ends] = "\n" + prefix + " "
    sep[-1] = "\n"
    return prefix + " " + "".join([x for pair in zip(corners, sep.tolist()) for x in pair])


def format_obj(mesh, *, normals=None, precision: int | None = None) -> bytes:
    """OBJ text for a TriMesh, PolyMesh or ObjMesh.

    Numbers are written as Python's shortest round-trip repr, so reading the file back
    gives the same float64 values bit for bit; `precision` = k writes k significant
    digits instead. `normals` (V, 3) adds one `vn` per vertex and `v//vn` corners. An
    ObjMesh keeps its texture coordinates, normals, per-corner indices, polylines and its
    o / g / usemtl / s / mtllib statements (ignored free-form statements are not written).
    """
    fmt = repr if precision is None else (lambda x, p=int(precision): f"{x:.{p}g}")
    obj = mesh if isinstance(mesh, ObjMesh) else None
    poly = as_polymesh(mesh) if obj is None else None
    out = [f"# written by tessera: {mesh.n_vertices} vertices, {mesh.n_faces} faces\n"]
    if obj is not None and obj.mtllibs:
        out.append("mtllib " + " ".join(obj.mtllibs) + "\n")
    positions = obj.positions if obj is not None else poly.positions
    if obj is not None and obj.vertex_colors is not None:
        out.append(_rows("v", np.hstack([positions, obj.vertex_colors]), fmt))
    elif obj is not None and obj.vertex_weights is not None:
        out.append(_rows("v", np.hstack([positions, obj.vertex_weights[:, None]]), fmt))
    else:
        out.append(_rows("v", positions, fmt))
    if obj is not None:
        sizes, cv = obj.face_sizes, obj.face_vertices
        tex, ct, nrm, cn = obj.texcoords, obj.face_texcoords, obj.normals, obj.face_normals
        if len(tex):
            out.append(_rows("vt", tex if (tex[:, 2] != 0).any() else tex[:, :2], fmt))
    else:
        sizes, cv = poly.face_sizes, poly.face_indices
        tex, ct = np.zeros((0, 3)), np.full(len(cv), -1)
        nrm, cn = np.zeros((0, 3)), np.full(len(cv), -1)
        if normals is not None:
            nrm = as_positions(normals, "normals")
            if len(nrm) != len(positions):
                raise GeometryError(f"normals must have one row per vertex: got {len(nrm)}, expected {len(positions)}")
            cn = cv
    if len(nrm):
        out.append(_rows("vn", nrm, fmt))
    v1, t1, n1 = (cv + 1).tolist(), (ct + 1).tolist(), (cn + 1).tolist()
    has_t, has_n = ct >= 0, cn >= 0
    if not has_t.any() and not has_n.any():
        corners = list(map(str, v1))
    elif has_t.all() and has_n.all():
        corners = list(map("{}/{}/{}".format, v1, t1, n1))
    elif has_n.all() and not has_t.any():
        corners = list(map("{}//{}".format, v1, n1))
    elif has_t.all() and not has_n.any():
        corners = list(map("{}/{}".format, v1, t1))
    else:
        corners = [
            f"{v}/{t if ht else ''}/{n}" if hn else (f"{v}/{t}" if ht else f"{v}")
            for v, t, n, ht, hn in zip(v1, t1, n1, has_t.tolist(), has_n.tolist())
        ]
    if obj is not None and (obj.face_smoothing is not None and obj.face_smoothing.any()
                            or obj.groups or obj.objects or obj.materials):
        out.append(_grouped_faces(obj, corners))
    else:
        out.append(_faces_text("f", sizes, corners))
    if obj is not None and len(obj.line_sizes):
        out.append(_faces_text("l", obj.line_sizes, list(map(str, (obj.line_vertices + 1).tolist()))))
    return "".join(out).encode("utf-8")


def _grouped_faces(obj: ObjMesh, corners: list) -> str:
    """Faces with o / g / usemtl / s statements wherever the per-face value changes."""
    keys = []
    for name, table, per in (("o", obj.objects, obj.face_objects), ("g", obj.groups, obj.face_groups),
                             ("usemtl", obj.materials, obj.face_materials)):
        if table and per is not None:
            keys.append((name, table, per))
    smooth = obj.face_smoothing if obj.face_smoothing is not None else np.zeros(obj.n_faces, dtype=np.int64)
    change = np.zeros(obj.n_faces, dtype=bool)
    if obj.n_faces:
        change[0] = True
    for _, _, per in keys:
        change[1:] |= per[1:] != per[:-1]
    change[1:] |= smooth[1:] != smooth[:-1]
    cuts = np.append(np.flatnonzero(change), obj.n_faces)
    offsets = np.concatenate([[0], np.cumsum(obj.face_sizes)])
    parts = []
    for s, e in zip(cuts[:-1].tolist(), cuts[1:].tolist()):
        for name, table, per in keys:
            if per[s] >= 0 and (s == 0 or per[s] != per[s - 1]):
                parts.append(f"{name} {table[per[s]]}\n")
        if s == 0 or smooth[s] != smooth[s - 1]:
            parts.append(f"s {smooth[s] if smooth[s] else 'off'}\n")
        parts.append(_faces_text("f", obj.face_sizes[s:e], corners[offsets[s] : offsets[e]]))
    return "".join(parts)


def write_obj(target, mesh, *, normals=None, precision: int | None = None) -> None:
    """Write `format_obj(mesh, ...)` to a path or a binary file object."""
    data = format_obj(mesh, normals=normals, precision=precision)
    if hasattr(target, "write"):
        if isinstance(target, io.TextIOBase):
            target.write(data.decode("utf-8"))
        else:
            target.write(data)
        return
    with open(target, "wb") as fh:
        fh.write(data)
