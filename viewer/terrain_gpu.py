"""The fractal terrain on the GPU: the patch buffer and uniforms of shaders/terrain_gpu.glsl, and
its draws (the picture, the pick pass).

The tile's (2^n + 1)^2 grid is cut into square patches of C = min(PATCH_CELLS, 2^n) cells; the
vertex buffer holds only their corners (4 per patch), in grid samples. The shaders evaluate the
heights from the CPU's lattice hash (geometry/terrain), so what the CPU needs per frame is a
handful of uniforms. The octave constants are made here, from the same functions the CPU
generator calls, so the two cannot drift apart.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from geometry.terrain import hash as lattice
from geometry.terrain import noise
from viewer.scenes.base import GpuTerrain

PATCH_CELLS = 32  # cells along a patch side; the highest tessellation level (GL allows 64)
# patches per draw call: Mesa's llvmpipe slows down many times on a draw that tessellates more
# than about 2^16 vertices (viewer/gpu.py, TESS_VERTEX_BUDGET); at full detail a patch is 33^2
PATCHES_PER_DRAW = 24
STAGES = ("vertex_shader", "tess_control_shader", "tess_evaluation_shader", "fragment_shader")
ALGORITHMS = {"fbm": 0, "ridged": 1}  # the point-wise generators: a shader evaluates them per vertex
MAX_OCTAVES = 16  # shaders/terrain_noise.glsl


def split_exact(c: float, pieces: int = 4, bits: int = 11) -> np.ndarray:
    """c as a sum of `pieces` float32 numbers of `bits` significant bits each (the rest dropped):
    the shader multiplies each by a grid index below 2^13 exactly (terrain_noise.glsl)."""
    out = np.zeros(pieces, dtype=np.float64)
    rest = float(c)
    for i in range(pieces):
        if rest == 0.0:
            break
        e = math.frexp(rest)[1]  # rest = m 2^e, 0.5 <= |m| < 1
        q = math.ldexp(round(math.ldexp(rest, bits - e)), e - bits)
        out[i], rest = q, rest - q
    return out.astype(np.float32)


def octave_uniforms(t: GpuTerrain) -> dict:
    """The shader's per-octave constants, as geometry/terrain/fractal.py computes them."""
    a = t.arguments
    octaves, lacunarity, frequency, seed = a["octaves"], a["lacunarity"], a["frequency"], a["seed"]
    if octaves > MAX_OCTAVES:
        raise ValueError(f"the GPU terrain takes at most {MAX_OCTAVES} octaves, got {octaves}")
    keys, scales, shifts = [], [], []
    amps = [lacunarity ** (-k * a["H"]) for k in range(octaves)]  # the scene always gives H
    if t.algorithm == "fbm":
        total = math.fsum(amps)
        weights = [amp / total for amp in amps]
    else:  # ridged: sum a_k signal_k mapped to [-1, 1] by 2 / (S sum a), S = max(offset, |offset - 1|)^2
        offset = a.get("offset", 1.0)
        scale = 2.0 / (max(offset, abs(offset - 1.0)) ** 2 * math.fsum(amps))
        weights = [amp * scale for amp in amps]
    seed_hash = lattice.pcg(np.uint32(seed))
    for k in range(octaves):
        with np.errstate(over="ignore"):  # lattice_hash's two inner calls, wrapping as uint32 does
            keys.append(int(lattice.pcg(np.uint32(lattice.stream_key(lattice.STREAM_GRADIENT, k)) + seed_hash)))
        f = frequency * lacunarity**k
        scales.append(split_exact(f * 2.0**-t.size_exp))
        shifts.append(noise.octave_shift(k))
    pad = MAX_OCTAVES - octaves
    u = {
        "u_octaves": octaves,
        "u_octave_key": np.array(keys + [0] * pad, dtype=np.uint32),
        "u_octave_scale": np.array(scales + [np.zeros(4, np.float32)] * pad, dtype=np.float32),
        "u_octave_shift": np.array(shifts + [(0.0, 0.0)] * pad, dtype=np.float32),
        "u_octave_weight": np.array(weights + [0.0] * pad, dtype=np.float32),
        "u_gradients": np.column_stack([noise.GRADIENTS_X, noise.GRADIENTS_Y]).astype(np.float32),
    }
    if t.algorithm == "ridged":
        u["u_ridge_offset"] = float(a.get("offset", 1.0))
        u["u_ridge_gain"] = float(a.get("gain", 2.0))
    return u


