"""Rendered scenes against tests/golden/*.png (regenerate on purpose: pytest --update-golden)."""

from __future__ import annotations

import dataclasses

import pytest

from cases import CASES
from imagecompare import GOLDEN, check_golden, compare, load
from viewer.scenes import SCENES


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden(name, offscreen, update_golden):
    image, _ = offscreen.render(CASES[name].settings())
    check_golden(name, image, update_golden)


@pytest.mark.parametrize("name", sorted(CASES))
def test_twin_differs(name, offscreen):
    """The same case with one setting changed must fail the golden comparison."""
    case = CASES[name]
    path = GOLDEN / f"{name}.png"
    if not path.exists():
        pytest.fail(f"no golden {path}; run pytest --update-golden")
    twin, _ = offscreen.render(case.twin_settings())
    result = compare(twin, load(path))
    assert not result.matches, f"{name}: changing {case.twin} left the image within tolerance ({result.fraction:.2%})"


@pytest.mark.parametrize("name", sorted(CASES))
def test_case_is_a_preset_and_its_twin_changes_one_of_its_settings(name):
    case = CASES[name]
    assert case.preset in SCENES[case.scene].presets
    [(section, values)] = case.twin.items()
    [(key, value)] = values.items()
    golden, twin = case.settings(), case.twin_settings()
    assert getattr(golden.section(section), key) != value, f"{name}: the twin sets {section}.{key} to the preset's value"
    assert twin.section(section) == dataclasses.replace(golden.section(section), **{key: value})
