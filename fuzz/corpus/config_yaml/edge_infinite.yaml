point_noise:
  pixel_sigma_px: .inf
