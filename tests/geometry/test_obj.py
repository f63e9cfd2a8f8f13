"""OBJ reader/writer: shipped assets against PROVENANCE, every syntax form, errors, round trips,
agreement of the fast tiers with the line-by-line reference, fuzzing, and the hand-over between
tiers (NotHandled only; a bug in a fast tier surfaces)."""

import re
import time
from pathlib import Path

import numpy as np
import pytest

from geometry.obj import blocks, reference, vectorized
from geometry.errors import GeometryError, TesseraError
from geometry.obj import ObjError, ObjMesh, format_obj, parse_obj, read_obj, write_obj
from geometry.obj.fast import NotHandled
from geometry.mesh import TriMesh
from geometry.polymesh import PolyMesh
from geometry.primitives import icosphere

ASSETS = Path(__file__).resolve().parents[2] / "assets"
TYPES = {"tri": 3, "quad": 4, "pent": 5}


def provenance_rows():
    """The OBJ rows of assets/PROVENANCE.md's table: file, v, vt, vn, faces, face types."""
    rows = []
    for line in (ASSETS / "PROVENANCE.md").read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 8 or not cells[0].endswith(".obj"):
            continue
        v, vt, vn = (int(x) for x in cells[1].split("/"))
        n_faces = int(cells[2].split()[0])
        types = {TYPES[t]: int(n) for n, t in re.findall(r"(\d+) (tri|quad|pent)\b", cells[2])}
        if not types:  # "5002 tri"
            types = {TYPES[cells[2].split()[1]]: n_faces}
        rows.append(pytest.param(cells[0], v, vt, vn, n_faces, types, id=cells[0]))
    return rows


ROWS = provenance_rows()


def test_provenance_lists_every_shipped_obj():
    listed = {r.values[0] for r in ROWS}
    shipped = {str(p.relative_to(ASSETS)) for p in ASSETS.rglob("*.obj")}
    assert listed == shipped and len(listed) == 7


@pytest.mark.parametrize("name, v, vt, vn, n_faces, types", ROWS)
def test_asset_counts_match_provenance(name, v, vt, vn, n_faces, types):
    m = read_obj(ASSETS / name)
    assert (m.n_vertices, len(m.texcoords), len(m.normals), m.n_faces) == (v, vt, vn, n_faces)
    sizes, counts = np.unique(m.face_sizes, return_counts=True)
    assert dict(zip(sizes.tolist(), counts.tolist())) == types
    assert np.isfinite(m.positions).all()
    assert m.path == str(ASSETS / name)
    # per-corner indices are kept and point at real elements
    assert m.face_vertices.min() >= 0 and m.face_vertices.max() < v
    if vt:
        assert (m.face_texcoords >= 0).all() and m.face_texcoords.max() < vt
    else:
        assert (m.face_texcoords == -1).all()
    if vn:
        assert (m.face_normals >= 0).all() and m.face_normals.max() < vn


def test_asset_statements_are_recorded():
    bob = read_obj(ASSETS / "bob" / "bob_tri.obj")  # its .mtl is not shipped: not an error
    assert bob.mtllibs == ["bob_tri.mtl"] and bob.materials == ["feathers"] and bob.groups == ["Default"]
    assert bob.objects == ["Mesh"] and (bob.face_objects == 0).all()
    blub = read_obj(ASSETS / "blub" / "blub_triangulated.obj")
    assert blub.mtllibs == ["blub_triangulated.mtl"] and blub.objects == ["blub_triangulated"]
    suzanne = read_obj(ASSETS / "suzanne.obj")
    assert suzanne.objects == ["Suzanne"]


@pytest.mark.parametrize("name", [r.values[0] for r in ROWS])
def test_every_reader_tier_agrees_on_assets(name):
    data = (ASSETS / name).read_bytes()
    ref = reference.parse_reference(data)
    assert_same(vectorized.parse_vectorized(data), ref)
    assert_same(blocks.parse_blocks(data), ref)  # the shipped files all take the fastest tier


