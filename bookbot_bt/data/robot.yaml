# The shipped robot: every device simulated (the embedded default of `bookbot run`).
devices:
  base: {url: "sim://"}
  arm: {url: "sim://"}
  gripper: {url: "sim://"}
  camera: {url: "sim://"}
  laser: {url: "sim://"}
sim:
  seed: 0
