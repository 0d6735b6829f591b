# Preset for SwissRanger SR4000 sequences (176x144 ToF). Only what a measurement supports
# differs from the defaults (`ekfslam config --dump --config config/sr4000.yaml`).
#
# vro.fit: anisotropic (default horn). Measured on the four real bursts of
# ../shared/data/sr4000_samples (Y1..Y4, 4 frames each, the camera nearly static, no
# ground truth), as the drift |end - start| of the estimate, mean over seeds 0..9:
#   ekfslam benchmark --data ../shared/data/sr4000_samples --methods vro,ekf,ekf-fr \
#     --runs 10 --jobs 1 --out OUT [--config THIS_FILE]
#                 Y1      Y2      Y3      Y4      mean
#   vro horn      0.163   0.027   0.195   0.050   0.109 m
#   vro aniso     0.111   0.015   0.130   0.017   0.068 m
#   ekf-fr horn   0.087   0.026   0.060   0.036   0.052 m
#   ekf-fr aniso  0.061   0.021   0.054   0.012   0.037 m
# (ekf = ekf-fr here: no resets in 3 steps.) Cost: vro 5.2-5.8 -> 6.9-8.1 ms CPU per frame;
# remeasured 2026-12-24 with the refit's end check (docs/method.md), same drift figures:
# vro 3.3-3.5 -> 5.3-6.7 ms (the old refit 4.8-6.1 in the same session).
# Three steps per burst only: a small sample, but every burst moved the same way.
vro:
  fit: anisotropic