def assert_same(a: ObjMesh, b: ObjMesh, skip=()):
    for name in ObjMesh.__dataclass_fields__:
        if name in skip:
            continue
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            assert x is not None and y is not None, name
            assert x.dtype == y.dtype and x.shape == y.shape, name
            # bit-for-bit, so -0.0 and 0.0 differ
            assert x.tobytes() == y.tobytes(), name
        else:
            assert x == y, name


FIXTURE = (
    b"# every form the reader takes\r\n"
    b"mtllib a.mtl b.mtl\r\n"
    b"o thing\r\n"
    b"v 0 0 0\r\n"
    b"v 1.0 0 0 0.5\r\n"  # with w
    b"  v\t1 1 0\r\n"  # leading blanks, a tab
    b"v 0 1 \\\r\n  0\r\n"  # continued on the next line
    b"v 0.5 0.5 1e0 # a trailing comment\r\n"
    b"\r\n"
    b"vt 0.25\r\n"
    b"vt 0.5 0.75\r\n"
    b"vt 1 1 1\r\n"
    b"vn 0 0 1\r\n"
    b"vn 0 0 -1\r\n"
    b"vp 0.5 0.5\r\n"  # free-form: ignored
    b"g top side\r\n"
    b"usemtl red\r\n"
    b"s 1\r\n"
    b"f 1 2 3\r\n"
    b"f 1/1 2/2 3/3 4/3\r\n"
    b"g\r\n"
    b"f 1//1 2//1 5//2\r\n"
    b"s off\r\n"
    b"f -5/-3/-2 -4/-2/-2 -3/-1/-1 -2/-1/-1 -1/-1/-1\r\n"
    b"l 1 2 3\r\n"
    b"l 4/1 5/2\r\n"
)


def test_fixture_with_every_syntax_form():
    m = parse_obj(FIXTURE, "fixture.obj")
    assert m.positions.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]]
    assert m.vertex_weights.tolist() == [1, 0.5, 1, 1, 1] and m.vertex_colors is None
    assert m.texcoords.tolist() == [[0.25, 0, 0], [0.5, 0.75, 0], [1, 1, 1]]
    assert m.normals.tolist() == [[0, 0, 1], [0, 0, -1]]
    assert m.face_sizes.tolist() == [3, 4, 3, 5]
    assert m.face_vertices.tolist() == [0, 1, 2, 0, 1, 2, 3, 0, 1, 4, 0, 1, 2, 3, 4]
    assert m.face_texcoords.tolist() == [-1, -1, -1, 0, 1, 2, 2, -1, -1, -1, 0, 1, 2, 2, 2]
    assert m.face_normals.tolist() == [-1, -1, -1, -1, -1, -1, -1, 0, 0, 1, 0, 0, 1, 1, 1]
    assert m.groups == ["top side", "default"] and m.face_groups.tolist() == [0, 0, 1, 1]
    assert m.materials == ["red"] and m.face_materials.tolist() == [0, 0, 0, 0]
    assert m.objects == ["thing"] and m.face_objects.tolist() == [0, 0, 0, 0]
    assert m.face_smoothing.tolist() == [1, 1, 1, 0]
    assert m.mtllibs == ["a.mtl", "b.mtl"] and m.ignored == {"vp": 1}
    assert m.line_sizes.tolist() == [3, 2] and m.line_vertices.tolist() == [0, 1, 2, 3, 4]
    poly = m.to_polymesh()
    assert isinstance(poly, PolyMesh) and poly.face(3).tolist() == [0, 1, 2, 3, 4]
    assert m.to_trimesh().n_faces == 1 + 2 + 1 + 3  # n - 2 triangles per polygon
    # per-corner file data follows the triangles through the corner indices
    corners = poly.triangulate_corners()
    assert np.array_equal(m.face_vertices[corners], m.to_trimesh().faces)
    assert m.face_normals[corners][-3:].tolist() == [[0, 0, 1], [0, 1, 1], [0, 1, 1]]
    # the same file with plain LF line ends reads the same
    assert_same(parse_obj(FIXTURE.replace(b"\r\n", b"\n"), "fixture.obj"), m)
    assert_same(reference.parse_reference(FIXTURE, "fixture.obj"), m)


