"""Shared fixtures: a synthetic box room rendered with numpy, the recorded data when present."""

import os
import pathlib

import numpy as np
import pytest

import ekfslam

WIDTH, HEIGHT, F = 320, 240, 280.0


def _albedo(a, b):
    waves = [(3.0, 1.0, 0.0), (-1.0, 4.0, 1.0), (6.0, -5.0, 2.0), (8.0, 7.0, 0.5),
             (-11.0, 6.0, 1.5), (4.0, 13.0, 2.5), (-17.0, -9.0, 0.7), (21.0, -12.0, 1.2)]
    s = sum(np.sin(wa * a + wb * b + wc) for wa, wb, wc in waves)
    return 0.5 + 0.5 * np.tanh(2.0 * s)


def render_box_room(x, z):
    """8-bit intensity and float32 z depth of a camera at (x, 0, z) looking along +z
    inside the box |x| <= 1.5, |y| <= 1, z <= 3 (the C++ tests' box room)."""
    u, v = np.meshgrid(np.arange(WIDTH), np.arange(HEIGHT))
    rx = (u - (WIDTH - 1) / 2) / F
    ry = (v - (HEIGHT - 1) / 2) / F
    origin = np.array([x, 0.0, z])
    depth = np.full((HEIGHT, WIDTH), np.inf)
    hit = np.zeros((HEIGHT, WIDTH), dtype=int)
    dirs = [rx, ry, np.ones_like(rx)]
    for axis, value in [(0, -1.5), (0, 1.5), (1, -1.0), (1, 1.0), (2, 3.0)]:
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (value - origin[axis]) / dirs[axis]
        better = (t > 0) & (t < depth)
        depth[better] = t[better]
        hit[better] = axis
    points = [origin[i] + depth * dirs[i] for i in range(3)]
    a = np.choose(hit, [points[1], points[2], points[0]])
    b = np.choose(hit, [points[2], points[0], points[1]])
    intensity = np.clip(20 + 215 * _albedo(a, b), 0, 255).astype(np.uint8)
    return intensity, depth.astype(np.float32)


@pytest.fixture
def box_camera():
    return ekfslam.Camera(WIDTH, HEIGHT, F, F, (WIDTH - 1) / 2, (HEIGHT - 1) / 2)


@pytest.fixture
def seven_scenes():
    root = pathlib.Path(os.environ.get("EKFSLAM_DATA_DIR", "")) / "7scenes_1000"
    if not root.is_dir():
        pytest.skip(f"{root} is absent")
    return root
