"""Parameter declarations drive validation, --set parsing and JSON round trips."""

from __future__ import annotations

import json

import pytest

from viewer.errors import SettingsError
from viewer.params import specs
from viewer.scenes import SCENES
from viewer.settings import SHARED, Settings, fit_samples


def test_every_param_has_help_and_a_valid_default():
    for cls in [s.Params for s in SCENES.values()] + list(SHARED.values()):
        for spec in specs(cls):
            assert spec.help, f"{cls.__name__}.{spec.name} has no help text"
            assert spec.check(spec.default, spec.name) == spec.default


def test_override_parses_each_type():
    s = Settings.default("sphere")
    s = s.with_override("sphere.latitudes=6").with_override("sphere.normals=facet")
    s = s.with_override("display.strip_colors=true").with_override("display.wire_width=2.5")
    s = s.with_override("display.color=#ff8000")
    assert (s.params.latitudes, s.params.normals) == (6, "facet")
    assert s.display.strip_colors is True and s.display.wire_width == 2.5
    assert s.display.color == pytest.approx((1.0, 128 / 255, 0.0))


@pytest.mark.parametrize(
    "assignment, words",
    [
        ("sphere.latitude=6", ["unknown key", "latitudes", "longitudes"]),
        ("sphere.latitudes=0", ["sphere.latitudes", "[1, 256]"]),
        ("sphere.latitudes=six", ["sphere.latitudes", "integer"]),
        ("sphere.normals=smooth", ["exact, vertex, facet"]),
        ("display.wireframe=maybe", ["true or false"]),
        ("shapes.shape=cube", ["unknown section 'shapes'", "sphere, display, camera, render"]),
        ("latitudes=6", ["section.key=value"]),
        ("render.samples=3", ["0, 1, 2, 4, 8, 16"]),
    ],
)
def test_bad_override_names_key_and_what_is_valid(assignment, words):
    with pytest.raises(SettingsError) as err:
        Settings.default("sphere").with_override(assignment)
    for w in words:
        assert w in str(err.value)


def test_json_round_trip_is_exact(tmp_path):
    s = Settings.default("shapes").with_override("shapes.shape=icosphere").with_override("camera.azimuth=-12.5")
    path = tmp_path / "s.json"
    s.save(path)
    assert Settings.load(path) == s
    assert json.loads(path.read_text())["shapes"]["shape"] == "icosphere"


def test_partial_json_keeps_defaults(tmp_path):
    path = tmp_path / "p.json"
    path.write_text('{"scene": "sphere", "sphere": {"latitudes": 3}}')
    s = Settings.load(path)
    assert s.params.latitudes == 3 and s.params.longitudes == Settings.default("sphere").params.longitudes


@pytest.mark.parametrize(
    "text, words",
    [
        ('{"scene": "sphere", "sphere": {"latitudes": 999}}', ["sphere.latitudes", "[1, 256]"]),
        ('{"scene": "sphere", "sphere": {"latitudes": true}}', ["sphere.latitudes"]),
        ('{"scene": "sphere", "colour": {}}', ["unknown key 'colour'", "display"]),
        ('{"scene": "teacup"}', ["unknown scene 'teacup'", "shapes, sphere"]),
        ('{"sphere": {}}', ["missing 'scene'"]),
        ('{"scene": "sphere",\n "sphere": {,}}', [":2:", "not valid JSON"]),
    ],
)
def test_bad_json_names_file_key_and_valid_values(tmp_path, text, words):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(SettingsError) as err:
        Settings.load(path)
    assert str(path) in str(err.value)
    for w in words:
        assert w in str(err.value)


def test_presets_are_settings_by_name():
    s = Settings.preset("sphere", "list")
    assert s.params.layout == "list" and s.params.latitudes == 8 and s.display.strip_colors
    with pytest.raises(SettingsError, match="no preset 'nope'; valid presets: strips, list"):
        Settings.preset("sphere", "nope")


@pytest.mark.parametrize("asked, top, used", [(16, 4, 4), (8, 6, 4), (4, 4, 4), (2, 1, 1), (16, 32, 16), (0, 1, 0)])
def test_samples_are_fitted_to_the_context(asked, top, used):
    s = Settings.default("sphere").with_values("render", samples=asked)
    fitted, note = fit_samples(s, top)
    assert fitted.render.samples == used
    assert (note is None) == (asked == used)
    if note:
        assert note == f"render.samples={asked} is more than this GL context allows ({top}); drawing with {used}"
    assert fit_samples(s, None) == (s, None)


def test_an_unwritable_settings_file_is_a_settings_error(tmp_path):
    with pytest.raises(SettingsError, match="cannot write"):
        Settings.default("sphere").save(tmp_path / "missing" / "s.json")
