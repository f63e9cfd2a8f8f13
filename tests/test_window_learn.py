"""The Learn section and the guided tour in the real window under Xvfb (see window_learn_driver.py)."""

from __future__ import annotations

from xserver import driver_fixture


driven = driver_fixture("window_learn_driver.py", "window-learn")


def test_page_down_starts_the_tour_and_n_p_step_it(driven):
    _, r = driven
    assert r["learn_shown"]
    assert r["page_down_first_step"] and r["n_second_step"] and r["p_back_to_first"]
    assert r["n_left_normal_vectors"]  # while the tour is on, n steps instead of toggling
    assert r["caption_position"][0] == 1


def test_a_question_sets_up_its_scene_and_reveals_the_answer(driven):
    _, r = driven
    assert r["question_setup"]
    assert r["answer_panel_change"] > 0.01  # the answer's box in the panel
    assert r["answer_view_change"] < 0.001  # and nothing else: the scene stays as set up


def test_the_arrows_and_end_tour(driven):
    _, r = driven
    assert r["arrow_steps_on"]
    assert r["n_after_tour_toggles_normals"]


def test_the_caption_shows_over_the_view_while_touring(driven):
    _, r = driven
    assert r["caption_band_change"] > 0.02  # the caption's box at the bottom of the view, gone after "end tour"
    assert r["caption_rest_change"] < 0.001


def test_with_the_panel_hidden_the_tour_steps_and_its_caption_shows(driven):
    _, r = driven
    assert r["hidden_page_down_steps"]
    assert r["hidden_caption_band_change"] > 0.02  # the caption over the bottom of the full-width view
    assert r["hidden_caption_rest_change"] < 0.001
