"""From a pick to the mesh's elements: the GPU pick pass (viewer/picking.py) reports which drawn
triangle covers a pixel and the surface point there; this turns them into the face, vertex or
edge of the scene's Source mesh, with what the panel shows about it. GL-free.

Drawn triangles are numbered as gl_PrimitiveID counts them: call after call, each strip or fan
triangle counted, degenerate ones included. A drawn triangle is found in the mesh by its three
mesh vertices (the drawn vertices mapped through Source.vertex_of), so strips, fans, split facet
vertices and a polygon mesh's triangulation all lead back to the same faces. The tables are made
on the first pick of a mesh (a sort of its triangles); each pick after that is O(degree).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.inspect import EdgeInfo, FaceInfo, MeshInspector, VertexInfo
from viewer.scenes.base import Draw, Lines, Source

KINDS = ("face", "vertex", "edge")
HIGHLIGHT = (1.0, 0.85, 0.10)  # the selection: a yellow the scenes' colours do not use
HOVER = (0.35, 0.85, 1.0)


def drawn_triangles(draws: list[Draw]) -> np.ndarray:
    """(T, 3) drawn vertex numbers of every triangle in drawing order, as gl_PrimitiveID counts
    them (OpenGL 4.6 §10.1: strip triangle k is vertices k, k+1, k+2; fan triangle k is 0, k+1,
    k+2; the winding does not matter here)."""
    parts = []
    for d in draws:
        i = d.indices
        if d.mode == "triangles":
            parts.append(i[: len(i) // 3 * 3].reshape(-1, 3))
        elif len(i) >= 3:
            k = np.arange(len(i) - 2)
            first = i[k] if d.mode == "triangle_strip" else np.full(len(k), i[0])
            parts.append(np.column_stack([first, i[k + 1], i[k + 2]]))
    return np.concatenate(parts) if parts else np.zeros((0, 3), np.int64)


def _keys(tris: np.ndarray, n: int) -> np.ndarray:
    s = np.sort(tris, axis=1).astype(np.int64)
    return (s[:, 0] * n + s[:, 1]) * n + s[:, 2]


@dataclass(frozen=True)
class Pick:
    """What is under a pixel: an element of the mesh (kind, index), the surface point, the face
    it lies on, and the lines the panel shows."""

    kind: str
    index: int
    point: tuple[float, float, float]
    face: int
    info: FaceInfo | VertexInfo | EdgeInfo
    origin: str | None = None  # where the element comes from (a subdivision's base face or vertex)
    fields: tuple = ()  # more (key, value) pairs for the JSON (the scene graph's node path)

    def lines(self) -> list[str]:
        return self.info.lines() + ([self.origin] if self.origin else [])

    def field(self, key: str, default=None):
        return dict(self.fields).get(key, default)

    def as_json(self, scene: str) -> dict:
        out = {"scene": scene, "kind": self.kind, "index": self.index, "face": self.face,
               "position": [round(float(x), 6) for x in self.point]}
        if self.origin:
            out["origin"] = self.origin
        out.update(self.fields)
        return out


@dataclass(frozen=True)
class PatchPick:
    """A point of a GPU-tessellated Bézier patch: the patch, its (u, v), and the point S(u, v)
    evaluated on the CPU (geometry.bezier.patch_point) from the patch's control points."""

    index: int
    uv: tuple[float, float]
    point: tuple[float, float, float]
    outline: np.ndarray  # (K, 3) the patch's four boundary curves, a closed loop
    kind: str = "patch"

    def lines(self) -> list[str]:
        return [f"patch {self.index}", f"(u, v) = ({self.uv[0]:.4f}, {self.uv[1]:.4f})",
                "point (" + ", ".join(f"{x:.4g}" for x in self.point) + ")"]

    def as_json(self, scene: str) -> dict:
        return {"scene": scene, "kind": "patch", "index": self.index, "uv": [round(float(t), 6) for t in self.uv],
                "position": [round(float(x), 6) for x in self.point]}