def grid_uniforms(t: GpuTerrain) -> dict:
    """Where the grid lies, and its scaling: the CPU path's numbers in float32."""
    last = 2**t.size_exp
    s = np.float32(t.extent / last)
    return {
        "u_cells": float(min(PATCH_CELLS, last)),
        "u_last": float(last),
        "u_sample_origin": (float(t.tile[0] * last), float(t.tile[1] * last)),
        "u_world_origin": (-t.extent / 2, -t.extent / 2),
        "u_spacing": float(s),
        "u_inv_spacing": float(np.float32(1.0) / s),
        "u_half_inv_spacing": float(np.float32(0.5) / s),
        "u_inv_peak": float(1.0 / t.peak),
        "u_height": float(t.height),
        "u_height_scale": float(t.height / t.peak),
        "u_height_bound": float(t.height) * 1.0001 + 1e-6,
    }


def patch_corners(size_exp: int) -> np.ndarray:
    """(P^2 * 4, 2) float32 grid samples of the patches' corners, (0,0) (1,0) (1,1) (0,1) each,
    patches row by row."""
    last = 2**size_exp
    c = min(PATCH_CELLS, last)
    starts = np.arange(0, last, c, dtype=np.float32)
    y, x = np.meshgrid(starts, starts, indexing="ij")
    corner = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32) * c
    return (np.stack([x.ravel(), y.ravel()], axis=1)[:, None, :] + corner[None]).reshape(-1, 2)


def program_defines(t: GpuTerrain, color_mode: int) -> dict:
    return {"ALGORITHM": ALGORITHMS[t.algorithm], "COLOR_MODE": color_mode}


def _set(prog: moderngl.Program, uniforms: dict) -> None:
    for name, value in uniforms.items():
        if name not in prog:
            continue  # the compiler drops what a stage does not use
        if isinstance(value, np.ndarray):
            prog[name].write(value.tobytes())
        else:
            prog[name].value = value


class TerrainBuffers:
    """A GpuTerrain on the GPU: its patch corners, and the uniforms every program of it takes."""

    def __init__(self, ctx: moderngl.Context, terrain: GpuTerrain):
        self.ctx, self.terrain = ctx, terrain
        self.corners = patch_corners(terrain.size_exp)
        self.n_patches = len(self.corners) // 4
        self.n_draws = -(-self.n_patches // PATCHES_PER_DRAW)
        self.vbo = ctx.buffer(self.corners.tobytes())
        self.uniforms = {**octave_uniforms(terrain), **grid_uniforms(terrain), **terrain.colors}
        self._vaos: dict[int, moderngl.VertexArray] = {}
        self._pick_program = None

    def draw(self, prog: moderngl.Program, view, proj, viewport, lod_pixels: float | None = None) -> None:
        """All patches with `prog` (a program of terrain_gpu.glsl), in draw calls of at most
        PATCHES_PER_DRAW patches; `lod_pixels` overrides the terrain's (the pick pass)."""
        lod = self.terrain.lod_pixels if lod_pixels is None else lod_pixels
        _set(prog, {**self.uniforms, "u_view": view.astype(np.float32), "u_proj": proj.astype(np.float32),
                    "u_viewport": (float(viewport[2]), float(viewport[3])), "u_lod_pixels": float(lod)})
        vao = self._vaos.get(prog.glo)
        if vao is None:
            vao = self._vaos[prog.glo] = self.ctx.vertex_array(prog, [(self.vbo, "2f", "in_corner")])
        self.ctx.patch_vertices = 4
        for first in range(0, self.n_patches, PATCHES_PER_DRAW):
            n = min(PATCHES_PER_DRAW, self.n_patches - first)
            if "u_first_patch" in prog:  # the tests' capture variant numbers patches across calls
                prog["u_first_patch"].value = first
            vao.render(moderngl.PATCHES, vertices=4 * n, first=4 * first)

    def draw_pick(self, view, proj, viewport) -> None:
        """The pick pass (viewer/picking.py, into its bound framebuffer): the CPU mesh's face under
        each pixel + 1 and the surface point, tessellated as the picture is."""
        if self._pick_program is None:
            from viewer.resources import program_sources

            defines = {**program_defines(self.terrain, 0), "PICK": 1}
            self._pick_program = self.ctx.program(**program_sources("terrain_gpu.glsl", defines, STAGES))
        self.draw(self._pick_program, view, proj, viewport)

    def release(self) -> None:
        if self._pick_program is not None:
            self._pick_program.release()
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        self.vbo.release()
