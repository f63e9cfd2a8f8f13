"""glTF 2.0 scene I/O (issue 15): files from an independent writer (trimesh), our round trip, bad files."""

import base64
import json
import os

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from geometry.errors import GeometryError
from geometry.scene_graph import EXAMPLES, SceneGraph, Transform, example
from geometry.scene_graph.gltf import load_gltf, save_gltf
from geometry.mesh import TriMesh

SMALL = {"forest": {"trees": 150}}


def trimesh_scene():
    rng = np.random.default_rng(4)

    def rt(scale=1.0):
        m = np.eye(4)
        m[:3, :3] = Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix() * scale
        m[:3, 3] = rng.normal(size=3)
        return m

    s = trimesh.Scene()
    box = trimesh.creation.box((1.0, 2.0, 3.0))
    ico = trimesh.creation.icosphere(1)
    s.add_geometry(box, node_name="base", geom_name="box", transform=rt())
    s.add_geometry(ico, node_name="ball", geom_name="ico", transform=rt(1.5), parent_node_name="base")
    s.add_geometry(box, node_name="box2", geom_name="box", transform=rt(0.5), parent_node_name="ball")
    s.graph.update(frame_to="empty", frame_from="base", matrix=rt())  # a node without geometry
    s.add_geometry(ico, node_name="ball2", geom_name="ico", transform=rt(), parent_node_name="empty")
    return s


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_file_written_by_trimesh(tmp_path, ext):
    s = trimesh_scene()
    path = tmp_path / f"scene{ext}"
    s.export(str(path))
    g, warnings = load_gltf(path)
    assert warnings == []
    names = [n for n in s.graph.nodes if n != s.graph.base_frame]
    assert sorted(g.name(i) for i in range(1, g.n_nodes)) == sorted(names)
    tri = 0
    for n in names:
        m, geom = s.graph.get(n)
        i = g.find(n)
        np.testing.assert_allclose(g.world(i), m, atol=1e-6)
        if geom is None:
            assert g.mesh_of(i) is None
        else:
            assert g.meshes[g.mesh_of(i)].n_faces == len(s.geometry[geom].faces)
            tri += len(s.geometry[geom].faces)
    assert g.n_triangles() == tri
    # trimesh's nesting survives: box2 is under ball, under base
    assert g.path(g.find("box2")) == "WORLD/base/ball/box2"


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_round_trip_of_examples(tmp_path, name, ext):
    g = example(name, **SMALL.get(name, {}))
    g.set_local(g.children(0)[0], Transform.from_matrix(np.array(  # a sheared matrix node
        [[1.0, 0.3, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]])))
    path = save_gltf(g, tmp_path / f"{name}{ext}")
    h, warnings = load_gltf(path)
    assert warnings == []
    assert h.n_nodes == g.n_nodes
    idx = [h.find(g.path(i)) for i in range(g.n_nodes)]
    np.testing.assert_allclose(h.world_all()[idx], g.world_all(), atol=1e-9)
    np.testing.assert_allclose(h.colors()[idx], g.colors(), atol=1e-12)
    assert h.n_triangles() == g.n_triangles()
    for i in range(g.n_nodes):
        k = g.mesh_of(i)
        assert (k is None) == (h.mesh_of(idx[i]) is None)
        if k is not None:
            assert h.meshes[h.mesh_of(idx[i])].n_faces == g.meshes[k].n_faces
    # instancing survives: as many meshes as before
    assert len(h.meshes) == len(g.meshes)
    # any other reader sees the same file: trimesh agrees on the triangle count
    assert sum(len(m.faces) for m in trimesh.load(path, force="scene").dump()) == g.n_triangles()


