"""ekfslam.read_dataset and ekfslam.evaluate, and the example script on recorded data."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ekfslam


def test_evaluate_finds_a_known_offset():
    t = np.arange(50) * 0.1
    gt = np.zeros((50, 8))
    gt[:, 0] = t
    gt[:, 1] = 0.1 * t  # along x at 0.1 m/s
    gt[:, 7] = 1.0
    est = gt.copy()
    est[:, 2] += 0.01 * np.sin(t)  # a wobble the alignment cannot remove
    metrics = ekfslam.evaluate(gt, est)
    assert metrics["pairs"] == 50
    assert 0.003 < metrics["ate_rmse_m"] < 0.01
    assert ekfslam.evaluate(gt, gt)["ate_rmse_m"] < 1e-9
    with pytest.raises(ekfslam.InputError):
        ekfslam.evaluate(gt[:2], gt[:2])


def test_read_dataset_and_run_it(seven_scenes):
    dataset = ekfslam.read_dataset(str(seven_scenes))
    assert len(dataset) > 10 and dataset.format == "tum"
    camera = dataset.camera
    frame = dataset[0]
    assert frame.intensity.shape == (camera.height, camera.width)
    assert frame.range.dtype == np.float32
    gt = dataset.ground_truth
    slam = ekfslam.Slam(None, camera, method="vro", T_world_cam0=dataset.initial_pose(0))
    rows = []
    for k, frame in enumerate(dataset):
        if k == 15:
            break
        r = slam.process(frame.timestamp, frame.intensity, frame.range, frame.confidence)
        rows.append(r.tum_row)
    metrics = ekfslam.evaluate(gt, np.array(rows))
    assert metrics["pairs"] == 15
    assert metrics["ate_rmse_m"] < 0.02


def test_example_script_runs(seven_scenes, tmp_path):
    script = pathlib.Path(os.environ["EKFSLAM_SOURCE_DIR"]) / "examples/python/run_dataset.py"
    out = subprocess.run(
        [sys.executable, str(script), str(seven_scenes), "--frames", "10", "--method", "vro",
         "--plot", str(tmp_path / "trajectory.png")],
        capture_output=True, text=True, check=True)
    assert "10 frames" in out.stdout and "ATE" in out.stdout

