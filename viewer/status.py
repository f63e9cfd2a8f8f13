"""What the window's panel shows besides the settings (GL-free): the status of the mesh on screen
(stats, errors, notes, build progress, recent files), the picking state, and the frame time."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from viewer.tour import Tour


@dataclass
class Inspect:
    """Picking in the window: on or off (P), what it picks, and the element under the pointer
    (hover) and the one clicked (selected): selection.Pick records of the mesh on screen."""

    on: bool = False
    kind: str = "face"
    hover: object | None = None
    selected: object | None = None

    def clear(self) -> None:
        self.hover = self.selected = None


@dataclass
class Status:
    """What the panel shows besides the settings."""

    stats: dict = field(default_factory=dict)
    frame_ms: float = 0.0
    renderer: str = ""
    error: str | None = None
    note: str | None = None  # a setting the context cannot honour as asked, and what is used instead
    screenshot: str | None = None
    building: str | None = None  # a scene build in progress on the worker thread
    recent_files: list[str] = field(default_factory=list)  # opened and built, most recent first
    inspect: Inspect = field(default_factory=Inspect)
    quantities: tuple[str, ...] = ()  # what display.quantity can name for the mesh on screen
    colored: bool = False  # the mesh on screen is coloured by a quantity (its scene's own, or display.quantity)
    chart: Any = None  # the scene's chart (viewer/chart.py), which the panel also plots (ImPlot)
    tree: dict | None = None  # the scene's tree of named parts (the scene graph's nodes), if it has one
    tour: Tour = field(default_factory=Tour)  # the guided tour's step on screen (n / p)


class FrameClock:
    """The frame time the panel shows: that of the last frame that really rendered the view.
    A frame that only re-shows the cached still image (progressive.py) costs next to nothing and
    says nothing about the scene, so it leaves the time as it was; the refined (MSAA) render of
    the still image counts as it is, the single-sampled frames while the view moves smoothed."""

    SHOW_EVERY_S = 0.25  # with `now`: the time shown changes 4 times a second (a panel that
    # changes every frame is drawn every frame, not copied: viewer/panel_cache.py)

    def __init__(self) -> None:
        self.ms = 0.0
        self._shown, self._shown_at = 0.0, -1e9

    def tick(self, dt_s: float, rendered: str, now: float | None = None) -> float:
        """`dt_s`: the time since the last frame began, spent on that frame, whose view pass was
        `rendered` ("fast", "refine", "cached" or "" when nothing was drawn); `now` (seconds):
        return the time to show, updated at most every SHOW_EVERY_S (a refine at once)."""
        ms = dt_s * 1e3
        if rendered == "refine" or (rendered == "fast" and self.ms == 0):
            self.ms = ms
        elif rendered == "fast":
            self.ms = 0.9 * self.ms + 0.1 * ms
        if now is None:
            return self.ms
        if rendered == "refine" or now - self._shown_at >= self.SHOW_EVERY_S:
            self._shown, self._shown_at = self.ms, now
        return self._shown