def patch_pick(control: np.ndarray, index: int, uv) -> PatchPick | None:
    from geometry.bezier import patch_point

    if not 0 <= index < len(control):
        return None
    u, v = (float(np.clip(t, 0.0, 1.0)) for t in uv)
    point = patch_point(control[index], np.array([u]), np.array([v])).reshape(3)
    s = np.linspace(0.0, 1.0, 17)
    zeros, ones = np.zeros_like(s), np.ones_like(s)
    loop = np.concatenate([patch_point(control[index], a, b).reshape(-1, 3) for a, b in
                           ((s, zeros), (ones, s), (s[::-1], ones), (zeros, s[::-1]))])
    return PatchPick(int(index), (u, v), tuple(float(x) for x in point), loop)


def highlight_patch(pick: PatchPick, color=HIGHLIGHT) -> list[Lines]:
    return [Lines(pick.outline, "line_loop", color, 3.0)]


class Elements:
    """The picking tables of one scene geometry's Source."""

    def __init__(self, source: Source, draws: list[Draw]):
        self.inspector = MeshInspector(source.get_mesh())
        self.origin, self.fields = source.origin, source.fields
        mesh = self.inspector.mesh
        n = max(mesh.n_vertices, 1)
        drawn = drawn_triangles(draws)
        if source.vertex_of is not None:
            vertex_of = np.asarray(source.vertex_of, dtype=np.int64)
            inside = (drawn < len(vertex_of)).all(axis=1)
            mapped = np.where(inside[:, None], vertex_of[np.minimum(drawn, len(vertex_of) - 1)], -1)
        else:
            mapped = drawn
        ours = (mapped >= 0).all(axis=1) & (mapped < mesh.n_vertices).all(axis=1)  # not the water
        tris = self.inspector.triangles
        order = np.argsort(_keys(tris, n), kind="stable")
        sorted_keys = _keys(tris, n)[order]
        keys = _keys(np.where(ours[:, None], mapped, 0), n)
        at = np.minimum(np.searchsorted(sorted_keys, keys), max(len(sorted_keys) - 1, 0))
        found = ours & (sorted_keys[at] == keys) if len(sorted_keys) else np.zeros(len(keys), bool)
        self.triangle = np.where(found, order[at], -1)
        """(T,) the inspector's triangle of each drawn triangle; -1 where it is not the mesh's."""

    def pick(self, kind: str, drawn: int, point) -> Pick | None:
        """The element of `kind` at the surface point `point` of drawn triangle `drawn`, or None."""
        if kind not in KINDS:
            raise ValueError(f"pick kind {kind!r}; valid: {', '.join(KINDS)}")
        if not 0 <= drawn < len(self.triangle) or self.triangle[drawn] < 0:
            return None
        t = int(self.triangle[drawn])
        ins = self.inspector
        corners = ins.mesh.positions[ins.triangles[t]]
        bary = barycentric(np.asarray(point, dtype=np.float64), corners)
        face = ins.pick_face(t)
        if kind == "face":
            index, info = face, ins.face(face)
        elif kind == "vertex":
            index = ins.nearest_vertex(t, bary)
            info = ins.vertex(index)
        else:
            index = ins.nearest_edge(t, bary)
            info = ins.edge(index)
        return Pick(kind, int(index), tuple(float(x) for x in point), face, info,
                    self.origin(kind, int(index)) if self.origin is not None else None,
                    tuple(self.fields(kind, int(index)).items()) if self.fields is not None else ())

    def highlight(self, pick: Pick, color=HIGHLIGHT) -> list[Lines]:
        """Overlays that mark a picked element: a face's outline, a vertex's dot, an edge."""
        p = self.inspector.mesh.positions
        if pick.kind == "face":
            loop = p[list(pick.info.vertices)]
            return [Lines(loop, "line_loop", color, 3.0)]
        if pick.kind == "vertex":
            return [Lines(p[[pick.index]], "points", color, 11.0)]
        return [Lines(p[list(pick.info.vertices)], "lines", color, 4.0)]


def barycentric(point: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Barycentric coordinates of `point` projected onto the plane of the triangle `corners`;
    (1/3, 1/3, 1/3) for a degenerate triangle."""
    a, b, c = corners
    v0, v1, v2 = b - a, c - a, point - a
    d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
    d20, d21 = v2 @ v0, v2 @ v1
    den = d00 * d11 - d01 * d01
    if abs(den) <= 1e-300:
        return np.full(3, 1 / 3)
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    return np.array([1 - v - w, v, w])
