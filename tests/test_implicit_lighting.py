"""The raymarch view's lighting and silhouettes (shaders/raymarch.glsl): soft shadows land where
an analytic ray cast says the key light is blocked, shadows and ambient occlusion only ever dim,
occlusion darkens a crease more than open ground, and the silhouettes' coverage on a
multisampled target comes closer to a 4×4 supersampled picture than single sampling does."""

from __future__ import annotations

import json

import numpy as np
import pytest

from raycast import pixel_rays
from viewer.renderer import Renderer
from viewer.settings import Settings

SIZE = 192
KEY_DIR = np.array([-0.6, 0.7, 0.6]) / np.linalg.norm([-0.6, 0.7, 0.6])  # lighting.glsl's, view space
GROUND_TOP, GROUND_HALF = -0.5, 1.4
CENTRE, RADIUS = np.array([0.0, 0.0, 0.15]), 0.35  # the viewer's world is z-up (viewer/camera.py)
SCENE = {"type": "union", "children": [
    {"type": "translate", "offset": [0.0, 0.0, GROUND_TOP - 0.1],
     "child": {"type": "box", "half": [GROUND_HALF, GROUND_HALF, 0.1]}},
    {"type": "translate", "offset": CENTRE.tolist(), "child": {"type": "sphere", "radius": RADIUS}}]}


def _settings(tree=SCENE, samples=0, size=SIZE, color=None, **values) -> Settings:
    s = Settings.default("implicit").with_values("implicit", tree=json.dumps(tree), **values)
    s = s.with_values("camera", elevation=40.0, azimuth=20.0)
    s = s.with_values("display", background="white", **({"color": color} if color else {}))
    return s.with_values("render", width=size, height=size, samples=samples)


def _luminance(image) -> np.ndarray:
    return image[..., :3].astype(np.float64).mean(axis=-1)


