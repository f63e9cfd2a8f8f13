"""Rendered scenes against tests/golden/*.png (regenerate on purpose: pytest --update-golden)."""

from __future__ import annotations

import pytest

from cases import CASES
from imagecompare import GOLDEN, check_golden, compare, load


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
