"""Instanced drawing on the GPU (SceneGeometry.instances): one buffer of per-instance attributes
per draw — the node's world matrix (a mat4, column-major), its colour and the number of its first
face in the world mesh — refilled each frame with the instances the view-frustum cull keeps, so
a culled node costs nothing to draw and a forest of 10,000 trees is two meshes and two
instanced draw calls."""

from __future__ import annotations

import moderngl
import numpy as np

from viewer.scenes.base import Instances

FLOATS = 16 + 9 + 3 + 1  # mat4, its normal matrix (mat3), colour, first face (an int's bits in a float slot)


def spread_order(k: int) -> np.ndarray:
    """A permutation of range(k) whose every prefix is spread evenly over it: a seeded shuffle,
    so the first m of k instances drawn are a random one in k / m, not the first rows of the
    forest (a low-discrepancy sequence over the row-major index showed stripes of the rows).
    Draws of equal length get the same order, so a tree's trunk and crown (the same j-th
    instance of their draws) are kept or dropped together."""
    return np.random.default_rng(k).permutation(k)


class InstanceBuffers:
    def __init__(self, ctx: moderngl.Context, instances: Instances):
        self.instances = instances
        self.rows: list[np.ndarray] = []
        self.nodes: list[np.ndarray] = []  # each row's node, in the rows' (spread) order
        for models, colors, first, nodes in zip(instances.models, instances.colors, instances.first_face,
                                                instances.nodes):
            k = len(models)
            order = spread_order(k) if instances.fraction < 1.0 else np.arange(k)
            row = np.empty((k, FLOATS), np.float32)
            m = np.asarray(models, np.float64)
            row[:, :16] = m.transpose(0, 2, 1).reshape(k, 16)  # column-major, as GLSL reads a mat4
            # the inverse transpose, column-major: its transpose's rows
            row[:, 16:25] = np.linalg.inv(m[:, :3, :3]).reshape(k, 9)
            row[:, 25:28] = colors
            row[:, 28] = np.asarray(first, np.int32).view(np.float32)
            self.rows.append(row[order])
            self.nodes.append(np.asarray(nodes)[order])
        self.buffers = [ctx.buffer(reserve=max(row.nbytes, 4)) for row in self.rows]
        self.counts = [0] * len(self.rows)
        self.stats: dict = {}
        self.show(None)

    def show(self, visible: np.ndarray | None) -> None:
        """Upload the instances of the nodes `visible` (an (N,) mask; None: all) to draw next."""
        for k, (row, buffer) in enumerate(zip(self.rows, self.buffers)):
            keep = row if visible is None else row[visible[self.nodes[k]]]
            if self.instances.fraction < 1.0:  # a spread prefix of the visible ones
                keep = keep[: int(np.ceil(len(keep) * self.instances.fraction))]
            if len(keep):
                buffer.write(keep.tobytes())
            self.counts[k] = len(keep)

    def set_view(self, view, proj, cull: bool = True) -> None:
        """Cull for this frame's matrices (when the scene culls) and upload what is kept."""
        if self.instances.cull is None or not cull:
            self.show(None)
            return
        visible, self.stats = self.instances.cull(view, proj)
        self.show(np.asarray(visible, bool))

    def layout(self, k: int, program: moderngl.Program) -> tuple:
        """The per-instance part of draw k's VAO, for the attributes `program` reads."""
        fmt, names = [], []
        for name, size, kind in (("in_model", 16, "f"), ("in_normal_matrix", 9, "f"), ("in_color", 3, "f"),
                                 ("in_first_face", 1, "i")):
            if name in program:
                fmt.append(f"{size}{kind}")
                names.append(name)
            else:
                fmt.append(f"{size}x4")  # skipped: the program does not read it
        return (self.buffers[k], " ".join(fmt) + "/i", *names)

    def release(self) -> None:
        for buffer in self.buffers:
            buffer.release()
