"""The collapse methods' own input checks and loop arrays (_prepare.py, _rings.py, _engine.py)
against the mesh core they replace: the same offending element named for broken input, the
same vertex -> faces lists, input normals those of face_normals, the int16 normals within their
stated error; in-place compaction of the face lists changes no result; the working memory
stays within 4x the input mesh."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from geometry.connectivity import corner_face, edge_table, same_direction, tri_next, vertex_faces
from geometry.connectivity.halfedge import count_fans, fan_labels
from geometry.errors import GeometryError
from geometry.mesh import TriMesh
from geometry.normals import face_normals
from geometry.primitives import grid, icosphere
from geometry.simplification import decimate, simplify
from geometry.simplification._engine import NORMAL_SCALE
from geometry.simplification._prepare import prepare
from geometry.simplification._rings import unit_normals

REPO = Path(__file__).resolve().parents[2]


def mesh_core_verdict(m: TriMesh):
    """What the mesh core says is wrong first (the checks prepare used to run), or None."""
    f, n = m.faces, m.n_vertices
    flat = f.reshape(-1)
    nxt = tri_next(len(f))
    table = edge_table(flat, np.full(len(f), 3), n, nxt)
    over = np.flatnonzero(table.face_count > 2)
    if over.size:
        e = table.edges[over[0]]
        return f"edge ({e[0]}, {e[1]}) has {table.face_count[over[0]]} faces ({over.size} such edges)"
    wrong = same_direction(table, flat)
    if wrong.size:
        e = table.edges[wrong[0]]
        return f"edge ({e[0]}, {e[1]}) run it the same way ({wrong.size} such edges)"
    fans = count_fans(flat, fan_labels(flat, nxt, table), n)
    pinched = np.flatnonzero(fans > 1)
    if pinched.size:
        return f"vertex {pinched[0]} joins {fans[pinched[0]]} separate fans of faces ({pinched.size} such vertices)"
    return None


def broken_meshes():
    """Flipped faces, holes (pinched vertices), repeated faces (edges of 3 and 4 faces), merged
    vertices, two spheres sharing a vertex (two closed fans there)."""
    rng = np.random.default_rng(7)
    base = icosphere(2)
    for t in range(100):
        f, p = base.faces.copy(), base.positions
        kind = t % 5
        if kind == 0:
            i = rng.choice(len(f), rng.integers(1, 4), replace=False)
            f[i] = f[i, ::-1]
        elif kind == 1:
            f = f[rng.random(len(f)) > 0.3]
        elif kind == 2:
            i = rng.choice(len(f), rng.integers(1, 4))
            f = np.concatenate([f, f[i][:, [0, 2, 1]] if t % 2 else f[i]])
        elif kind == 3:
            a, b = rng.choice(base.n_vertices, 2, replace=False)
            f = np.where(f == b, a, f)
            f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
        else:
            g = f + base.n_vertices
            v = rng.integers(base.n_vertices)
            g[g == v + base.n_vertices] = v
            f, p = np.concatenate([f, g]), np.concatenate([p, p + 3])
        yield TriMesh(p, f)


def test_the_compiled_checks_name_what_the_mesh_core_names():
    verdicts = 0
    for m in broken_meshes():
        want = mesh_core_verdict(m)
        if want is None:
            prepare(m, "qem")
            continue
        verdicts += 1
        with pytest.raises(GeometryError) as e:
            prepare(m, "qem")
        assert want in str(e.value)
    assert verdicts > 80  # nearly all of them are broken, in every way


def test_two_closed_fans_at_a_vertex_are_refused():
    # two spheres touching at a vertex: every edge has two faces, consistently oriented, yet
    # the vertex joins two cycles of faces (no boundary edge shows it)
    s = icosphere(1)
    g = s.faces + s.n_vertices
    g[g == s.n_vertices] = 0
    m = TriMesh(np.concatenate([s.positions, s.positions + [2.0, 0, 0]]), np.concatenate([s.faces, g]))
    for method in ("qem", "melax"):
        with pytest.raises(GeometryError, match="vertex 0 joins 2 separate fans"):
            simplify(m, method, 10)


@pytest.mark.parametrize("m", [icosphere(3), grid(7, 5)], ids=["closed", "open"])
def test_the_face_lists_are_the_mesh_core_s(m):
    p = prepare(m, "qem")
    rings = vertex_faces(m.faces.reshape(-1), corner_face(np.full(m.n_faces, 3)), m.n_vertices)
    np.testing.assert_array_equal(p.vcount, np.diff(rings.offsets))
    lists = np.concatenate([p.refs[s : s + c] for s, c in zip(p.vstart, p.vcount)])
    np.testing.assert_array_equal(lists, rings.indices)
    table = edge_table(m.faces.reshape(-1), np.full(m.n_faces, 3), m.n_vertices, tri_next(m.n_faces))
    assert p.n_edges == table.n_edges
    np.testing.assert_array_equal(p.boundary_edges, table.edges[table.face_count == 1])


def test_input_normals_are_face_normals_and_the_int16_ones_within_their_bound():
    m = icosphere(4)
    r = 1 + 0.1 * np.random.default_rng(0).standard_normal(m.n_vertices)
    m = TriMesh(m.positions * r[:, None], m.faces)
    want = face_normals(m.positions, m.faces)
    # the same products (summed in the order face_normals used when the goldens were made)
    np.testing.assert_allclose(unit_normals(m.positions, m.faces, np.arange(m.n_faces)), want, rtol=0, atol=1e-15)
    q = prepare(m, "qem").inputs[2] / NORMAL_SCALE
    assert np.abs(q - want).max() <= 0.5 / NORMAL_SCALE + 1e-15


@pytest.mark.parametrize("method", ["qem", "melax"])
def test_compacting_the_face_lists_in_place_changes_nothing(method, monkeypatch):
    import geometry.simplification as simplification

    m = icosphere(4)
    want = decimate(m, method, 300)

    def tight(mesh, name):  # no spare room at all: every few collapses compact the lists
        p = prepare(mesh, name)
        p.refs = p.refs[: p.vstart[-1] + p.vcount[-1]].copy()
        return p

    monkeypatch.setattr(simplification, "prepare", tight)
    got = decimate(m, method, 300)
    np.testing.assert_array_equal(got.mesh.faces, want.mesh.faces)
    np.testing.assert_array_equal(got.mesh.positions, want.mesh.positions)
    np.testing.assert_array_equal(got.record.cost, want.record.cost)


_PEAK = r"""
import sys
sys.path.insert(0, {repo!r}); sys.path.insert(0, {repo!r} + "/benchmarks")
from simplify import torus
from geometry.simplification import simplify
from geometry.primitives import icosphere
simplify(icosphere(2), "qem", 100)
m = torus()
def rss(field):
    for line in open("/proc/self/status"):
        if line.startswith(field):
            return int(line.split()[1]) * 1024
open("/proc/self/clear_refs", "w").write("5")
before = rss("VmRSS:")
simplify(m, "qem", m.n_faces // 10)
print((rss("VmHWM:") - before) / (m.positions.nbytes + m.faces.nbytes))
"""


@pytest.mark.skipif(not Path("/proc/self/clear_refs").exists(), reason="needs Linux's peak-RSS reset")
def test_qem_working_memory_is_at_most_4x_the_input():
    # benchmarks/simplify.py's measure (issue 13): peak resident memory of the call above the
    # process with the 100,000-face torus loaded, in a fresh process
    out = subprocess.run([sys.executable, "-c", _PEAK.format(repo=str(REPO))], capture_output=True, text=True,
                         check=True)
    assert float(out.stdout.split()[-1]) <= 4.0
