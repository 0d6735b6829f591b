#!/usr/bin/env python3
"""Runs ekfslam on a dataset folder and plots the trajectory (with matplotlib, when it is
installed) over the ground truth.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/run_dataset.py DATASET \
        [--method ekf-fr] [--frames N] [--config FILE.yaml] [--plot trajectory.png]
"""

import argparse

import numpy as np

import ekfslam


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("--method", default="ekf-fr", choices=["vro", "ekf", "ekf-fr"])
    parser.add_argument("--frames", type=int, default=None)
    parser.add_argument("--config", default=None, help="YAML file as `ekfslam run --config`")
    parser.add_argument("--plot", default=None, help="PNG of the trajectory from above")
    args = parser.parse_args()

    dataset = ekfslam.read_dataset(args.dataset)
    slam = ekfslam.Slam(args.config, dataset.camera, method=args.method,
                        T_world_cam0=dataset.initial_pose(0))
    frames = len(dataset) if args.frames is None else min(args.frames, len(dataset))
    rows, resets = [], 0
    for index in range(frames):
        frame = dataset[index]
        result = slam.process(frame.timestamp, frame.intensity, frame.range, frame.confidence)
        rows.append(result.tum_row)
        resets += result.consistency.reset
    estimate = np.array(rows)
    print(f"{args.method}: {frames} frames, {resets} resets, "
          f"last position {np.round(estimate[-1, 1:4], 3).tolist()} m")

    truth = dataset.ground_truth
    if truth is not None:
        metrics = ekfslam.evaluate(truth, estimate)
        print(f"ATE {show(metrics['ate_rmse_m'], 'm')}, "
              f"RPE {show(metrics['rpe_trans_rmse_m_per_s'], 'm/s')}, "
              f"EPEN {show(metrics['epen_pct'], '%')}")
    if args.plot:
        plot(estimate, truth, args.method, args.plot)


def show(value, unit):
    """A metric with its unit; n/a when it is not defined (null: e.g. RPE over a run
    shorter than its 1 s interval)."""
    return "n/a" if value is None else f"{value:.4f} {unit}"


def plot(estimate, truth, label, path):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (apt-get install python3-matplotlib)")
        return
    figure, axes = plt.subplots()
    if truth is not None:
        span = (truth[:, 0] >= estimate[0, 0]) & (truth[:, 0] <= estimate[-1, 0])
        axes.plot(truth[span, 1], truth[span, 3], label="ground truth")
    axes.plot(estimate[:, 1], estimate[:, 3], label=label)
    axes.set_xlabel("x [m]")
    axes.set_ylabel("z [m]")
    axes.set_aspect("equal")
    axes.legend()
    figure.savefig(path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
