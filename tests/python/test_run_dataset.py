"""ekfslam.run_dataset: a whole dataset as `ekfslam run` runs it, and its progress callback."""

import struct
import zlib

import numpy as np
import pytest

import ekfslam
from conftest import F, HEIGHT, WIDTH, render_box_room

FRAMES = 8


def _write_png(path, image):
    """A greyscale PNG (8 or 16 bit) with the standard library only."""
    depth = 8 if image.dtype == np.uint8 else 16
    raw = image if depth == 8 else image.astype(">u2")
    rows = b"".join(b"\x00" + raw[y].tobytes() for y in range(image.shape[0]))

    def chunk(tag, data):
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", image.shape[1], image.shape[0], depth, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
                     + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


@pytest.fixture(scope="module")
def box_room_folder(tmp_path_factory):
    """The box room seen along a straight path, as a ToF folder (docs/formats.md)."""
    root = tmp_path_factory.mktemp("box_room")
    (root / "intensity").mkdir()
    (root / "range").mkdir()
    (root / "camera.yaml").write_text(
        f"width: {WIDTH}\nheight: {HEIGHT}\nfx: {F}\nfy: {F}\n"
        f"cx: {(WIDTH - 1) / 2}\ncy: {(HEIGHT - 1) / 2}\nrange_type: z\n")
    lines = ["# range_scale 5000", "# timestamp intensity range confidence"]
    for k in range(FRAMES):
        intensity, depth = render_box_room(0.02 * k, 0.02 * k)
        name = f"{k:06d}.png"
        _write_png(root / "intensity" / name, intensity)
        _write_png(root / "range" / name, np.round(depth * 5000).astype(np.uint16))
        lines.append(f"{0.1 * k} intensity/{name} range/{name} -")
    (root / "frames.txt").write_text("\n".join(lines) + "\n")
    return root


def test_runs_a_dataset_like_the_command_line(box_room_folder):
    run = ekfslam.run_dataset(str(box_room_folder), method="ekf-fr")
    assert run["method"] == "ekf-fr"
    assert run["frames"] == FRAMES and run["steps"] == FRAMES
    assert run["vro_failures"] == 0
    trajectory = run["trajectory"]
    assert trajectory.shape == (FRAMES, 8)
    np.testing.assert_allclose(trajectory[:, 0], 0.1 * np.arange(FRAMES))
    np.testing.assert_allclose(trajectory[-1, 1:4] - trajectory[0, 1:4],
                               [0.14, 0.0, 0.14], atol=0.01)
    part = ekfslam.run_dataset(str(box_room_folder), method="vro", frames=(2, 5))
    assert part["first_frame"] == 2 and part["frames"] == 3


def test_progress_is_called_monotonic_and_ends_at_the_total(box_room_folder):
    calls = []
    run = ekfslam.run_dataset(str(box_room_folder), progress=lambda done, total:
                              calls.append((done, total)))
    assert calls, "called at least once"
    assert all(total == FRAMES for _, total in calls)
    dones = [done for done, _ in calls]
    assert dones == sorted(dones) and len(set(dones)) == len(dones)
    assert dones[0] >= 1 and calls[-1] == (FRAMES, FRAMES)
    assert len(calls) <= FRAMES  # bounded: never more than once a frame
    # Every frame with no interval; the run itself is the same with or without a callback.
    every = []
    again = ekfslam.run_dataset(str(box_room_folder), progress_interval_s=0.0,
                                progress=lambda done, total: every.append(done))
    assert every == list(range(1, FRAMES + 1))
    quiet = ekfslam.run_dataset(str(box_room_folder))
    np.testing.assert_array_equal(run["trajectory"], quiet["trajectory"])
    np.testing.assert_array_equal(again["trajectory"], quiet["trajectory"])


def test_an_exception_in_the_callback_stops_the_run_and_propagates(box_room_folder):
    seen = []

    def stop_at_three(done, total):
        seen.append(done)
        if done >= 3:
            raise KeyboardInterrupt("enough")  # not an Exception: must pass through untouched

    with pytest.raises(KeyboardInterrupt, match="enough"):
        ekfslam.run_dataset(str(box_room_folder), progress=stop_at_three,
                            progress_interval_s=0.0)
    assert seen == [1, 2, 3]

    class Stop(Exception):
        pass

    def fail(done, total):
        raise Stop(f"at {done} of {total}")

    with pytest.raises(Stop, match="at 1 of 8"):
        ekfslam.run_dataset(str(box_room_folder), progress=fail)


def test_bad_arguments_are_named(box_room_folder):
    with pytest.raises(TypeError, match="progress"):
        ekfslam.run_dataset(str(box_room_folder), progress=3)
    with pytest.raises(ekfslam.ConfigError, match="progress_interval_s"):
        ekfslam.run_dataset(str(box_room_folder), progress_interval_s=-1.0)
    with pytest.raises(ekfslam.ConfigError, match="unknown method"):
        ekfslam.run_dataset(str(box_room_folder), method="orb-slam")
    with pytest.raises(ekfslam.ConfigError, match="the end must be after the start"):
        ekfslam.run_dataset(str(box_room_folder), frames=(4, 4))
    with pytest.raises(ekfslam.InputError):
        ekfslam.run_dataset(str(box_room_folder / "missing"))
