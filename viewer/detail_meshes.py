"""The coarser meshes of the window's detail ladder (detail.py), built ahead in the background.

Built on a worker thread as the window's own scene builds are (viewer/builder.py; numpy lets go
of the GIL), one at a time, finest first, and uploaded on the GL thread in the first frame after
one is done: a frame never waits for them, and switching rungs while the view moves costs no
build. They are asked for once the full mesh is measured over the frame budget - in the
single-sampled frames drawn right after a build, or in the first frames of a drag - and kept
for the last few meshes shown (MESHES), so toggling between scenes keeps theirs.
"""

from __future__ import annotations

from collections import OrderedDict

import moderngl

from viewer.builder import submit  # one owner of the build threads (daemon, progress-free)
from viewer.gpu import GpuMesh

MESHES = 12  # coarse meshes kept on the GPU (a ladder has at most 3)


class DetailMeshes:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._meshes: OrderedDict[tuple, GpuMesh] = OrderedDict()
        self._queue: list[tuple] = []
        self._job = None  # (key, future) of the build running
        self.failed: set[tuple] = set()  # a coarser form that cannot be built: not asked for again

    def get(self, key: tuple) -> GpuMesh | None:
        """The mesh of (scene, params) if it is built; None otherwise (never waits)."""
        mesh = self._meshes.get(key)
        if mesh is not None:
            self._meshes.move_to_end(key)
        return mesh

    def want(self, keys: list[tuple]) -> None:
        """Build these (scene, params), finest first, unless built or building; replaces what
        was queued for another mesh."""
        running = self._job[0] if self._job else None
        self._queue = [k for k in keys if k not in self._meshes and k != running and k not in self.failed]

    def poll(self, keep=()) -> None:
        """Upload a finished build (on the GL thread) and start the next; call once per frame.
        `keep`: meshes on screen, never evicted."""
        if self._job is not None:
            key, future = self._job
            if not future.done():
                return
            self._job = None
            try:
                geometry = future.result()
            except Exception:  # the full build succeeded: a coarser one failing is not the user's error
                self.failed.add(key)
            else:
                self._meshes[key] = GpuMesh(self.ctx, geometry)
                self._evict(keep)
        if self._queue:
            key = self._queue.pop(0)
            self._job = (key, submit(key))

    @property
    def pending(self) -> bool:
        return self._job is not None or bool(self._queue)

    def _evict(self, keep) -> None:
        for key in list(self._meshes):
            if len(self._meshes) <= MESHES:
                break
            if self._meshes[key] not in keep:
                self._meshes.pop(key).release()

    def release(self) -> None:
        self._job, self._queue = None, []
        for mesh in self._meshes.values():
            mesh.release()
        self._meshes.clear()
