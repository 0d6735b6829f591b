ransac:
  min_inliers: 8.5
