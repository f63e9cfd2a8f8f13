"""Scene builds for the window: on a worker thread, cached on the GPU, one at a time.

Scene geometry is pure numpy, and numpy lets go of the GIL in its big loops, so a build runs on
a worker thread while frames keep coming; the GPU upload (GpuMesh) stays on the GL thread. A
frame waits SYNC_BUILD_S for a build, so quick ones show at once and a slow one (a high
subdivision level) finishes in the background with its progress and elapsed time in `status`
("building subdivision: level 3 of 5 ... 2.1 s"), from what the scene reports on its way
(`viewer.scenes.base.report_progress`), and the fraction done in `progress`.

Each build runs on its own daemon thread, not a pool's: a build stuck in a read that never ends
(a FIFO, a dead network share) must not keep the window from closing, and a pool's workers are
joined when the interpreter exits.
"""

from __future__ import annotations

import sys
import threading
import time
import traceback
from collections import OrderedDict
from concurrent.futures import Future
from concurrent.futures import TimeoutError as FutureTimeout
from dataclasses import dataclass

import moderngl

from viewer.errors import TesseraError
from viewer.gpu import GpuMesh
from viewer.scenes import get_scene
from viewer.scenes.base import progress_to

MESH_CACHE = 8  # built scenes kept on the GPU, so toggling back and forth is instant
SYNC_BUILD_S = 0.03  # a frame waits this long for a build before letting it finish in the background


class BuildFailed(Exception):
    """A scene could not be built; the message is the one to show."""


@dataclass
class _Job:
    key: tuple
    future: Future
    started: float
    done: tuple[int, int, str] | None = None  # (done, total, unit) as the build last reported it

    def report(self, done: int, total: int, unit: str) -> None:
        self.done = (done, total, unit)  # one attribute store: the GL thread reads it whole

    def status(self) -> str:
        elapsed = f"{time.perf_counter() - self.started:.1f} s"
        if self.done is None:
            return f"building {self.key[0]} ... {elapsed}"
        done, total, unit = self.done
        step = f"{unit} {done + 1} of {total}" if done < total else f"{total} {unit}s done, finishing"
        return f"building {self.key[0]}: {step} ... {elapsed}"

    def fraction(self) -> float | None:
        if self.done is None or self.done[1] <= 0:
            return None
        return min(max(self.done[0] / self.done[1], 0.0), 1.0)


def _build(key: tuple):
    """Scene geometry for (scene name, params): pure numpy, safe on the worker thread."""
    return get_scene(key[0])().build(key[1])


def submit(key: tuple, report=None) -> Future:
    """_build(key) on a daemon thread of its own; its result or exception in the future, its
    report_progress calls to report(done, total, unit)."""
    future: Future = Future()

    def work():
        if not future.set_running_or_notify_cancel():
            return
        try:
            with progress_to(report):
                result = _build(key)
            future.set_result(result)
        except BaseException as exc:  # handed to the GL thread, which reports it
            future.set_exception(exc)

    threading.Thread(target=work, name="tessera-build", daemon=True).start()
    return future


class SceneBuilder:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._meshes: OrderedDict[tuple, GpuMesh] = OrderedDict()
        self._job: _Job | None = None
        self.status: str | None = None  # "building <scene>: level 3 of 5 ... 1.2 s" while a build is pending
        self.progress: float | None = None  # the pending build's fraction done, where it reports one

    @property
    def pending(self) -> bool:
        return self._job is not None

    def cached(self, key: tuple) -> bool:
        return key in self._meshes

    def mesh(self, key: tuple, keep: GpuMesh | None = None) -> GpuMesh | None:
        """The GpuMesh of (scene, params): cached, or built now; None while it is still building.
        Raises BuildFailed with a message for the panel. `keep` is never evicted (it is on screen)."""
        mesh = self._meshes.get(key)
        if mesh is not None:
            self._meshes.move_to_end(key)
            return mesh
        job = self._job
        if job is None or job.key != key:
            if job is not None and not job.future.done():
                return None  # one build at a time: this one starts when that one is done
            job = self._job = _Job(key, Future(), time.perf_counter())
            job.future = submit(key, job.report)
        try:
            geometry = job.future.result(timeout=SYNC_BUILD_S)
        except FutureTimeout:
            self.status, self.progress = job.status(), job.fraction()
            return None
        except TesseraError as exc:
            self._done()
            raise BuildFailed(str(exc)) from None
        except Exception as exc:  # a bug must not take the window down
            self._done()
            traceback.print_exception(exc, file=sys.stderr)
            raise BuildFailed(f"internal error building {key[0]!r}: {type(exc).__name__}: {exc} "
                              "(a bug: the traceback is on stderr)") from None
        self._done()
        mesh = self._meshes[key] = GpuMesh(self.ctx, geometry)
        while len(self._meshes) > MESH_CACHE:
            _, old = self._meshes.popitem(last=False)
            if old is not keep:
                old.release()
        return mesh

    def _done(self) -> None:
        self._job, self.status, self.progress = None, None, None

    def release(self) -> None:
        """The GPU meshes; a build still running is left to finish (or not) on its own thread:
        it touches no GL and its result is dropped."""
        self._job = None
        for mesh in self._meshes.values():
            mesh.release()
        self._meshes.clear()