def test_vertex_colors_and_a_file_without_final_newline():
    m = parse_obj(b"v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3")
    assert m.vertex_colors.tolist() == np.eye(3).tolist() and m.vertex_weights is None
    assert m.face_vertices.tolist() == [0, 1, 2]


def test_empty_and_comment_only_files_give_empty_meshes():
    for data in (b"", b"\n\n", b"# nothing\n", "   \r\n".encode()):
        m = parse_obj(data)
        assert m.positions.shape == (0, 3) and m.n_faces == 0 and m.face_vertices.shape == (0,)


TRI = b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"


@pytest.mark.parametrize(
    "data, line, pattern",
    [
        (TRI + b"f 1 2 4\n", 4, r"vertex index 4 .*out of range: 3 vertices are defined before this line"),
        (TRI + b"f 1 2 -4\n", 4, r"vertex index -4 .*valid: 1\.\.3 or -1\.\.-3"),
        (b"f 1 2 3\n" + TRI, 1, r"vertex index 1 .* none is defined before this line"),
        (TRI + b"f 1 2\n", 4, r"face has 2 vertices; a face needs at least 3"),
        (TRI + b"f 1 2 0\n", 4, r"index 0 .*start at 1"),
        (TRI + b"f 1/1 2/1 3/1\n", 4, r"texture coordinate index 1 .*none is defined"),
        (TRI + b"vn 0 0 1\nf 1//2 2//1 3//1\n", 5, r"normal index 2 .*1 normals are defined"),
        (TRI + b"f 1/ 2 3\n", 4, r"bad corner '1/'"),
        (TRI + b"f 1/2/3/4 2 3\n", 4, r"bad corner '1/2/3/4'"),
        (TRI + b"f 1 2 x\n", 4, r"bad vertex index 'x'"),
        (b"v 1 2\n", 1, r"'v' needs x y z.*got 2 numbers"),
        (b"v 1 2 3 4 5\n", 1, r"got 5 numbers"),
        (b"vn 1 2\n", 1, r"'vn' needs x y z"),
        (b"vt 1 2 3 4\n", 1, r"'vt' needs u, u v or u v w"),
        (b"v 1 2 3\nv 1 2,5 3\n", 2, r"unparsable number '2,5'"),
        (b"v 1 2 3\nv 1 2 3x\n", 2, r"unparsable number '3x'"),
        (b"v 0 0 nan\n", 1, r"coordinate 'nan' is not finite"),
        (b"v 0 -inf 0\n", 1, r"coordinate '-inf' is not finite"),
        (b"v 0 1e999 0\n", 1, r"overflows to infinity"),
        (b"# ok\nvx 1 2 3\n", 2, r"unknown statement 'vx'"),
        (b"\x89PNG\r\n\x1a\n", 1, r"unknown statement"),
        (TRI + b"s maybe\n", 4, r"bad smoothing group 'maybe'"),
        (TRI + b"l 1\n", 4, r"an 'l' needs at least 2"),
        (b"v 1 2 \\\n3 4 5\n", 1, r"got 5 numbers"),  # a continued line is reported at its first line
        (b"v 0 0 0\nv 1 2 \\\n3\nv 1 \\\n 2\n", 4, r"got 2 numbers"),  # lines after one count on
        (b"vt \n", 1, r"'vt' needs u, u v or u v w; got 0 numbers"),  # tier 1 once read this as u = -1
        (TRI + b"l 0 1\n", 4, r"vertex index 0 in 'l'"),  # tier 1 once read this as vertex -1
        (TRI + b"l 1/1 2\n", 4, r"texture coordinate index 1 in 'l' .*none is defined"),
    ],
)
def test_errors_name_file_line_and_what_is_valid(data, line, pattern):
    with pytest.raises(ObjError, match=pattern) as info:
        parse_obj(data, "bad.obj")
    err = info.value
    assert isinstance(err, GeometryError) and isinstance(err, TesseraError)
    assert (err.path, err.line) == ("bad.obj", line)
    assert str(err).startswith(f"bad.obj:{line}: ")


