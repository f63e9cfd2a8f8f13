"""A scene's lesson: what it shows, how the method works, the key formula, the course's questions
and a guided tour of its presets, read from one Markdown file per scene (viewer/lessons/NAME.md).

A scene may also have one lesson per value of the parameter that picks its method (the topic:
`subdivision.scheme`, `simplify.method`, …), in viewer/lessons/NAME/VALUE.md; the panel shows the
scene's lesson followed by the current method's, so the formula on screen is the one drawn.

The file format is plain Markdown with three reserved second-level headings, so a teacher can
edit the text without knowing the code:

    # Title
    Paragraphs (Markdown; formulas as Unicode text, set off as "> " quotes).
    ## Questions
    ### The question, as the course asks it?
    setup: PRESET                 (a preset of the scene, or "current")
    set: section.key=value, …     (optional: --set assignments on top; a value may hold commas)
    The answer (Markdown), revealed on the second click.
    ## Tour
    - PRESET: one-line caption    (the presets in teaching order; the gallery's captions)

The parsing is strict: a malformed question or tour line is an error naming the file and the line.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from viewer.errors import TesseraError

LESSONS = Path(__file__).parent / "lessons"

# The parameter whose value picks a scene's method, and so the method's own lesson file.
TOPICS = {
    "curve": "kind", "subdivision": "scheme", "terrain": "algorithm", "simplify": "method",
    "smooth": "method", "deform": "method", "sampling": "method",
}
QUESTIONS, TOUR = "## Questions", "## Tour"


class LessonError(TesseraError):
    """A lesson file that does not follow the format (a bug in shipped text, or a teacher's edit)."""


@dataclass(frozen=True)
class Question:
    text: str
    preset: str  # "current": the scene as it is
    assignments: tuple[str, ...]  # `section.key=value`, applied after the preset
    answer: str  # Markdown
    line: int  # where it starts in its file (errors name it)


@dataclass(frozen=True)
class TourStep:
    preset: str
    caption: str
    line: int


@dataclass(frozen=True)
class Lesson:
    path: Path
    title: str
    body: str  # Markdown, the title included
    questions: tuple[Question, ...] = ()
    tour: tuple[TourStep, ...] = ()

    def caption(self, preset: str) -> str | None:
        return next((s.caption for s in self.tour if s.preset == preset), None)


def lesson_path(scene: str, topic_value: str | None = None) -> Path:
    return LESSONS / scene / f"{topic_value}.md" if topic_value else LESSONS / f"{scene}.md"


def load(path: Path) -> Lesson:
    """The lesson in `path`, read again only when the file changes: the panel asks every frame,
    and a teacher editing the text sees the edit (or its error) in the running window, within
    RECHECK_S (the file's time is looked at no more often: a stat a lesson a frame was a tenth
    of the panel's time)."""
    stamp = _stamp(path)
    if isinstance(stamp, OSError):
        raise LessonError(f"{path}: cannot read the lesson ({stamp.strerror or stamp})") from None
    return _load(path, stamp)


RECHECK_S = 0.25
_clock = time.monotonic  # (tests move it on)
_STAMPS: dict[Path, tuple[float, object]] = {}  # path -> (when looked at, its mtime or the OSError)


def _stamp(path: Path):
    now = _clock()
    hit = _STAMPS.get(path)
    if hit is None or now - hit[0] >= RECHECK_S:
        try:
            stamp = path.stat().st_mtime_ns
        except OSError as exc:
            stamp = exc
        if len(_STAMPS) > 256:
            _STAMPS.clear()
        hit = _STAMPS[path] = (now, stamp)
    return hit[1]


def _exists(path: Path) -> bool:
    return not isinstance(_stamp(path), OSError)


@lru_cache(maxsize=128)
def _load(path: Path, stamp: int) -> Lesson:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise LessonError(f"{path}: cannot read the lesson ({getattr(exc, 'strerror', None) or exc})") from None
    return parse(text, path)


def scene_lesson(scene: str) -> Lesson | None:
    path = lesson_path(scene)
    return load(path) if _exists(path) else None


def topic_lesson(scene: str, params) -> Lesson | None:
    """The lesson of the method `params` picks (e.g. Loop's for subdivision.scheme=loop), if any."""
    key = TOPICS.get(scene)
    if key is None or not hasattr(params, key):
        return None
    path = lesson_path(scene, str(getattr(params, key)))
    return load(path) if _exists(path) else None


def lessons_for(scene: str, params) -> tuple[Lesson, ...]:
    return tuple(x for x in (scene_lesson(scene), topic_lesson(scene, params)) if x is not None)


def parse(text: str, path: Path = Path("<lesson>")) -> Lesson:
    lines = text.splitlines()
    if not lines or not lines[0].startswith("# "):
        raise LessonError(f"{path}:1: a lesson starts with its title, '# Title'")
    title = lines[0][2:].strip()
    sections = _split(lines, path)
    body = "\n".join(lines[:sections.get(QUESTIONS, sections.get(TOUR, len(lines)))]).strip() + "\n"
    questions = _questions(lines, sections, path)
    tour = _tour(lines, sections, path)
    return Lesson(path, title, body, questions, tour)


def _split(lines: list[str], path: Path) -> dict[str, int]:
    """The line numbers (0-based) of the reserved headings; they come once each, questions first."""
    found: dict[str, int] = {}
    for i, line in enumerate(lines):
        if line.startswith("## "):
            heading = line.rstrip()
            if heading not in (QUESTIONS, TOUR):
                continue  # an ordinary subheading of the body
            if heading in found:
                raise LessonError(f"{path}:{i + 1}: '{heading}' comes twice")
            found[heading] = i
    if QUESTIONS in found and TOUR in found and found[TOUR] < found[QUESTIONS]:
        raise LessonError(f"{path}:{found[TOUR] + 1}: '{TOUR}' comes after '{QUESTIONS}'")
    return found


def _section_lines(lines, sections, heading):
    if heading not in sections:
        return []
    start = sections[heading] + 1
    ends = [i for i in sections.values() if i > sections[heading]]
    return [(i, lines[i]) for i in range(start, min(ends, default=len(lines)))]


def _questions(lines, sections, path) -> tuple[Question, ...]:
    out: list[Question] = []
    current: dict | None = None
    for i, line in _section_lines(lines, sections, QUESTIONS):
        if line.startswith("### "):
            if current:
                out.append(_question(current, path))
            current = {"text": line[4:].strip(), "line": i + 1, "preset": None, "set": (), "answer": []}
        elif current is None:
            if line.strip():
                raise LessonError(f"{path}:{i + 1}: under '{QUESTIONS}' each question starts with '### '")
        elif not current["answer"] and line.startswith("setup:"):
            current["preset"] = line[len("setup:"):].strip()
        elif not current["answer"] and line.startswith("set:"):
            # commas separate assignments only before the next `section.key=`: a value may hold
            # commas itself (a lattice's 4,4,4, a list of joints)
            current["set"] = tuple(a.strip() for a in _ASSIGNMENTS.split(line[len("set:"):]) if a.strip())
        else:
            current["answer"].append(line)
    if current:
        out.append(_question(current, path))
    return tuple(out)


def _question(q: dict, path: Path) -> Question:
    if not q["preset"]:
        raise LessonError(f"{path}:{q['line']}: question {q['text']!r} has no 'setup: PRESET' line "
                          "(a preset of the scene, or 'current')")
    answer = "\n".join(q["answer"]).strip()
    if not answer:
        raise LessonError(f"{path}:{q['line']}: question {q['text']!r} has no answer")
    return Question(q["text"], q["preset"], q["set"], answer + "\n", q["line"])


_ASSIGNMENTS = re.compile(r",\s*(?=[a-z][a-z0-9_]*\.[a-z][a-z0-9_]*\s*=)")
_STEP = re.compile(r"^- `?([A-Za-z0-9_.-]+)`?\s*:\s*(.+)$")


def _tour(lines, sections, path) -> tuple[TourStep, ...]:
    steps = []
    for i, line in _section_lines(lines, sections, TOUR):
        if not line.strip():
            continue
        m = _STEP.match(line.strip())
        if not m:
            raise LessonError(f"{path}:{i + 1}: a tour line is '- PRESET: caption', not {line.strip()[:60]!r}")
        steps.append(TourStep(m.group(1), m.group(2).strip(), i + 1))
    return tuple(steps)


def plain_text(markdown: str) -> str:
    """The Markdown as terminal text: emphasis marks and backquotes dropped, headings underlined."""
    out = []
    for line in markdown.splitlines():
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
            out += [heading, ("=" if line.startswith("# ") else "-") * len(heading)]
            continue
        line = re.sub(r"\*\*(.+?)\*\*|__(.+?)__", lambda m: m.group(1) or m.group(2), line)
        line = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?!\w)", r"\1", line)
        line = line.replace("`", "")
        line = re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r"\1 (\2)", line)
        out.append("    " + line[1:].lstrip() if line.startswith(">") else line)
    return "\n".join(out)
