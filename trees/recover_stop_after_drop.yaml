tree: recover_stop_after_drop
description: >-
  A book slipped out of the fingers off the board (cause dropped): take the hand out of the
  shelf and stop trying. A book on the floor needs a person; the run fails saying so.
blackboard:
  /plan/extraction: {description: the failed attempt's plan (back_off retraces it)}
root:
  sequence:
    name: Stop after a drop
    children:
      - back_off: {name: Back off}
      - set: {name: Stop trying, key: /fetch/abort, value: true}
