tree: recover_widen_after_stall
description: >-
  A finger landed on a spine during the swing-down (cause stall): open without pulling,
  lift the fingers out along the swing, and open wider next time; the next attempt
  re-centres on a fresh scan and close look.
blackboard:
  /plan/extraction: {description: the failed attempt's plan (release and back_off retrace it)}
parameters:
  widen_m: {type: float, default: 0.003, unit: m, low: 0.0, high: 0.02, description: extra opening of the next attempts}
root:
  sequence:
    name: Widen after a stall
    children:
      - release: {name: Open, put_back: false}
      - back_off: {name: Lift the fingers out}
      - set: {name: Open wider next time, key: /fetch/widen_m, value: $widen_m}