def _write(tmp_path, doc, name="bad.gltf"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def _good_doc():
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], "<f4").tobytes()
    idx = np.array([0, 1, 2], "<u4").tobytes()
    blob = pos + idx
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "tri", "mesh": 0, "translation": [1, 2, 3]}],
        "meshes": [{"name": "m", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                      {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    }


def test_hand_written_file_and_unsupported_parts(tmp_path):
    doc = _good_doc()
    g, w = load_gltf(_write(tmp_path, doc, "ok.gltf"))
    assert g.paths() == ["WORLD", "WORLD/tri"] and g.n_triangles() == 1 and w == []
    np.testing.assert_array_equal(g.world(1)[:3, 3], [1, 2, 3])
    doc["animations"] = [{"channels": [], "samplers": []}]
    doc["skins"] = [{"joints": [0]}, {"joints": [0]}]
    doc["meshes"][0]["primitives"].append({"attributes": {"POSITION": 0}, "mode": 1})
    doc["meshes"][0]["primitives"].append({"attributes": {"POSITION": 0}, "mode": 0})
    doc["meshes"][0]["primitives"].append({"attributes": {"POSITION": 0}, "mode": 1})
    g, w = load_gltf(_write(tmp_path, doc, "warn.gltf"))
    assert g.n_triangles() == 1
    assert sorted(w) == sorted(["1 animations ignored (not supported)", "2 skins ignored (not supported)",
                                "primitives of mode 1 (lines) skipped: triangles only",
                                "primitives of mode 0 (points) skipped: triangles only"])


def test_malformed_files_name_the_file(tmp_path):
    g = example("table")
    glb = save_gltf(g, tmp_path / "t.glb")
    data = glb.read_bytes()
    cut = tmp_path / "cut.glb"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(GeometryError, match=r"cut\.glb: truncated GLB"):
        load_gltf(cut)
    doc = _good_doc()
    del doc["asset"]
    with pytest.raises(GeometryError, match=r"noasset\.gltf is not a glTF 2\.0 file: .*'asset'"):
        load_gltf(_write(tmp_path, doc, "noasset.gltf"))
    doc = _good_doc()
    doc["accessors"][0]["count"] = 4
    with pytest.raises(GeometryError, match=r"range\.gltf: .*POSITION.*reads bytes 0\.\.48 of bufferView 0, which has 36"):
        load_gltf(_write(tmp_path, doc, "range.gltf"))
    doc = _good_doc()
    doc["meshes"][0]["primitives"][0]["indices"] = 7
    with pytest.raises(GeometryError, match=r"idx\.gltf: .*accessor 7 does not exist"):
        load_gltf(_write(tmp_path, doc, "idx.gltf"))
    doc = _good_doc()
    doc["buffers"][0]["uri"] = "missing.bin"
    with pytest.raises(GeometryError, match=r"nobuf\.gltf: buffer 0: file 'missing\.bin' is missing"):
        load_gltf(_write(tmp_path, doc, "nobuf.gltf"))
    doc = _good_doc()
    doc["nodes"] = 5
    with pytest.raises(GeometryError, match=r"type\.gltf: malformed glTF"):
        load_gltf(_write(tmp_path, doc, "type.gltf"))
    doc = _good_doc()
    doc["nodes"][0]["children"] = [0]
    with pytest.raises(GeometryError, match="reached twice"):
        load_gltf(_write(tmp_path, doc, "cycle.gltf"))
    (tmp_path / "img.gltf").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(GeometryError, match=r"img\.gltf is not a glTF file"):
        load_gltf(tmp_path / "img.gltf")
    with pytest.raises(GeometryError, match=r"cannot read glTF file .*nothere\.glb"):
        load_gltf(tmp_path / "nothere.glb")


def test_save_is_atomic_and_checks_the_extension(tmp_path, monkeypatch):
    g = example("robot")
    with pytest.raises(GeometryError, match=r"\.obj: the extension must be \.gltf or \.glb"):
        save_gltf(g, tmp_path / "x.obj")
    target = tmp_path / "keep.glb"
    target.write_bytes(b"old")

    def boom(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(GeometryError, match="No space left"):
        save_gltf(g, target)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.glb"]  # no temporary left behind


def test_world_with_its_own_transform_and_empty_graph(tmp_path):
    g = SceneGraph()
    g.add_mesh("t", TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))
    g.add("a", mesh="t")
    g.set_local(0, Transform((0, 0, 5.0)))
    h, _ = load_gltf(save_gltf(g, tmp_path / "w.gltf"))
    # WORLD's own transform is kept as a node named WORLD under the loaded root
    np.testing.assert_allclose(h.world(h.find("WORLD/WORLD/a")), g.world(1))
    e, _ = load_gltf(save_gltf(SceneGraph(), tmp_path / "e.glb"))
    assert e.n_nodes == 1
