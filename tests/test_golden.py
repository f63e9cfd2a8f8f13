"""Rendered scenes against tests/golden/*.png (regenerate on purpose: pytest --update-golden)."""

from __future__ import annotations

import pytest

from cases import CASES
from conftest import GOLDEN
from imagecompare import compare, load, write_failure


def _check_golden(name, image, update):
    path = GOLDEN / f"{name}.png"
    if update:
        from viewer.offscreen import save_png

        save_png(image, path)
        return
    if not path.exists():
        paths = write_failure(name, image, None)
        pytest.fail(f"no golden {path}; rendered {paths[0]}; run pytest --update-golden and review the picture")
    expected = load(path)
    result = compare(image, expected)
    if not result.matches:
        paths = write_failure(name, image, expected)
        pytest.fail(f"{name}: {result.fraction:.2%} of pixels differ (max delta {result.max_delta}); "
                    f"see {', '.join(map(str, paths))}")


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden(name, offscreen, update_golden):
    image, _ = offscreen.render(CASES[name].settings())
    _check_golden(name, image, update_golden)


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
