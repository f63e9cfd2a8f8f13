"""Which level of detail (detail.py's ladder) the moving view draws: chosen from measured frame
times so that a moving frame stays within the budget (GL-free; the window feeds it).

A feedback rule with memory, not a cost model: the window measures each moving frame (the time
from its start to the next frame's, so the panel, the swap and the rasterizer's threads are in
it) and records it against the rung it drew. When the median of the last few frames on a rung is
over budget, the next coarser rung that is ready is drawn; when a finer rung's own last times
were well within budget, or no slower than this one's (scaling up a fraction of the pixels can
cost what it saves), the finer one is drawn again, and a rung found no faster is skipped. The
times are remembered for the mesh on screen, so the next drag starts on the rung the last one
ended on instead of paying its slow frames again; they go stale after STALE_S (the camera may
have moved closer or away), and a rung with ample headroom then tries the finer one. With vsync
on, a frame that makes the budget measures the refresh period: over budget means over it by OVER.
"""

from __future__ import annotations

import statistics
from collections import deque

BUDGET_MS = 1000.0 / 60.0
OVER = 1.05  # a median this far over the budget steps coarser (vsync jitter stays under it)
FITS = 0.85  # a finer rung whose median was under this fraction of the budget is drawn again
NO_GAIN = 1.1  # a coarser rung must be this much faster than a finer one to be worth drawing
HEADROOM = 0.5  # a rung this far under the budget retries the finer one when its times are stale
SAMPLES = 3  # frames on a rung before it is judged (the first after a switch may upload a mesh)
STALE_S = 2.0


class FrameBudget:
    def __init__(self, budget_ms: float = BUDGET_MS):
        self.budget_ms = budget_ms
        self.key = None  # what the times are for (the mesh on screen)
        self.level = 0
        self._times: dict[int, deque] = {}
        self._when: dict[int, float] = {}  # when each rung was last measured

    def reset(self, key) -> None:
        """A new mesh on screen: its rungs are unmeasured, and it starts at full detail."""
        self.key, self.level = key, 0
        self._times.clear()
        self._when.clear()

    def record(self, level: int, ms: float, now: float) -> None:
        """A moving frame drawn on `level` took `ms`."""
        times = self._times.setdefault(level, deque(maxlen=SAMPLES))
        if self._when.get(level, now) < now - STALE_S:
            times.clear()  # from an earlier drag: the view may have changed since
        times.append(ms)
        self._when[level] = now

    def median(self, level: int) -> float | None:
        times = self._times.get(level)
        return statistics.median(times) if times else None

    def over_budget(self, level: int = 0) -> bool:
        """Whether `level` was measured over the budget (the window then builds the coarser rungs)."""
        m = self.median(level)
        return m is not None and m > self.budget_ms * OVER

    def choose(self, ready: list[bool], now: float) -> int:
        """The rung to draw this moving frame; `ready[i]`: rung i can be drawn now (its mesh is
        built). Rung 0, the full detail, is always ready."""
        level = min(self.level, len(ready) - 1)
        while level > 0 and not ready[level]:
            level -= 1
        times = self._times.get(level, ())
        if len(times) >= SAMPLES:
            m = statistics.median(times)
            known = {i: statistics.median(self._times[i]) for i in range(len(ready))
                     if ready[i] and self._times.get(i) and self._when.get(i, -1e9) >= now - STALE_S}
            # the finest rung measured to fit, or to cost no more than this one (then this one
            # saves nothing: fewer pixels to shade can cost as much as the scale-up adds)
            better = next((i for i in range(level) if i in known and (known[i] < self.budget_ms * FITS
                                                                       or known[i] <= m * NO_GAIN)), None)
            coarser = next((i for i in range(level + 1, len(ready))
                            if ready[i] and not (i in known and known[i] * NO_GAIN >= m)), None)
            finer = next((i for i in range(level - 1, -1, -1) if ready[i]), None)
            if better is not None:
                level = better
            elif m > self.budget_ms * OVER and coarser is not None:
                level = coarser
            elif finer is not None and finer not in known and m < self.budget_ms * HEADROOM:
                level = finer  # its times are stale (or it was not ready then): the view may be cheaper now
        self.level = level
        return level