def _ground_pixels(offscreen, settings):
    """Per pixel: whether its ray meets the ground's top face before the sphere, and for those,
    the distance from the sphere's centre to the ray from that ground point toward the key
    light (the light is in view space, so in the world it is KEY_DIR through the view's rotation)."""
    mesh = offscreen.build(settings)
    try:
        view, proj = Renderer.matrices(mesh, settings.display, settings.camera, (0, 0, SIZE, SIZE))
    finally:
        mesh.release()
    o, d = pixel_rays(np.asarray(view, np.float64) @ np.asarray(proj, np.float64), SIZE, SIZE)
    t = (GROUND_TOP - o[:, 2]) / d[:, 2]
    g = o + t[:, None] * d
    on_ground = (t > 0) & (np.abs(g[:, 0]) < GROUND_HALF - 0.05) & (np.abs(g[:, 1]) < GROUND_HALF - 0.05)
    # not behind the sphere: the eye ray's closest approach to the centre is outside it
    u = np.clip(np.einsum("ij,ij->i", CENTRE - o, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    on_ground &= np.linalg.norm(o + u[:, None] * d - CENTRE, axis=1) > RADIUS + 0.02
    light = np.asarray(view, np.float64)[:3, :3] @ KEY_DIR  # row vectors: v_view = v_world @ V
    s = np.clip((CENTRE - g) @ light, 0, None)
    miss = np.linalg.norm(g + s[:, None] * light - CENTRE, axis=1)
    return on_ground.reshape(SIZE, SIZE), miss.reshape(SIZE, SIZE)


def test_shadows_fall_where_the_sphere_blocks_the_key_light(offscreen):
    plain, _ = offscreen.render(_settings(shadows=0.0, ao=0))
    lit, _ = offscreen.render(_settings(shadows=64.0, ao=0))
    ground, miss = _ground_pixels(offscreen, _settings())
    ratio = _luminance(lit) / np.maximum(_luminance(plain), 1.0)
    umbra = ground & (miss < RADIUS - 0.05)
    open_ground = ground & (miss > RADIUS + 0.15)
    assert umbra.sum() > 150 and open_ground.sum() > 2000, (umbra.sum(), open_ground.sum())
    assert np.median(ratio[umbra]) < 0.75  # the key light gone: a clear shadow
    assert np.percentile(ratio[open_ground], 2) > 0.97  # and none where nothing is in the way


@pytest.mark.parametrize("values", [{"shadows": 8.0, "ao": 0}, {"shadows": 0.0, "ao": 8}, {}])
def test_shadows_and_occlusion_only_dim(offscreen, values):
    # the sphere resting on the ground: a shadow and a crease
    tree = {"type": "union", "children": [SCENE["children"][0], {
        "type": "translate", "offset": [0.0, 0.0, GROUND_TOP + RADIUS - 0.05], "child": SCENE["children"][1]["child"]}]}
    plain, _ = offscreen.render(_settings(tree, shadows=0.0, ao=0))
    lit, _ = offscreen.render(_settings(tree, **values))
    surface = _luminance(plain) < 250
    difference = _luminance(lit)[surface] - _luminance(plain)[surface]
    assert difference.max() <= 2.0  # rounding only
    assert (difference < -8).sum() > 100  # and something is darker


def test_occlusion_darkens_the_crease_more_than_open_ground(offscreen):
    """A box standing on the ground: the ground next to its foot is darker with ambient occlusion
    than without, relative to the ground far away."""
    tree = {"type": "union", "children": [SCENE["children"][0], {
        "type": "translate", "offset": [0.0, 0.0, GROUND_TOP + 0.3],
        "child": {"type": "box", "half": [0.3, 0.3, 0.3]}}]}
    plain, _ = offscreen.render(_settings(tree, shadows=0.0, ao=0))
    lit, _ = offscreen.render(_settings(tree, shadows=0.0, ao=8))
    ground, _ = _ground_pixels(offscreen, _settings(tree))
    mesh = offscreen.build(_settings(tree))
    try:
        view, proj = Renderer.matrices(mesh, _settings(tree).display, _settings(tree).camera, (0, 0, SIZE, SIZE))
    finally:
        mesh.release()
    o, d = pixel_rays(np.asarray(view, np.float64) @ np.asarray(proj, np.float64), SIZE, SIZE)
    g = o + ((GROUND_TOP - o[:, 2]) / d[:, 2])[:, None] * d
    gap = np.maximum(np.abs(g[:, 0]), np.abs(g[:, 1])).reshape(SIZE, SIZE) - 0.3  # distance outside the box's foot
    ratio = _luminance(lit) / np.maximum(_luminance(plain), 1.0)
    near, far = ground & (gap > 0.01) & (gap < 0.06), ground & (gap > 0.6)
    assert near.sum() > 50 and far.sum() > 500
    assert np.median(ratio[near]) < np.median(ratio[far]) - 0.05


def test_silhouettes_are_antialiased_on_a_multisampled_target(offscreen):
    """The sphere alone: its silhouette pixels with 4× MSAA against the mean of 4×4 single
    samples (a picture rendered at 4× the size, averaged down) — much closer than without."""
    tree, black = SCENE["children"][1], (0.0, 0.0, 0.0)  # black on white: luminance is 255 (1 − coverage)
    reference, _ = offscreen.render(_settings(tree, size=4 * SIZE, color=black, shadows=0.0, ao=0))
    reference = _luminance(reference).reshape(SIZE, 4, SIZE, 4).mean(axis=(1, 3))
    single, _ = offscreen.render(_settings(tree, color=black, shadows=0.0, ao=0))
    msaa, _ = offscreen.render(_settings(tree, samples=4, color=black, shadows=0.0, ao=0))
    # partly covered and beside the background (not the highlight's greys inside)
    open_around = np.zeros_like(reference, dtype=bool)
    background = reference > 235
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            open_around |= np.roll(np.roll(background, dy, axis=0), dx, axis=1)
    edge = (reference > 20) & (reference < 235) & open_around
    assert edge.sum() > 100
    err_single = np.abs(_luminance(single)[edge] - reference[edge]).mean()
    err_msaa = np.abs(_luminance(msaa)[edge] - reference[edge]).mean()
    print(f"silhouette error: MSAA {err_msaa:.1f}, single-sampled {err_single:.1f}")
    # both sides: a near miss covers its share, and a hit beside the silhouette its share too
    # (by a second ray half a pixel outward); what is left is mostly the 4 samples' quantization
    assert err_msaa < 0.5 * err_single, (err_msaa, err_single)
    # and the silhouette where it was, not grown outward (a coverage of a pixel's width instead
    # of half would grow it by 1/2 pixel a silhouette pixel; hits counted whole by about 1/5)
    grown = ((255 - _luminance(msaa)).sum() - (255 - reference).sum()) / 255
    print(f"grown by {grown / edge.sum():.3f} px a silhouette pixel")
    assert abs(grown) < 0.08 * edge.sum(), (grown, edge.sum())
    # and the inside is the same picture: coverage is only at the silhouette
    inside = (reference < 235) & ~open_around
    assert np.abs(_luminance(msaa)[inside] - _luminance(single)[inside]).max() <= 2.0


def test_the_shadowed_key_weight_is_lighting_glsl_s():
    """raymarch.glsl dims shade()'s key term by the shadow, restating only its weight: the two
    files must agree on it (and on the key light's direction this file's oracle uses)."""
    import re

    from viewer.resources import shader_source

    lighting, march = shader_source("lighting.glsl"), shader_source("raymarch.glsl")
    weight = re.search(r"const float KEY_WEIGHT = ([0-9.]+);", march).group(1)
    assert re.search(rf"\b{re.escape(weight)} \* key\b", lighting), weight
    assert "KEY_DIR = normalize(vec3(-0.6, 0.7, 0.6))" in lighting
