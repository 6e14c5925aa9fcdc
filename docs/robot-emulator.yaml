# The robot on the in-process device emulators (docs/drivers.md): every serial device is an
# emulator on a pseudo-terminal, opened by the real drivers through the real serial stack.
#   bookbot devices check --config docs/robot-emulator.yaml
devices:
  arm:
    url: "emulator://dynamixel"      # an X-series bus holding the arm's and gripper's ids
    timeout_s: 0.02
    retries: 2
    goal_tolerance_rad: 0.01
    settle_timeout_s: 1.0
    joints:                          # the joints of robot.urdf, with its limits
      j1: {id: 1, min_rad: -2.967, max_rad: 2.967, max_velocity_radps: 1.0}
      j2: {id: 2, min_rad: -1.92, max_rad: 1.92, max_velocity_radps: 0.8, direction: -1}
      j3: {id: 3, min_rad: -2.62, max_rad: 2.62, max_velocity_radps: 1.0}
      j4: {id: 4, min_rad: -3.14, max_rad: 3.14, max_velocity_radps: 2.0}
      j5: {id: 5, min_rad: -2.36, max_rad: 2.36, max_velocity_radps: 1.5}
      j6: {id: 6, min_rad: -3.05, max_rad: 3.05, max_velocity_radps: 2.0}
  gripper:
    url: "emulator://dynamixel"      # the same bus: one port, shared
    id: 7
    closed_ticks: 1024
    pinion_radius_m: 0.012
    min_width_m: 0.0
    max_width_m: 0.07
  base:
    url: "emulator://odrive"
    timeout_s: 0.02
    wheel_radius_m: 0.075
    track_m: 0.40
    left: {axis: 0, direction: 1}
    right: {axis: 1, direction: -1}
    max_speed_mps: 0.3
  laser:
    url: "emulator://laser"          # the RTS line of an in-process loop:// port
  camera:
    url: "emulator://camera"         # a test pattern; the stripe shows while the laser is on
