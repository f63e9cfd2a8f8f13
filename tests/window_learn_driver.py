"""Drives the Learn section and the guided tour in the real window under an X server (xdotool):
Page Down starts the tour, n / p step it while it is on, a question's button sets the scene up and
a second click reveals the answer, "end tour" gives N back to the normal vectors.

Run by tests/test_window_learn.py in its own process:
    python tests/window_learn_driver.py OUTDIR   (DISPLAY must be set)
Writes OUTDIR/results.json and the framebuffers it read as PNGs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from viewer.app import App, open_window  # noqa: E402
from viewer.lesson import scene_lesson  # noqa: E402
from viewer.settings import Settings  # noqa: E402
from window_driver_tools import changed_fraction, click, frames, grab, wait_for_build, xdo  # noqa: E402

OUT = Path(sys.argv[1])
results: dict = {}
window = open_window((1100, 700), vsync=False)
app = App(window, Settings.default("sphere"), OUT / "shots")
frames(app, 6)
wait_for_build(app)
steps = [s.preset for s in scene_lesson("sphere").tour]


def on_preset(name: str) -> bool:
    return app.session.settings.params == Settings.preset("sphere", name).params


results["learn_shown"] = "header:learn" in app.panel.item_rects and "question.sphere.0" in app.panel.item_rects
start = grab(app, OUT, "start")

xdo("key", "Next")  # Page Down
frames(app, 4)
wait_for_build(app)
results["page_down_first_step"] = on_preset(steps[0])
normals_before = app.session.settings.display.normal_vectors
xdo("key", "n")
frames(app, 4)
wait_for_build(app)
results["n_second_step"] = on_preset(steps[1])
results["n_left_normal_vectors"] = app.session.settings.display.normal_vectors == normals_before
xdo("key", "p")
frames(app, 4)
results["p_back_to_first"] = on_preset(steps[0])
results["caption_position"] = list(app.session.tour.position("sphere")[:2])

click(app, "question.sphere.1")  # "show me": the facet preset
wait_for_build(app)
results["question_setup"] = on_preset(scene_lesson("sphere").questions[1].preset)
asked = grab(app, OUT, "asked")
click(app, "question.sphere.1")  # "answer"
answered = grab(app, OUT, "answered")
x, _, w, _ = app.view_viewport()
results["answer_panel_change"] = changed_fraction(asked[:, :x], answered[:, :x])
results["answer_view_change"] = changed_fraction(asked[:, x:], answered[:, x:])

click(app, "tour.next")
wait_for_build(app)
results["arrow_steps_on"] = on_preset(steps[1])
end = next(k for k in app.panel.item_rects if k == "tour.end")
touring = grab(app, OUT, "touring")
click(app, end)
ended = grab(app, OUT, "ended")  # the same preset as "touring": only the caption over the view went
h = ended.shape[0]
results["caption_band_change"] = changed_fraction(touring[h - 70:, x:], ended[h - 70:, x:])
results["caption_rest_change"] = changed_fraction(touring[: h - 70, x:], ended[: h - 70, x:])
xdo("key", "n")
frames(app, 4)
results["n_after_tour_toggles_normals"] = app.session.settings.display.normal_vectors != normals_before

# presenting with the panel hidden (H): Page Down steps on, and the caption still shows over the view
xdo("key", "n")  # the normal vectors off again, as the tour's presets leave them
frames(app, 2)
xdo("key", "h")
frames(app, 4)
hidden = grab(app, OUT, "hidden")
xdo("key", "Next")
frames(app, 4)
wait_for_build(app)
results["hidden_page_down_steps"] = on_preset(steps[2])
presenting = grab(app, OUT, "presenting")
xdo("key", "p")  # back to the step "hidden" showed, with the tour on
frames(app, 4)
wait_for_build(app)
back = grab(app, OUT, "back")
results["hidden_caption_band_change"] = changed_fraction(hidden[h - 70:], back[h - 70:])
results["hidden_caption_rest_change"] = changed_fraction(hidden[: h - 70], back[: h - 70])
app.release()
(OUT / "results.json").write_text(json.dumps(results, indent=1))
