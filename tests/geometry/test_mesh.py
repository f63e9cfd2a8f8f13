"""TriMesh / StripFanMesh containers and GL strip/fan expansion rules."""

import numpy as np
import pytest

from geometry.errors import GeometryError
from geometry.mesh import StripFanMesh, TriMesh, fan_to_triangles, strip_to_triangles

# a right-angled tetrahedron with its faces CCW seen from outside
TET_P = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], dtype=float)
TET_F = np.array([(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])


def test_trimesh_converts_dtypes_and_counts():
    m = TriMesh(TET_P.astype(np.float32).tolist(), TET_F.astype(np.int32))
    assert m.positions.dtype == np.float64 and m.positions.shape == (4, 3)
    assert m.faces.dtype == np.int64 and m.faces.shape == (4, 3)
    assert (m.n_vertices, m.n_faces) == (4, 4)


def test_edges_unique_sorted_pairs():
    e = TriMesh(TET_P, TET_F).edges()
    assert e.dtype == np.int64
    assert e.tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]


def test_euler_and_volume_of_tetrahedron():
    m = TriMesh(TET_P, TET_F)
    assert m.euler_characteristic() == 2
    assert m.signed_volume() == pytest.approx(1 / 6)
    # reversing every face turns the normals inward and negates the volume
    assert TriMesh(TET_P, TET_F[:, ::-1]).signed_volume() == pytest.approx(-1 / 6)
    # the divergence-theorem volume does not depend on where the origin is
    assert TriMesh(TET_P + (5.0, -3.0, 2.0), TET_F).signed_volume() == pytest.approx(1 / 6)


def test_bounds():
    lo, hi = TriMesh(TET_P * 2 - 1, TET_F).bounds()
    assert lo.tolist() == [-1, -1, -1] and hi.tolist() == [1, 1, 1]
    with pytest.raises(GeometryError):
        TriMesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=int)).bounds()


def test_empty_faces_allowed():
    m = TriMesh(TET_P, [])
    assert m.faces.shape == (0, 3) and m.edges().shape == (0, 2)
    assert m.euler_characteristic() == 4


def test_out_of_range_face_index_names_the_face():
    with pytest.raises(GeometryError, match=r"faces\[1\].*vertex 4.*0\.\.3"):
        TriMesh(TET_P, [(0, 1, 2), (0, 1, 4)])
    with pytest.raises(GeometryError, match=r"faces\[2\].*-1"):
        TriMesh(TET_P, [(0, 1, 2), (0, 1, 3), (-1, 1, 2)])


@pytest.mark.parametrize(
    "positions, faces, pattern",
    [
        (np.zeros((4, 2)), TET_F, r"positions.*\(V, 3\)"),
        (TET_P, TET_F[:, :2], r"faces.*\(F, 3\)"),
        (TET_P, TET_F.astype(float), r"faces.*integer"),
        (
            np.where(np.arange(12).reshape(4, 3) == 7, np.nan, TET_P),
            TET_F,
            r"positions\[2\].*not finite",
        ),
    ],
)
def test_bad_arrays_rejected(positions, faces, pattern):
    with pytest.raises(GeometryError, match=pattern):
        TriMesh(positions, faces)


def test_geometry_error_is_under_the_one_root_and_not_value_error():
    # boundaries catch TesseraError only; a stray `except ValueError` must not swallow user errors
    from geometry.errors import TesseraError
    from viewer.errors import SettingsError

    assert issubclass(GeometryError, TesseraError) and issubclass(SettingsError, TesseraError)
    assert not issubclass(GeometryError, ValueError)


# --- strips and fans: expected lists written out by hand from the GL rules ---


def test_strip_alternates_winding():
    # (0,1,2) even, (2,1,3) odd, (2,3,4) even, (4,3,5) odd
    got = strip_to_triangles(np.array([0, 1, 2, 3, 4, 5]))
    assert got.dtype == np.int64
    assert got.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]]


def test_strip_of_a_quad_keeps_ccw():
    # quad 0=(0,0) 1=(1,0) 2=(1,1) 3=(0,1): strip 1,2,0,3 covers it CCW
    p = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], dtype=float)
    t = strip_to_triangles([1, 2, 0, 3])
    assert t.tolist() == [[1, 2, 0], [0, 2, 3]]
    n = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    assert (n[:, 2] > 0).all()


def test_strip_drops_degenerate_triangles():
    # s = [0,1,2,2,3,3,4,5,6]; raw triangles by the GL rule:
    # 0:(0,1,2)  1:(2,1,2)x  2:(2,2,3)x  3:(3,2,3)x  4:(3,3,4)x  5:(4,3,5)  6:(4,5,6)
    got = strip_to_triangles([0, 1, 2, 2, 3, 3, 4, 5, 6])
    assert got.tolist() == [[0, 1, 2], [4, 3, 5], [4, 5, 6]]


def test_strip_stitch_keeps_winding_of_second_row():
    # two rows of a 2x2-quad grid joined into one strip by repeating 5 and 3
    # (vertex (i, j) at 3j + i); the stitch triangles have a repeated index
    p = np.array([(i, j, 0) for j in range(3) for i in range(3)], dtype=float)
    t = strip_to_triangles([3, 0, 4, 1, 5, 2, 2, 5, 5, 8, 4, 7, 3, 6])
    assert len(t) == 8
    n = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    assert (n[:, 2] > 0).all()


def test_strip_too_short():
    assert strip_to_triangles([3, 4]).shape == (0, 3)
    assert strip_to_triangles([3, 4, 5]).tolist() == [[3, 4, 5]]


def test_fan_expansion():
    assert fan_to_triangles([7, 1, 2, 3, 4]).tolist() == [[7, 1, 2], [7, 2, 3], [7, 3, 4]]
    assert fan_to_triangles([7, 1, 2]).tolist() == [[7, 1, 2]]
    assert fan_to_triangles([7, 1]).shape == (0, 3)
    # a repeated ring index gives a zero-area triangle, dropped like in strips
    assert fan_to_triangles([0, 1, 1, 2]).tolist() == [[0, 1, 2]]


def test_stripfan_counts_and_expansion():
    # a square pyramid's base as one strip, its sides as one fan around the apex 4
    p = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1)])
    sf = StripFanMesh(p, strips=[[1, 0, 2, 3]], fans=[[4, 0, 1, 2, 3, 0]])
    assert (sf.strip_index_count, sf.fan_index_count, sf.list_index_count) == (4, 6, 18)
    tm = sf.to_trimesh()
    assert tm.faces.tolist() == [[1, 0, 2], [2, 0, 3], [4, 0, 1], [4, 1, 2], [4, 2, 3], [4, 3, 0]]
    assert tm.euler_characteristic() == 2
    assert tm.signed_volume() == pytest.approx(1 / 3)


def test_stripfan_validation():
    p = np.zeros((3, 3))
    with pytest.raises(GeometryError, match=r"strips\[1\]\[2\] = 3.*0\.\.2"):
        StripFanMesh(p, strips=[[0, 1, 2], [0, 1, 3]], fans=[])
    with pytest.raises(GeometryError, match=r"fans\[0\].*length >= 3"):
        StripFanMesh(p, strips=[], fans=[[0, 1]])
    with pytest.raises(GeometryError, match="normals"):
        StripFanMesh(p, strips=[[0, 1, 2]], fans=[], normals=np.zeros((2, 3)))
