# The hand's laser-slit range sensor as in the paper (SENSOR.md): 512 x 440 px,
# 55 x 46 degree view, visible barrel distortion, laser 100 mm below, tilted 20 degrees.
camera:
  image_size: [512, 440]
  camera_matrix: [[491.6, 0.0, 255.5], [0.0, 515.8, 219.5], [0.0, 0.0, 1.0]]
  dist_coeffs: [-0.18, 0.05, 0.0005, -0.0003, 0.0]
laser:
  baseline_m: 0.10
  tilt_deg: 20.0
  threshold: 200
