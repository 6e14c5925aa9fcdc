suite: hard
description: >-
  The paper's conditions and more: packed rows (90-100 % full, neighbours flush with
  seams under 1 mm), targets anywhere on every board of every shelf including the books
  at the board's ends, camera noise and the perception package's randomised rendering,
  calibration errors (camera to hand 1 mm / 0.3 deg, joint offsets 0.2 deg, every shelf up
  to 5 mm off the map) and sensing latency.
sim:
  waver_mm: 5.0
  waver_rot_deg: 0.5
  fill: 1.0
  fill_min: 0.9
  thickness_min_mm: 8.0
  thickness_max_mm: 60.0
  lean_fraction: 0.2
  lean_max_deg: 20.0
  touching_fraction: 0.7
  gap_max_mm: 1.0
  neighbour_press_n: 3.0
  image_noise: 6.0
  render_variation: true
  camera_offset_mm: 1.0
  camera_rot_deg: 0.3
  joint_offset_deg: 0.2
  shelf_offset_mm: 5.0
  latency_ms: 60.0
targets:
  shelves: all
  boards: all
  end_margin_m: 0.0
  position_error_m: 0.15
  thickness_error_mm: 2.0
faults:
  share: 0.25
  kinds: [stack, neighbour, drop]
time:
  frame_cost_s: 1.0
  plan_cost_s: 0.2
