tree: carry_to_desk
description: Hold the book in the carry pose and drive it to the desk (the map's home pose).
parameters:
  speed_mps: {type: float, default: 0.3, unit: m/s, low: 0.01, high: 0.3, description: driving speed}
  pose: {type: str, default: home, description: the named pose of the desk in the library map}
root:
  sequence:
    name: Carry to desk
    children:
      - go_home: {name: Carry pose, pose: carry}
      - navigate:
          name: Drive to desk
          pose: $pose
          speed_mps: $speed_mps
          # The arrival at the shelf stays on the blackboard (the pick time starts there).
          remap: {/nav/arrived_s: /nav/desk_arrived_s, /nav/shelf: /nav/desk_shelf}
