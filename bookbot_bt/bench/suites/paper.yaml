suite: paper
description: >-
  The paper's conditions (Prats et al. / the reference paper, sections 2.1 and 3.3):
  the hand wavers 5 mm with a rotational part of 0.5 deg, rows 80-100 % full, books 8 to
  60 mm thick, 20 % of them leaning by up to 20 deg; targets on board 1 of shelf B1 at
  least 0.12 m inside the board's ends, given by a catalogue wrong by up to 0.15 m.
sim:
  waver_mm: 5.0
  waver_rot_deg: 0.5
  fill: 1.0
  fill_min: 0.8
  thickness_min_mm: 8.0
  thickness_max_mm: 60.0
  lean_fraction: 0.2
  lean_max_deg: 20.0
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
