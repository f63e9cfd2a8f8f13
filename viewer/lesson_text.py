"""`tessera scenes NAME --lesson`: a scene's lesson on the terminal — the text, each method's
lesson, the course's questions with the command that sets each one up and its answer, and the
tour's captions."""

from __future__ import annotations

import shlex
import shutil
import textwrap

from viewer.lesson import TOPICS, Lesson, Question, lesson_path, load, plain_text, scene_lesson
from viewer.params import specs
from viewer.scenes import SCENES


def setup_command(scene: str, q: Question) -> str:
    """The `tessera render` line that shows what the question's "show me" button shows."""
    words = ["tessera", "render", scene]
    if q.preset != "current":
        words += ["--preset", q.preset]
    for assignment in q.assignments:
        words += ["--set", assignment]
    return " ".join(shlex.quote(w) for w in words)


def topic_lessons(scene: str) -> list[tuple[str, Lesson]]:
    """Each method's lesson, in the order the parameter lists its choices."""
    key = TOPICS.get(scene)
    if key is None:
        return []
    choices = next(s.choices for s in specs(SCENES[scene].Params) if s.name == key)
    return [(c, load(lesson_path(scene, c))) for c in choices if lesson_path(scene, c).is_file()]


def wrap(text: str, indent: str = "") -> str:
    """Paragraph lines wrapped to the terminal (at most 100 columns); formula lines kept whole."""
    width = min(shutil.get_terminal_size((100, 24)).columns, 100) - 1
    out = []
    for line in text.splitlines():
        if not line.strip() or line.startswith("    ") or len(indent + line) <= width:
            out.append(indent + line if line else "")
        else:
            out.append(textwrap.fill(line, width, initial_indent=indent, subsequent_indent=indent))
    return "\n".join(out)


def lesson_text(scene: str) -> str:
    lesson = scene_lesson(scene)
    if lesson is None:
        return f"scene {scene!r} has no lesson yet"
    parts = [wrap(plain_text(lesson.body))]
    topics = topic_lessons(scene)
    for value, extra in topics:
        parts.append(f"[{scene}.{TOPICS[scene]}={value}]\n" + wrap(plain_text(extra.body)))
    questions = [q for x in (lesson, *(t for _, t in topics)) for q in x.questions]
    if questions:
        lines = ["Questions", "---------"]
        for number, q in enumerate(questions, 1):
            lines += [f"{number}. {q.text}", f"   try: {setup_command(scene, q)}", "   answer:"]
            lines.append(wrap(plain_text(q.answer), "     "))
            lines.append("")
        parts.append("\n".join(lines).rstrip())
    if lesson.tour:
        lines = ["Tour (in the window: Page Down / Page Up, or n / p once it is on)", "----"]
        lines += [f"{i:2d}. {s.preset}: {s.caption}" for i, s in enumerate(lesson.tour, 1)]
        parts.append("\n".join(lines))
    return "\n\n".join(parts) + "\n"


def print_lesson(scene: str) -> int:
    print(lesson_text(scene), end="")
    return 0
