# An example configuration of the real robot (docs/drivers.md names every key).
# Copy it, adjust the ports, ids and calibration, then:
#   bookbot devices check --config robot-hardware.yaml
devices:
  arm:
    url: "serial:///dev/ttyUSB0?baud=1000000"   # U2D2 / USB-RS485 adapter of the servo bus
    timeout_s: 0.05                  # per reply; each transaction is retried `retries` times
    retries: 2
    max_velocity_radps: 1.0          # default for joints without their own
    goal_tolerance_rad: 0.01         # a goal is DONE when every joint is this close
    settle_timeout_s: 1.0            # ... and FAILED this long after its planned duration
    poll_period_s: 0.0               # 0: every status() polls the bus
    stream_hz: 100                   # stream trajectories from a thread at 100 Hz (0: off)
    joints:
      j1: {id: 1, direction: 1, zero_ticks: 2048, gear_ratio: 1.0,
           min_rad: -2.967, max_rad: 2.967, max_velocity_radps: 1.0}
      j2: {id: 2, direction: -1, zero_ticks: 2071, gear_ratio: 2.0,
           min_rad: -1.5, max_rad: 1.5, max_velocity_radps: 0.8}
      j3: {id: 3, direction: 1, zero_ticks: 2030, gear_ratio: 1.0,
           min_rad: -2.62, max_rad: 2.62, max_velocity_radps: 1.0}
      j4: {id: 4, direction: 1, zero_ticks: 2048, gear_ratio: 1.0,
           min_rad: -3.14, max_rad: 3.14, max_velocity_radps: 2.0}
      j5: {id: 5, direction: -1, zero_ticks: 2048, gear_ratio: 1.0,
           min_rad: -2.36, max_rad: 2.36, max_velocity_radps: 1.5}
      j6: {id: 6, direction: 1, zero_ticks: 2048, gear_ratio: 1.0,
           min_rad: -3.05, max_rad: 3.05, max_velocity_radps: 2.0}
  gripper:
    url: "serial:///dev/ttyUSB0?baud=1000000"   # same URL as the arm: the bus is shared
    id: 7
    direction: 1
    closed_ticks: 1024               # servo reading with the fingers touching
    pinion_radius_m: 0.012           # pinion between the two finger racks
    min_width_m: 0.0
    max_width_m: 0.07                # each finger slides 35 mm (robot.urdf)
    torque_constant_nm_per_a: 1.8    # XM430-W350
    max_current_ma: 1000             # current bound while opening
    max_force_n: 40                  # largest squeeze grasp() accepts
    contact_fraction: 0.8            # contact = current at 80 % of the grasp's bound
    width_tolerance_m: 0.001
    motion_timeout_s: 3.0
  base:
    url: "serial:///dev/ttyACM0?baud=115200"    # ODrive v3.6 USB CDC port
    timeout_s: 0.05
    retries: 2
    checksum: true                   # append *checksum to every line
    wheel_radius_m: 0.075
    track_m: 0.40                    # distance between the wheels' contact points
    left: {axis: 0, direction: 1}    # +1 when positive turns drive the base forward
    right: {axis: 1, direction: -1}
    max_speed_mps: 0.3               # the paper's line-following speed
    max_turn_radps: 1.0
    decel_mps2: 0.3
    watchdog_timeout_s: 0.5          # the ODrive stops the wheels when not fed this long
    yaw_tolerance_rad: 0.02
    timeout_margin_s: 5.0            # a goal FAILS this long after its expected time
    poll_period_s: 0.02
    initial_pose: {x: 0.0, y: 0.0, yaw: 0.0}    # odometry starts here (world frame)
  laser:
    url: "serial:///dev/ttyUSB1"     # the RTS line of a USB-serial adapter switches it
    line: rts
    active_high: true
    # or: url: "gpio:///sys/class/gpio/gpio17/value"  with  line: gpio
  camera:
    url: "camera://0"                # or camera:///dev/video0, file:///path.avi, rtsp://...
    width: 512
    height: 440
    exposure: null                   # a number sets manual exposure where the device allows
