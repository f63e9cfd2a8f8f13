"""scenegraph.edits: the text form of hand-set local transforms (viewer/node_edits.py)."""

import itertools
import math

import numpy as np
import pytest

from viewer.errors import SettingsError
from viewer.node_edits import (NodeEdit, euler_quaternion, format_edits, parse_edits, quaternion_euler,
                               set_edit)


def test_parse_all_parts_and_uniform_scale():
    edits = parse_edits("lampArm: r=0,0,30;  WORLD/table1Trans: t=0.5,0,-1 s=2 ;")
    assert edits == [NodeEdit("lampArm", None, (0.0, 0.0, 30.0), None),
                     NodeEdit("WORLD/table1Trans", (0.5, 0.0, -1.0), None, (2.0, 2.0, 2.0))]


def test_format_round_trips():
    text = "a: t=1,2,3 r=10,20,30 s=1,2,3; b: s=0.5"
    assert parse_edits(format_edits(parse_edits(text))) == parse_edits(text)


def test_set_edit_replaces_the_node_entry_only():
    text = set_edit("a: t=1,2,3; b: s=2", "a", rotation=(0, 90, 0))
    edits = {e.node: e for e in parse_edits(text)}
    assert edits["a"] == NodeEdit("a", None, (0.0, 90.0, 0.0), None)
    assert edits["b"].scale == (2.0, 2.0, 2.0)


@pytest.mark.parametrize("text, words", [
    ("lamp r=1,2,3", "a colon"),
    (": t=1,2,3", "a colon"),
    ("lamp: q=1,2,3", "'q=1,2,3'"),
    ("lamp: t=1,2", "three finite numbers"),
    ("lamp: t=1,x,2", "numbers separated by commas"),
    ("lamp: t=1,nan,2", "three finite numbers"),
    ("lamp: s=0", "scale of 0"),
    ("lamp: t=1,2,3 t=0,0,0", "given twice"),
])
def test_bad_entries_name_the_entry_and_what_is_valid(text, words):
    with pytest.raises(SettingsError) as err:
        parse_edits("ok: s=1; " + text)
    message = str(err.value)
    assert "scenegraph.edits entry 2" in message and words in message


def _rotation(axis: int, degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def _quat_matrix(q) -> np.ndarray:
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize("angles", [(30, 0, 0), (0, -50, 0), (0, 0, 120), (10, 20, 30), (-170, 80, 45)])
def test_euler_is_x_then_y_then_z_about_fixed_axes(angles):
    expected = _rotation(2, angles[2]) @ _rotation(1, angles[1]) @ _rotation(0, angles[0])
    assert np.allclose(_quat_matrix(euler_quaternion(angles)), expected, atol=1e-12)


def test_quaternion_euler_inverts_euler_quaternion_away_from_gimbal_lock():
    for angles in itertools.product((-150, -20, 0, 35, 170), (-80, -10, 0, 45, 85), (-120, 0, 60)):
        back = quaternion_euler(euler_quaternion(angles))
        assert np.allclose(back, angles, atol=1e-9), (angles, back)
