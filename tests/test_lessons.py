"""The lessons (viewer/lessons/*.md): every scene has one, with questions whose setups build, a
tour through all its presets, references to settings that exist and glyphs the panel can draw."""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from PIL import ImageFont

from viewer.lesson import LESSONS, TOPICS, LessonError, lessons_for, load, parse, plain_text, scene_lesson
from viewer.params import specs
from viewer.resources import bundle_font
from viewer.scenes import SCENES
from viewer.settings import SHARED, Settings

ALL_FILES = sorted(LESSONS.rglob("*.md"))
SECTIONS = set(SCENES) | set(SHARED)
FILE_SUFFIXES = {"obj", "png", "json", "md", "glb", "gltf", "csv", "ply", "py", "glsl", "gif"}


def _setup(scene: str, question) -> Settings:
    settings = Settings.default(scene) if question.preset == "current" else Settings.preset(scene, question.preset)
    for assignment in question.assignments:
        settings = settings.with_override(assignment)
    return settings


@pytest.mark.parametrize("scene", list(SCENES))
def test_every_scene_has_a_lesson_with_a_question(scene):
    lesson = scene_lesson(scene)
    assert lesson is not None, f"no {LESSONS / (scene + '.md')}"
    assert lesson.questions, f"{lesson.path}: no '## Questions'"
    paragraphs = [p for p in lesson.body.split("\n\n")[1:] if p.strip() and not p.startswith(">")]
    assert 2 <= len(paragraphs), f"{lesson.path}: the issue asks for two to six paragraphs"


@pytest.mark.parametrize("scene", list(SCENES))
def test_the_tour_visits_every_preset_once(scene):
    lesson = scene_lesson(scene)
    steps = [s.preset for s in lesson.tour]
    assert sorted(steps) == sorted(SCENES[scene].presets), \
        f"{lesson.path}: the tour must list each preset once (missing {set(SCENES[scene].presets) - set(steps)}, " \
        f"unknown {set(steps) - set(SCENES[scene].presets)})"
    assert all(len(s.caption) <= 110 for s in lesson.tour), "a caption is one line under a tile"


def _questions():
    for scene in SCENES:
        if (lesson := scene_lesson(scene)) is not None:
            yield pytest.param(scene, lesson, id=scene)
        for extra in sorted((LESSONS / scene).glob("*.md")):
            yield pytest.param(scene, load(extra), id=f"{scene}/{extra.stem}")


@pytest.mark.parametrize("scene,lesson", list(_questions()))
def test_every_question_sets_up_a_scene_that_builds(scene, lesson):
    for q in lesson.questions:
        settings = _setup(scene, q)
        geometry = SCENES[scene]().build(settings.params)
        assert geometry is not None, f"{lesson.path}:{q.line}"


def unknown_settings(text: str) -> list[tuple[str, int]]:
    """(`section.key`, line) of every setting the text names that does not exist; a word before a
    dot counts as a section only when it is a scene's or a shared section's name (not sphere.obj)."""
    out = []
    for m in re.finditer(r"\b([a-z][a-z0-9_]*)\.([a-z][a-z0-9_]*)\b", text):
        section, name = m.groups()
        if section not in SECTIONS or name in FILE_SUFFIXES:
            continue
        cls = SCENES[section].Params if section in SCENES else SHARED[section]
        if name not in {s.name for s in specs(cls)}:
            out.append((f"{section}.{name}", text[:m.start()].count("\n") + 1))
    return sorted(set(out))


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: str(p.relative_to(LESSONS)))
def test_settings_the_text_mentions_exist(path):
    assert unknown_settings(path.read_text(encoding="utf-8")) == [], path


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: str(p.relative_to(LESSONS)))
def test_question_titles_have_no_markdown(path):
    """A question's title is a plain widget label (lesson_panel.py): markup there shows as is."""
    titles = [q.text for q in load(path).questions]
    assert not [t for t in titles if any(m in t for m in ("`", "**", "](", "*"))], path


def test_the_settings_check_can_fail():
    text = "Set `sphere.latitudes`, then sphere.nope and\n`display.wirefame`; sphere.obj is a file, bunny.x no section."
    assert unknown_settings(text) == [("display.wirefame", 2), ("sphere.nope", 1)]


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: str(p.relative_to(LESSONS)))
def test_topic_lessons_are_named_after_a_choice(path):
    if path.parent == LESSONS:
        assert path.stem in SCENES, f"{path}: not named after a scene"
        return
    scene = path.parent.name
    assert scene in TOPICS, f"{path}: {scene} has no topic parameter (viewer/lesson.py TOPICS)"
    key = TOPICS[scene]
    choices = next(s.choices for s in specs(SCENES[scene].Params) if s.name == key)
    assert path.stem in choices, f"{path}: {scene}.{key} has no choice {path.stem!r}"
    assert load(path).tour == (), f"{path}: the tour lives in the scene's own lesson"


