tree: recover_recentre_after_press
description: >-
  A finger landed on a book's top during the swing-down (cause stall): open without
  pulling, lift the fingers out along the swing; the next attempt re-centres on the gap from
  a fresh scan and close look, with the usual opening. Measured on the paper suite, the
  presses are a finger on a neighbour touching the target (5 mm off the target, a 1.5 mm
  finger sits 6.5 mm inside a flush neighbour): opening wider (widen_m) puts the finger
  farther onto it, so by default the opening stays (docs/skills.md, Recovery by cause).
blackboard:
  /plan/extraction: {description: the failed attempt's plan (release and back_off retrace it)}
parameters:
  widen_m: {type: float, default: 0.0, unit: m, low: 0.0, high: 0.02, description: "extra opening of the next attempts (0: the usual one)"}
root:
  sequence:
    name: Re-centre after a press
    children:
      - release: {name: Open, put_back: false}
      - back_off: {name: Lift the fingers out}
      - set: {name: Opening next time, key: /fetch/widen_m, value: $widen_m}
