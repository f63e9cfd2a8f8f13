"""`tessera export` and viewer/export.py: the mesh behind a scene's picture written as OBJ and read
back (geometry.obj.read_obj) with the same V, F and positions; one-line refusals, nothing half-written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from geometry.obj import read_obj
from geometry.polymesh import PolyMesh
from test_cli import one_error_line, run
from viewer.export import ExportError, default_export_name, export_mesh
from viewer.scenes import SCENES
from viewer.settings import Settings

REPO = Path(__file__).resolve().parents[1]


def settings_of(scene: str, **values) -> Settings:
    return Settings.default(scene).with_values(scene, **values) if values else Settings.default(scene)


def sets(scene: str, values: dict) -> list[str]:
    return [a for k, v in values.items() for a in ("--set", f"{scene}.{k}={v}")]


# scene, its values, V, F, face size (None: triangles as a TriMesh)
CASES = [
    ("shapes", {}, 8, 12, None),  # the cube
    ("shapes", {"shape": "icosahedron", "normals": "facet"}, 12, 20, None),  # drawn split: 60 vertices
    ("sphere", {"layout": "strips"}, 12 * 24 + 2, 2 * 24 * 12, None),  # drawn as strips and fans
    ("subdivision", {"scheme": "catmull-clark", "level": 1}, 26, 24, 4),
    ("subdivision", {"scheme": "catmull-clark", "level": 1, "normals": "facet"}, 26, 24, 4),
    ("terrain", {"size": 4}, 17 * 17, 2 * 16 * 16, None),  # the water plane is not the mesh's
    ("teapot", {"evaluation": "gpu"}, 32 * 81, 32 * 2 * 64, None),  # tessellated on demand
]


@pytest.mark.parametrize("scene, values, n_vertices, n_faces, face_size", CASES)
def test_the_exported_file_reads_back_as_the_mesh_behind_the_picture(capsys, tmp_path, scene, values, n_vertices,
                                                                     n_faces, face_size):
    out = tmp_path / "mesh.obj"
    code, stdout, err = run(capsys, "export", scene, *sets(scene, values), "--out", str(out))
    assert code == 0, err
    kind = "quads" if face_size == 4 else "triangles"
    assert stdout.strip().startswith(f"{out}: {scene} mesh ") and stdout.strip().endswith(
        f"{n_vertices} vertices, {n_faces} {kind}") and len(stdout.strip().splitlines()) == 1
    back = read_obj(out)
    assert (back.n_vertices, back.n_faces) == (n_vertices, n_faces)
    if face_size is None:
        assert np.all(back.face_sizes == 3)
    else:
        assert np.all(back.face_sizes == face_size)  # quads stay quads

    # the same arrays, bit for bit, as the scene's own mesh built here
    geometry = SCENES[scene]().build(settings_of(scene, **values).params)
    mesh = geometry.source.get_mesh()
    assert np.array_equal(back.positions, mesh.positions)
    if isinstance(mesh, PolyMesh):
        assert np.array_equal(back.face_sizes, mesh.face_sizes)
        assert np.array_equal(back.face_vertices, mesh.face_indices)
    else:
        assert np.array_equal(back.face_vertices.reshape(-1, 3), mesh.faces)


def test_facet_shading_exports_the_shared_vertex_mesh_not_the_split_one(tmp_path):
    settings = settings_of("subdivision", scheme="catmull-clark", level=1, normals="facet")
    drawn = SCENES["subdivision"]().build(settings.params)
    assert len(drawn.positions) == 3 * 48  # what the GPU gets: 48 triangles, vertices split per face
    back = read_obj(export_mesh(settings, tmp_path / "m.obj"))
    assert back.n_vertices == 26 and back.n_faces == 24
    # each quad's corners are shared with its neighbours: every vertex is used by 3 or 4 faces
    uses = np.bincount(back.face_vertices, minlength=back.n_vertices)
    assert set(uses.tolist()) == {3, 4}


def test_a_gpu_teapot_exports_what_the_cpu_evaluation_draws(tmp_path):
    gpu = settings_of("teapot", evaluation="gpu", tess_level=3)
    assert len(SCENES["teapot"]().build(gpu.params).positions) == 0  # nothing drawn from the CPU
    back = read_obj(export_mesh(gpu, tmp_path / "t.obj"))
    cpu = SCENES["teapot"]().build(settings_of("teapot", evaluation="cpu", tess_level=3).params)
    assert np.array_equal(back.positions, cpu.positions)  # CPU vertex normals: the same vertices
    assert np.array_equal(back.face_vertices.reshape(-1, 3), cpu.draws[0].indices.reshape(-1, 3))


def test_settings_file_without_a_scene_and_the_default_name(capsys, tmp_path, monkeypatch):
    saved = tmp_path / "s.json"
    settings_of("subdivision", scheme="loop", mesh="tetrahedron", level=2).save(saved)
    monkeypatch.chdir(tmp_path)
    code, stdout, err = run(capsys, "export", "--settings", str(saved))
    assert code == 0, err
    assert stdout.startswith("tetrahedron-loop-2.obj: subdivision mesh tetrahedron-loop-2 ")
    back = read_obj(tmp_path / "tetrahedron-loop-2.obj")
    assert back.n_faces == 4 * 16 and np.all(back.face_sizes == 3)
    assert default_export_name(Settings.default("shapes")) == "cube.obj"
    assert default_export_name(Settings.load(saved)) == "tetrahedron-loop-2.obj"


@pytest.mark.parametrize("argv, words", [
    (["export", "curve"], ["nothing to export", "'curve'", "2D view", "any scene but curve"]),
    (["export", "terrain", "--set", "terrain.view=profile"], ["nothing to export", "'terrain'", "view=surface"]),
    (["export", "shapes", "--out", "{tmp}/m.stl"], ["m.stl", "'.stl' is not a format tessera writes", "valid: .obj"]),
    (["export", "shapes", "--out", "{tmp}/m"], ["no extension", "valid: .obj"]),
    (["export", "shapes", "--out", ""], ["--out is empty", "mesh.obj"]),
    (["export"], ["export needs a scene name or --settings FILE"]),
    (["export", "shapes", "--set", "shapes.shape=dodecahedron"], ["shapes.shape", "icosahedron"]),
    (["export", "shapes", "--size", "64x64"], ["unrecognized arguments: --size"]),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(capsys, tmp_path, argv, words):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if "--out" not in argv:
        argv += ["--out", str(tmp_path / "m.obj")]
    code, stdout, err = run(capsys, *argv)
    assert code == 2 and stdout == ""
    line = one_error_line(err)
    for w in words:
        assert w in line, line
    assert list(tmp_path.iterdir()) == []


def test_a_refused_export_keeps_the_file_that_was_there(capsys, tmp_path):
    out = tmp_path / "m.obj"
    out.write_bytes(b"# mine\n")
    code, _, err = run(capsys, "export", "curve", "--out", str(out))
    assert code == 2 and "nothing to export" in one_error_line(err)
    assert out.read_bytes() == b"# mine\n" and os.listdir(tmp_path) == ["m.obj"]
    with pytest.raises(ExportError, match="not a format tessera writes"):
        export_mesh(Settings.default("shapes"), tmp_path / "m.ply")
    code, _, _ = run(capsys, "export", "shapes", "--out", str(out))  # a good one replaces it
    assert code == 0 and read_obj(out).n_faces == 12 and os.listdir(tmp_path) == ["m.obj"]
    (tmp_path / "folder.obj").mkdir()
    code, _, err = run(capsys, "export", "shapes", "--out", str(tmp_path / "folder.obj"))
    assert code == 2 and "it is a folder" in one_error_line(err)


def test_export_needs_no_gl(tmp_path):
    """The window's panel and the CLI call the same GL-free function: no moderngl import, no context."""
    script = ("import sys; from viewer.cli import main; code = main(['export', 'shapes', '--out', 'c.obj']); "
              "assert code == 0; assert 'moderngl' not in sys.modules, 'moderngl imported'")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": str(REPO), "TESSERA_GL_BACKEND": "no-such-backend"})
    assert proc.returncode == 0, proc.stderr
    assert read_obj(tmp_path / "c.obj").n_vertices == 8
