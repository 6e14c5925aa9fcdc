suite: easy
description: >-
  Today's world, kept for comparison: the simulation's defaults (wavering 1.5 mm, pure
  translation; rows 30-80 % full; books 12-50 mm; 15 % leaning up to 25 deg), targets on
  board 1 of shelf B1 at least 0.12 m inside the board's ends.
sim: {}
targets:
  shelves: [B1]
  boards: [1]
  end_margin_m: 0.12
  position_error_m: 0.15
  thickness_error_mm: 2.0
faults:
  share: 0.25
  kinds: [stack, neighbour, drop]
time:
  frame_cost_s: 1.0
  plan_cost_s: 0.2
