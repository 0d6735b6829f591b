# The method exactly as published (SPEC.md; Ye & Zhao): every extension beyond the paper off.
#   ekfslam run DATASET --method ekf-fr --config config/paper.yaml --out OUT
# Only the keys whose defaults go beyond the paper are listed; every other default is the
# paper's value or SPEC.md's [choice] (`ekfslam config --dump --config config/paper.yaml`).
# What each extension does and what it measured: docs/method.md.
features:
  detection_max_width: 0   # detect at full resolution (default 320: SIFT on a downscaled image)
  min_keypoints: 0         # one detection pass (default: adaptive detection)
  intensity_range_compensation: none  # the amplitude as the sensor gives it (default auto)
vro:
  retry_ratio: 0           # no relaxed-ratio retry after a failed match
  guided_retry: false      # no guided (windowed) matching after a failed retry
  failure_motion: zero     # a failed step is zero motion (SPEC §8)
ekf:
  min_icms_for_update: 0   # SPEC §4.E literally: every ICM gated as an HII against the prior
  min_liis_for_update: 0   # ... also when the in-filter RANSAC finds no consensus
  odometry_check: false    # the NIS test alone decides a reset
  frame: world             # SPEC §3's world-frame state, not re-anchored
  estimate_pixel_sigma: false  # R with σ = 1 px (default: σ measured online from VRO)
  shared_odometry: ignore      # Q = VRO's covariance as it is (SPEC §4.B)
  map_descriptor: first        # a feature keeps the descriptor of its initialization (SPEC §4.B)
