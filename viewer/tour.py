"""The guided tour: a scene's presets in the teaching order of its lesson (viewer/lessons/NAME.md,
`## Tour`), one caption each, stepped with n / p (or Page Down / Page Up, what presentation
remotes send) and the panel's arrows, so a teacher can present from the window.

The tour only chooses which preset comes next; applying it is the session's (a preset, as the
panel's preset combo applies it, so the camera stays where the teacher put it).
"""

from __future__ import annotations

from viewer.lesson import scene_lesson


class Tour:
    def __init__(self) -> None:
        self.active = False  # while on, n / p step the tour instead of their own toggles
        self._at: dict[str, int] = {}  # scene -> index of the step on screen (absent: not started)

    @staticmethod
    def steps(scene: str) -> tuple:
        lesson = scene_lesson(scene)
        return lesson.tour if lesson is not None else ()

    def step(self, scene: str, delta: int) -> str | None:
        """Move `delta` steps (+1 next, −1 previous; the first move starts at the first step) and
        return the preset to apply, or None when the scene has no tour. It stops at both ends
        rather than wrap, so a teacher overshooting by one click does not jump to the start."""
        steps = self.steps(scene)
        if not steps:
            return None
        self.active = True
        if scene not in self._at:
            index = 0 if delta >= 0 else len(steps) - 1
        else:
            index = min(max(self._at[scene] + delta, 0), len(steps) - 1)
        self._at[scene] = index
        return steps[index].preset

    def position(self, scene: str) -> tuple[int, int, str] | None:
        """(step number from 1, steps, caption) of the step on screen, or None before the first."""
        steps = self.steps(scene)
        if scene not in self._at or not steps:
            return None
        index = self._at[scene]
        return index + 1, len(steps), steps[index].caption

    def stop(self) -> None:
        self.active = False