def test_missing_file_is_an_obj_error(tmp_path):
    with pytest.raises(ObjError, match="cannot read the file") as info:
        read_obj(tmp_path / "nope.obj")
    assert info.value.path == str(tmp_path / "nope.obj") and info.value.line is None


def test_read_from_file_object_and_bytes(tmp_path):
    p = tmp_path / "t.obj"
    p.write_bytes(TRI + b"f 1 2 3\n")
    with open(p, "rb") as fh:
        assert read_obj(fh).face_vertices.tolist() == [0, 1, 2]
    assert read_obj(TRI + b"f 3 2 1\n").face_vertices.tolist() == [2, 1, 0]


def _awkward_positions(rng, n):
    p = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-12, 12, size=(n, 1))
    p[0] = (0.0, -0.0, 1e-310)  # signed zero and a subnormal must survive
    p[1] = (1 / 3, 2**60 + 1, -5e-324)
    return p


def test_round_trip_is_bit_exact(tmp_path):
    rng = np.random.default_rng(5)
    p = _awkward_positions(rng, 200)
    sizes = rng.integers(3, 7, size=60)
    fi = rng.integers(0, len(p), size=int(sizes.sum()))
    poly = PolyMesh(p, fi, sizes)
    path = tmp_path / "poly.obj"
    write_obj(path, poly)
    back = read_obj(path)
    assert back.positions.tobytes() == p.tobytes()
    assert back.face_sizes.tolist() == sizes.tolist() and back.face_vertices.tolist() == fi.tolist()
    # with per-vertex normals: v//vn corners
    normals = rng.normal(size=p.shape)
    back = parse_obj(format_obj(poly, normals=normals))
    assert back.normals.tobytes() == normals.tobytes() and back.face_normals.tolist() == fi.tolist()
    assert (back.face_texcoords == -1).all()
    # a TriMesh, through a text file object
    tri = icosphere(2)
    with open(tmp_path / "ico.obj", "w") as fh:
        write_obj(fh, tri)
    back = read_obj(tmp_path / "ico.obj").to_trimesh()
    assert back.positions.tobytes() == tri.positions.tobytes() and np.array_equal(back.faces, tri.faces)


@pytest.mark.parametrize("name", ["suzanne.obj", "bob/bob_tri.obj", "spot/spot_control_mesh.obj"])
def test_objmesh_round_trip_keeps_everything(name):
    m = read_obj(ASSETS / name)
    back = parse_obj(format_obj(m), m.path)
    assert_same(back, m)


def test_fixture_round_trips_through_the_writer():
    m = parse_obj(FIXTURE, "fixture.obj")
    back = parse_obj(format_obj(m), "fixture.obj")
    assert_same(back, m, skip=("ignored",))  # the writer drops ignored free-form statements
    assert back.ignored == {}