@lru_cache(maxsize=None)
def _missing_glyph(font_path: str):
    font = ImageFont.truetype(font_path, 24)
    return font, np.asarray(font.getmask("\ue000"))


def _drawable(ch: str) -> bool:
    for name in ("Roboto/Roboto-Regular.ttf", "latex/latinmodern-math.otf"):  # the panel's fonts, merged
        font, notdef = _missing_glyph(bundle_font(name))
        mask = np.asarray(font.getmask(ch))
        if mask.shape != notdef.shape or not np.array_equal(mask, notdef):
            return True
    return False


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: str(p.relative_to(LESSONS)))
def test_every_character_has_a_glyph_in_the_panels_fonts(path):
    chars = sorted({c for c in path.read_text(encoding="utf-8") if ord(c) > 126})
    missing = [c for c in chars if not _drawable(c)]
    assert not missing, f"{path}: no glyph for {' '.join(f'{c} (U+{ord(c):04X})' for c in missing)}"


def test_the_glyph_check_can_fail():
    assert _drawable("β") and _drawable("∇") and not _drawable("\u2080")  # subscript zero: in neither font


def test_lessons_for_adds_the_current_methods_lesson():
    params = Settings.preset("subdivision", "icosahedron-loop").params
    found = lessons_for("subdivision", params)
    assert found[0].path.name == "subdivision.md"
    if (LESSONS / "subdivision" / "loop.md").is_file():
        assert found[1].path == LESSONS / "subdivision" / "loop.md"


# -- the format -----------------------------------------------------------------------------

GOOD = """# Title
One paragraph with `sphere.layout`.

> a = b

## Questions
### Why?
setup: strips
set: sphere.segments=8, display.wireframe=true, display.color=0.5,0.25,1
Because.

### Again?
setup: current
Still because.
## Tour
- strips: the first caption
- `list`: the second
"""


def test_parse_reads_questions_and_tour():
    lesson = parse(GOOD)
    assert lesson.title == "Title"
    assert "## Questions" not in lesson.body and "> a = b" in lesson.body
    assert [q.text for q in lesson.questions] == ["Why?", "Again?"]
    assert lesson.questions[0].assignments == ("sphere.segments=8", "display.wireframe=true", "display.color=0.5,0.25,1")
    assert lesson.questions[0].answer.strip() == "Because."
    assert [(s.preset, s.caption) for s in lesson.tour] == [("strips", "the first caption"), ("list", "the second")]
    assert lesson.caption("list") == "the second" and lesson.caption("facet") is None


@pytest.mark.parametrize("text,where", [
    ("no title\n", ":1:"),
    ("# T\n## Questions\n### Q?\nno setup line\n", ":3:"),
    ("# T\n## Questions\n### Q?\nsetup: strips\n", ":3:"),
    ("# T\n## Tour\n* strips caption\n", ":3:"),
    ("# T\n## Questions\nloose text\n", ":3:"),
    ("# T\n## Tour\n## Questions\n", ":2:"),
])
def test_a_malformed_lesson_names_file_and_line(text, where):
    with pytest.raises(LessonError, match=re.escape(f"x.md{where}")):
        parse(text, Path("x.md"))


def test_plain_text_drops_markup():
    text = plain_text("# Loop\n**bold** and *it* and `code`\n> β(n) = 3/8\n[link](http://x)")
    assert text.splitlines() == ["Loop", "====", "bold and it and code", "    β(n) = 3/8", "link (http://x)"]


def test_an_edited_lesson_is_read_again_and_a_broken_one_names_its_line(tmp_path, monkeypatch):
    import os

    from viewer import lesson

    now = [0.0]
    monkeypatch.setattr(lesson, "_clock", lambda: now[0])
    path = tmp_path / "x.md"
    path.write_text(GOOD, encoding="utf-8")
    assert load(path).title == "Title"
    path.write_text(GOOD.replace("# Title", "# Edited"), encoding="utf-8")
    os.utime(path, ns=(1, 10**18))  # a new modification time, whatever the clock's resolution
    now[0] += lesson.RECHECK_S / 2
    assert load(path).title == "Title"  # the file's time is looked at again only after RECHECK_S
    now[0] += lesson.RECHECK_S
    assert load(path).title == "Edited"
    now[0] += lesson.RECHECK_S
    path.write_text(GOOD.replace("setup: current\n", ""), encoding="utf-8")
    os.utime(path, ns=(1, 2 * 10**18))
    now[0] += lesson.RECHECK_S
    with pytest.raises(LessonError, match=r"x\.md:\d+: question 'Again\?' has no 'setup"):
        load(path)
