"""The scene-graph examples of the course: a table with a lamp, a solar system, a robot arm, a forest.

All are Z-up (the ground is z = 0, as geometry/primitives' grid), in metre-like units. Meshes are
small and shared by key, so the same leg, sphere, link or tree is one mesh drawn from many nodes
(instancing); sizes that differ per node are node scales on leaves, so no scale leaks into a
child. `example(name, **params)` builds one; EXAMPLES lists them.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import GeometryError
from ..mesh import TriMesh
from ..primitives import cube, icosphere, octahedron
from ..validate import choice, integer, number
from .graph import SceneGraph
from .transform import Transform

EXAMPLES = ("table", "solar", "robot", "forest")
MAX_TREES = 40_000
MAX_JOINTS = 16


# ---------------------------------------------------------------------- small meshes
def box(sx: float, sy: float, sz: float, z0: float | None = None) -> TriMesh:
    """Axis-aligned box of size (sx, sy, sz), centred at the origin (or with its bottom at z0)."""
    c = cube(1.0)
    p = c.positions * np.array([sx, sy, sz])
    if z0 is not None:
        p[:, 2] += z0 + sz / 2
    return TriMesh(p, c.faces)


def prism(n: int, radius: float, height: float) -> TriMesh:
    """Closed n-gon prism from z = 0 to z = height: 4n - 4 triangles (caps fanned from a corner)."""
    a = 2 * np.pi * np.arange(n) / n
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    p = np.concatenate([np.column_stack([ring, np.zeros(n)]), np.column_stack([ring, np.full(n, height)])])
    i = np.arange(n)
    j = (i + 1) % n
    # ring CCW seen from +z: (b_i, b_j, t_j) and (b_i, t_j, t_i) face outwards
    sides = np.concatenate([np.stack([i, j, n + j], 1), np.stack([i, n + j, n + i], 1)])
    k = np.arange(1, n - 1)
    bottom = np.stack([np.zeros_like(k), k + 1, k], 1)  # CW from above = CCW from below
    top = np.stack([np.full_like(k, n), n + k, n + k + 1], 1)
    return TriMesh(p, np.concatenate([sides, bottom, top]))


# ---------------------------------------------------------------------- the table
def table(lamp_base=30.0, lamp_arm=25.0, lamp_head=-60.0) -> SceneGraph:
    """The course's table: WORLD/table1Trans/table1Rot/top1Trans/lampTrans..., legs sharing one mesh.

    The lamp's three joints (base turn about z, arm and head tilts about y) are nodes whose
    rotation is the joint angle in degrees."""
    base = number(lamp_base, "lamp_base")
    arm = number(lamp_arm, "lamp_arm")
    head = number(lamp_head, "lamp_head")
    g = SceneGraph()
    g.add_mesh("top", box(1.6, 0.9, 0.05))
    g.add_mesh("leg", box(0.06, 0.06, 0.725, z0=0.0))
    g.add_mesh("lamp_base", prism(12, 0.1, 0.03))
    g.add_mesh("lamp_arm", box(0.03, 0.03, 0.4, z0=0.0))
    g.add_mesh("lamp_head", prism(8, 0.07, 0.12))
    t = g.add("table1Trans", transform=Transform((0.3, -0.2, 0.0)), color=(0.55, 0.35, 0.2))
    r = g.add("table1Rot", t, Transform.from_axis_angle((0, 0, 1), 20.0))
    top = g.add("top1Trans", r, Transform((0.0, 0.0, 0.75)), mesh="top", color=(0.62, 0.42, 0.25))
    for k, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)], start=1):
        g.add(f"leg{k}Trans", r, Transform((sx * 0.72, sy * 0.37, 0.0)), mesh="leg")
    lamp = g.add("lampTrans", top, Transform((0.45, 0.15, 0.025)), color=(0.8, 0.2, 0.2))
    b = g.add("lampBase", lamp, Transform.from_axis_angle((0, 0, 1), base), mesh="lamp_base")
    a = g.add("lampArm", b, Transform.from_axis_angle((0, 1, 0), arm, translation=(0, 0, 0.03)), mesh="lamp_arm")
    # the head hangs from the arm's end, tilted; its shade opens along -z of its own frame
    g.add("lampHead", a, Transform.from_axis_angle((0, 1, 0), head + 180.0, translation=(0, 0, 0.4)),
          mesh="lamp_head", color=(0.95, 0.85, 0.3))
    return g


# ---------------------------------------------------------------------- the solar system
# name, orbit radius, orbital period, radius, spin period, axial tilt (deg), color, moons
_PLANETS = (
    ("mercury", 2.2, 0.24, 0.12, 0.5, 0.0, (0.6, 0.55, 0.5), ()),
    ("venus", 3.2, 0.62, 0.25, -0.8, 3.0, (0.9, 0.75, 0.45), ()),
    ("earth", 4.5, 1.0, 0.27, 0.1, 23.4, (0.2, 0.45, 0.9), (("moon", 0.6, 0.075, 0.08),)),
    ("mars", 6.0, 1.88, 0.18, 0.11, 25.2, (0.85, 0.35, 0.2), (("phobos", 0.3, 0.02, 0.03), ("deimos", 0.45, 0.05, 0.025))),
    ("jupiter", 8.5, 11.86, 0.7, 0.04, 3.1, (0.85, 0.7, 0.5), (("io", 1.0, 0.05, 0.07), ("europa", 1.3, 0.1, 0.06))),
)


def solar(time=0.0) -> SceneGraph:
    """Sun, planets on circular orbits with tilted spins, moons around planets.

    Each orbit is a pivot node turned about z by 360° · time / period, with the body one
    translation out from it, so a planet's moons follow the planet but not its spin."""
    t = number(time, "time")
    g = SceneGraph()
    g.add_mesh("sphere", icosphere(2, 1.0))
    sys_ = g.add("solarSystem")
    g.add("sun", sys_, Transform.from_axis_angle((0, 0, 1), 360.0 * t / 0.07, scale=(1.2, 1.2, 1.2)),
          mesh="sphere", color=(1.0, 0.8, 0.25))
    for name, r, period, size, spin, tilt, color, moons in _PLANETS:
        orbit = g.add(f"{name}Orbit", sys_, Transform.from_axis_angle((0, 0, 1), 360.0 * t / period))
        trans = g.add(f"{name}Trans", orbit, Transform((r, 0.0, 0.0)), color=color)
        tilt_n = g.add(f"{name}Tilt", trans, Transform.from_axis_angle((1, 0, 0), tilt))
        g.add(name, tilt_n, Transform.from_axis_angle((0, 0, 1), 360.0 * t / spin, scale=(size,) * 3), mesh="sphere")
        for moon, mr, mperiod, msize in moons:
            mo = g.add(f"{moon}Orbit", trans, Transform.from_axis_angle((0, 0, 1), 360.0 * t / mperiod))
            g.add(moon, mo, Transform((mr, 0.0, 0.0), scale=(msize,) * 3), mesh="sphere", color=(0.75, 0.75, 0.75))
    return g