def test_writer_precision_and_normals_validation():
    m = TriMesh([(0.123456789, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    text = format_obj(m, precision=4).decode()
    assert "v 0.1235 0 0" in text and "f 1 2 3" in text
    with pytest.raises(GeometryError, match="one row per vertex"):
        format_obj(m, normals=np.zeros((2, 3)))


def test_fast_tier_on_a_generated_file_matches_reference():
    tri = icosphere(3)
    p = tri.positions
    uv = p[:, :2] * 0.5 + 0.5
    lines = ["v %.6f %.6f %.6f" % tuple(r) for r in p]
    lines += ["vt %.6f %.6f" % tuple(r) for r in uv]
    lines += ["vn %.6f %.6f %.6f" % tuple(r) for r in p]
    f = tri.faces + 1
    lines += ["f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, b, b, b, c, c, c) for a, b, c in f]
    data = ("\n".join(lines) + "\n").encode()
    fast = blocks.parse_blocks(data)
    assert_same(fast, reference.parse_reference(data))
    assert fast.face_vertices.reshape(-1, 3).tolist() == tri.faces.tolist()
    # a quad among the triangles, negative indices and v//vn still take the fast tier
    data2 = data + b"f -1//1 -2//2 -3//3 -4//4\n"
    with pytest.raises(NotHandled):
        blocks.parse_blocks(data2)  # mixed corner forms within one run: tier 2 takes it
    assert_same(vectorized.parse_vectorized(data2), reference.parse_reference(data2))


# ---------------------------------------------------------------------------------------------
# fuzzing: mutated valid files give a mesh or an ObjError, quickly, and every tier agrees

SEEDS = [
    FIXTURE,
    FIXTURE.replace(b"\r\n", b"\n"),
    b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
    b"f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/2/1\n",
    (ASSETS / "spot" / "spot_control_mesh.obj").read_bytes()[:1500] + b"\nf 1/1 2/2 3/3\n",
]
ALPHABET = b"0123456789 /-+.eE\n\r\t\\#vtnfl\x00\xff"


def _layout(corner: str) -> bytes:
    """A small file laid out for the fastest tier, with corners of one form."""
    ico = icosphere(0)
    lines = ["v %.6f %.6f %.6f" % tuple(r) for r in ico.positions]
    lines += ["vt %.4f %.4f" % tuple(r) for r in ico.positions[:, :2]]
    lines += ["vn %.6f %.6f %.6f" % tuple(r) for r in ico.positions]
    lines += ["f " + " ".join(corner.format(i) for i in f) for f in (ico.faces + 1).tolist()]
    return ("\n".join(lines) + "\n").encode()


SEEDS += [_layout(c) for c in ("{0}", "{0}/{0}", "{0}//{0}", "{0}/{0}/{0}")]
SEEDS += [b"\xef\xbb\xbf" + SEEDS[-1]]  # a UTF-8 byte order mark, which every tier skips


def _mutate(data: bytes, ops) -> bytes:
    """Apply (operation, position, payload) edits: replace, insert, delete, duplicate a line, truncate."""
    data = bytearray(data)
    for op, at, payload in ops:
        i = at % max(len(data), 1)
        if op == "replace" and data:
            data[i] = payload[0]
        elif op == "insert":
            data[i:i] = payload
        elif op == "delete" and data:
            del data[i : i + 1 + len(payload)]
        elif op == "duplicate":
            j = data.find(b"\n", i)
            data[i:i] = data[i : j + 1 if j >= 0 else len(data)]
        elif op == "truncate":
            del data[i:]
    return bytes(data)


def _outcome(fn, data):
    try:
        return fn(data, "fuzz.obj")
    except ObjError as e:
        return ("error", e.line, e.reason)


def check_mutated(data: bytes):
    """A mesh or an ObjError, quickly; the reported error is the reference reader's; a fast tier
    either declines or gives exactly the reference result, never something else."""
    t = time.perf_counter()
    result = _outcome(parse_obj, data)
    assert time.perf_counter() - t < 2.0
    ref = _outcome(reference.parse_reference, data)
    if isinstance(ref, tuple):
        assert result == ref
        assert isinstance(ref[1], int) and ref[1] >= 1
        return
    assert_same(result, ref)
    for tier in (blocks.parse_blocks, vectorized.parse_vectorized):
        try:
            got = tier(data, "fuzz.obj")
        except NotHandled:
            continue
        assert_same(got, ref)


OPS = ("replace", "insert", "delete", "duplicate", "truncate")


def test_seeded_random_mutations():
    # runs without hypothesis too: 300 mutated files from a fixed seed
    rng = np.random.default_rng(2024)
    for _ in range(300):
        seed = SEEDS[rng.integers(len(SEEDS))]
        ops = [
            (OPS[rng.integers(5)], int(rng.integers(1 << 30)),
             bytes(rng.choice(np.frombuffer(ALPHABET, np.uint8), size=int(rng.integers(1, 5)))))
            for _ in range(int(rng.integers(1, 7)))
        ]
        check_mutated(_mutate(seed, ops))


try:
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st
except ImportError:  # the seeded test above still fuzzes
    given = None

if given is None:

    @pytest.mark.skip(reason="hypothesis is not installed")
    def test_fuzzed_files_give_a_mesh_or_an_obj_error():
        pass

else:
    _op = st.tuples(st.sampled_from(OPS), st.integers(0, 1 << 30),
                    st.binary(min_size=1, max_size=4).map(lambda b: bytes(ALPHABET[x % len(ALPHABET)] for x in b)))

    @settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.sampled_from(SEEDS), st.lists(_op, min_size=1, max_size=6))
    def test_fuzzed_files_give_a_mesh_or_an_obj_error(seed, ops):
        check_mutated(_mutate(seed, ops))


@pytest.mark.parametrize(
    "data",
    [
        b" " * 2_000_000 + b"v 1 2 3\n",
        b"f " + b"/" * 300_000 + b"\n",
        b"v 1 2 3 \\\n" * 50_000,
        b"#" * 1_000_000,
        b"v " + b"9" * 200_000 + b" 1 2\n",
        b"\n" * 500_000 + b"f 1 2 3\n",
        b"v " + b"\\ " * 300_000 + b"\n",  # each backslash once looked for its line's end
    ],
    ids=["blanks", "slashes", "continuations", "hashes", "long-number", "many-lines", "backslashes"],
)
def test_pathological_inputs_finish_quickly(data):
    t = time.perf_counter()
    try:
        parse_obj(data)
    except ObjError:
        pass
    assert time.perf_counter() - t < 5.0


# ---------------------------------------------------------------------------------------------
# the hand-over between tiers: NotHandled, and nothing else, sends a file on to the next tier

TABBED = b"v\t0 0 0\nv\t1 0 0\nv\t0 1 0\nf\t1 2 3\n"  # tier 1 declines tabs, tier 2 takes them


def test_tier_one_declines_what_tier_two_reads():
    with pytest.raises(NotHandled):
        blocks.parse_blocks(TABBED)
    assert_same(parse_obj(TABBED), reference.parse_reference(TABBED))
    assert_same(vectorized.parse_vectorized(TABBED), reference.parse_reference(TABBED))


def test_not_handled_hands_over_to_the_reference_reader(monkeypatch):
    data = (ASSETS / "spot" / "spot_control_mesh.obj").read_bytes()

    def decline(data, path=None):
        raise NotHandled

    calls = []
    real = reference.parse_reference

    def spy(data, path=None):
        calls.append(path)
        return real(data, path)

    monkeypatch.setattr(blocks, "parse_blocks", decline)
    monkeypatch.setattr(vectorized, "parse_vectorized", decline)
    monkeypatch.setattr(reference, "parse_reference", spy)
    got = parse_obj(data, "spot.obj")
    assert calls == ["spot.obj"]
    assert_same(got, real(data, "spot.obj"))


@pytest.mark.parametrize("error", [IndexError, ValueError, TypeError, OverflowError, RuntimeError])
def test_a_bug_in_a_fast_tier_is_not_swallowed(monkeypatch, error):
    def broken(*args, **kwargs):
        raise error("a bug in the fast tier")

    data = (ASSETS / "spot" / "spot_control_mesh.obj").read_bytes()
    parse_obj(data)  # takes tier 1
    monkeypatch.setattr(blocks, "_face_block", broken)
    with pytest.raises(error, match="a bug in the fast tier"):
        parse_obj(data)
    parse_obj(TABBED)  # takes tier 2
    monkeypatch.setattr(vectorized, "_index_lines", broken)
    with pytest.raises(error, match="a bug in the fast tier"):
        parse_obj(TABBED)


def test_errors_pass_through_the_fast_tiers_to_the_reference_reader():
    # each fast tier declines a broken file; only the reference reader names the line
    for data in (TRI + b"f 1 2 4\n", TABBED + b"f\t1 2 9\n", TRI + b"s maybe\n"):
        for tier in (blocks.parse_blocks, vectorized.parse_vectorized):
            with pytest.raises(NotHandled):
                tier(data)
        with pytest.raises(ObjError) as info:
            parse_obj(data, "bad.obj")
        assert info.value.line == data.count(b"\n")
