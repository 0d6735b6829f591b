"""ekfslam.Slam from Python: poses, covariances, the consistency status, bad input."""

import numpy as np
import pytest

import ekfslam
from conftest import render_box_room


def run(camera, frames=5, **kwargs):
    slam = ekfslam.Slam(None, camera, **kwargs)
    results = []
    for k in range(frames):
        intensity, depth = render_box_room(0.02 * k, 0.02 * k)
        results.append(slam.process(0.1 * k, intensity, depth))
    return slam, results


def test_tracks_the_box_room(box_camera):
    slam, results = run(box_camera)
    last = results[-1]
    assert last.pose.shape == (4, 4)
    np.testing.assert_allclose(last.pose[3], [0, 0, 0, 1])
    np.testing.assert_allclose(last.pose[:3, 3], [0.08, 0.0, 0.08], atol=0.01)
    assert not any(r.odometry_failed for r in results)
    assert last.covariance.shape == (6, 6)
    np.testing.assert_allclose(last.covariance, last.covariance.T, atol=1e-15)
    assert np.linalg.eigvalsh(last.covariance).min() > 0
    assert last.map_size > 0
    assert last.consistency.reset_reason == "none"
    assert set(last.ms_per_stage) >= {"features", "matching"}
    features = slam.map()
    assert len(features) == last.map_size
    assert features[0].p_world.shape == (3,) and features[0].covariance.shape == (3, 3)


def test_same_seed_same_poses_and_methods_differ(box_camera):
    _, a = run(box_camera, seed=4)
    _, b = run(box_camera, seed=4)
    _, vro = run(box_camera, method="vro")
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x.pose, y.pose)
    assert vro[-1].map_size == 0


def test_sixteen_bit_range_is_scaled(box_camera):
    intensity, depth = render_box_room(0.0, 0.0)
    raw = np.round(depth * 1000).astype(np.uint16)  # millimetres, the default scale
    slam = ekfslam.Slam(None, box_camera)
    assert slam.process(0.0, intensity, raw).odometry_status == "first_frame"
    intensity, depth = render_box_room(0.02, 0.02)
    r = slam.process(0.1, intensity, np.round(depth * 1000).astype(np.uint16))
    np.testing.assert_allclose(r.pose[:3, 3], [0.02, 0.0, 0.02], atol=0.005)


def test_bad_input_raises_typed_errors(box_camera):
    intensity, depth = render_box_room(0.0, 0.0)
    slam = ekfslam.Slam(None, box_camera)
    with pytest.raises(ekfslam.InputError, match="not finite"):
        slam.process(float("nan"), intensity, depth)
    with pytest.raises(ekfslam.InputError, match="320x240"):
        slam.process(0.0, intensity[:, :-1], depth)
    with pytest.raises(ekfslam.InputError, match="intensity image: dtype"):
        slam.process(0.0, intensity.astype(np.int32), depth)
    with pytest.raises(ekfslam.InputError, match="2-D"):
        slam.process(0.0, np.dstack([intensity] * 3), depth)
    with pytest.raises(ekfslam.ConfigError, match="method"):
        ekfslam.Slam(None, box_camera, method="slam9000")
    assert slam.process(0.0, intensity, depth).odometry_status == "first_frame"


def test_yaml_config_is_read(box_camera, tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text("pipeline:\n  mounting_tilt_deg: 20\n")
    slam = ekfslam.Slam(str(config), box_camera)
    intensity, depth = render_box_room(0.0, 0.0)
    pose = slam.process(0.0, intensity, depth).pose
    assert np.isclose(np.degrees(np.arccos(pose[1, 1])), 20.0)
    config.write_text("ransac:\n  min_inlier: 8\n")
    with pytest.raises(ekfslam.ConfigError, match="min_inlier"):
        ekfslam.Slam(str(config), box_camera)