# ---------------------------------------------------------------------- the robot arm
_AXES = ((0, 0, 1), (0, 1, 0), (0, 1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1))
_LENGTHS = (0.3, 0.8, 0.7, 0.3, 0.25, 0.15)


def robot(joints=(0.0, 30.0, -45.0, 0.0, 30.0, 0.0)) -> SceneGraph:
    """A serial chain: base, then per joint a pivot (rotation by the joint angle, degrees, about
    z, y, y, z, y, z, ...) carrying a link and the next joint; the end effector node is "effector"."""
    if isinstance(joints, (str, bytes)) or not hasattr(joints, "__len__"):
        raise GeometryError(f"joints must be a sequence of angles in degrees, got {joints!r}")
    if not 1 <= len(joints) <= MAX_JOINTS:
        raise GeometryError(f"joints must hold 1..{MAX_JOINTS} angles, got {len(joints)}")
    angles = [number(a, f"joints[{k}]") for k, a in enumerate(joints)]
    g = SceneGraph()
    g.add_mesh("base", prism(16, 0.3, 0.2))
    g.add_mesh("joint", icosphere(1, 0.09))
    g.add_mesh("link", box(0.1, 0.1, 1.0, z0=0.0))
    g.add_mesh("gripper", box(0.16, 0.04, 0.08, z0=0.0))
    parent = g.add("robotBase", mesh="base", color=(0.3, 0.3, 0.35))
    offset = 0.2
    for k, angle in enumerate(angles):
        axis, length = _AXES[k % len(_AXES)], _LENGTHS[k % len(_LENGTHS)]
        j = g.add(f"joint{k}", parent, Transform.from_axis_angle(axis, angle, translation=(0, 0, offset)),
                  mesh="joint", color=(0.9, 0.55, 0.1))
        g.add(f"link{k}", j, Transform(scale=(1.0, 1.0, length)), mesh="link",
              color=(0.85, 0.85, 0.9) if k % 2 else (0.3, 0.5, 0.8))
        parent, offset = j, length
    g.add("effector", parent, Transform((0, 0, offset)), mesh="gripper", color=(0.9, 0.2, 0.2))
    return g


# ---------------------------------------------------------------------- the forest
TREE_DETAILS = ("full", "coarse", "coarsest")


def pyramid(radius: float) -> TriMesh:
    """A regular tetrahedron with a vertex up (a conifer's crown in 4 triangles), in the sphere of `radius`."""
    a = 2 * np.pi * np.arange(3) / 3
    ring = radius * 2 * np.sqrt(2) / 3
    p = np.vstack([[0.0, 0.0, radius], np.column_stack([ring * np.cos(a), ring * np.sin(a), np.full(3, -radius / 3)])])
    return TriMesh(p, np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]))


def spike(radius: float, height: float) -> TriMesh:
    """A triangular pyramid standing on the ground (z = 0) with its apex at `height`: a trunk in 4 triangles."""
    a = 2 * np.pi * np.arange(3) / 3
    p = np.vstack([[0.0, 0.0, height], np.column_stack([radius * np.cos(a), radius * np.sin(a), np.zeros(3)])])
    return TriMesh(p, np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]))


def tree_meshes(detail: str) -> tuple[TriMesh, TriMesh]:
    """The forest's trunk and crown, all closed: full 20 + 20 triangles (a hexagonal prism, an
    icosahedron); coarse 8 + 8 (a triangular prism, an octahedron); coarsest 4 + 4 (a spike under a pyramid)."""
    detail = choice(detail, "detail", TREE_DETAILS)
    if detail == "full":
        return prism(6, 0.12, 1.0), icosphere(0, 0.7)
    if detail == "coarse":
        return prism(3, 0.12, 1.0), octahedron(0.7)
    return spike(0.12, 1.3), pyramid(0.7)  # the spike reaches the pyramid's base (1.5 - 0.7 / 3)


def forest(trees=10_000, seed=0, spacing=2.0, patch=10, detail="full") -> SceneGraph:
    """`trees` trees on a square grid with seeded jitter, in patches of patch x patch trees.

    Each tree is a node (position, turn, size) with a trunk and a crown child: two meshes in all,
    low-poly (an icosahedron on a hexagonal prism: 40 triangles a tree, 400k for 10,000, which a
    software rasterizer draws at frame rate). Patches give hierarchical culling whole blocks to skip.
    `detail` "coarse" or "coarsest" is the same forest, node for node, with simpler shared meshes
    (16 or 8 triangles a tree, tree_meshes): the levels of detail of the moving view."""
    n = integer(trees, "trees", 1, MAX_TREES)
    seed = integer(seed, "seed", 0)
    spacing = number(spacing, "spacing")
    patch = integer(patch, "patch", 1)
    rng = np.random.default_rng(seed)
    g = SceneGraph()
    trunk, crown = tree_meshes(detail)
    g.add_mesh("trunk", trunk)
    g.add_mesh("crown", crown)
    side = math.ceil(math.sqrt(n))
    jitter = rng.uniform(-0.3, 0.3, (n, 2)) * spacing
    turn = rng.uniform(0.0, 360.0, n)
    size = rng.uniform(0.7, 1.3, n)
    green = rng.uniform(0.0, 1.0, n)
    ground = g.add("forest", color=(0.45, 0.3, 0.15))
    patches: dict[tuple, tuple] = {}  # (pi, pj) -> (node, centre x, centre y)
    half = (side - 1) / 2
    for k in range(n):
        i, j = k % side, k // side
        key = (i // patch, j // patch)
        hit = patches.get(key)
        if hit is None:
            cx = ((key[0] + 0.5) * patch - 0.5 - half) * spacing
            cy = ((key[1] + 0.5) * patch - 0.5 - half) * spacing
            node = g.add(f"patch_{key[0]}_{key[1]}", ground, Transform((cx, cy, 0.0)))
            hit = patches[key] = (node, cx, cy)
        p, cx, cy = hit
        x = float((i - half) * spacing + jitter[k, 0] - cx)
        y = float((j - half) * spacing + jitter[k, 1] - cy)
        s = float(size[k])
        tree = g.add(f"tree_{k}", p, Transform.from_axis_angle((0, 0, 1), float(turn[k]), translation=(x, y, 0.0),
                                                              scale=(s, s, s)))
        g.add("trunk", tree, mesh="trunk")
        c = float(green[k])
        g.add("crown", tree, Transform((0.0, 0.0, 1.5)), mesh="crown",
              color=(0.1 + 0.15 * c, 0.35 + 0.3 * c, 0.1 + 0.1 * c))
    return g


_BUILDERS = {"table": table, "solar": solar, "robot": robot, "forest": forest}
_PARAMS = {
    "table": ("lamp_base", "lamp_arm", "lamp_head"),
    "solar": ("time",),
    "robot": ("joints",),
    "forest": ("trees", "seed", "spacing", "patch", "detail"),
}


def example(name: str, **params) -> SceneGraph:
    """Build the example `name` (one of EXAMPLES) with its parameters."""
    choice(name, "scene-graph example", EXAMPLES)
    valid = _PARAMS[name]
    for k in params:
        if k not in valid:
            raise GeometryError(f"example {name!r} has no parameter {k!r}; valid: {', '.join(valid)}")
    return _BUILDERS[name](**params)
