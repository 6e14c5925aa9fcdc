tree: recover_rescan_after_push
description: >-
  The fingers closed on nothing (cause empty: the book was pushed back or missed), the
  target is not where the scan saw it (cause lost), or another error: let go (putting back
  anything pulled out), back off; the next attempt scans again, finds a pushed book where it
  now stands, and plans the grasp at its new depth.
blackboard:
  /plan/extraction: {description: the failed attempt's plan (release and back_off retrace it)}
root:
  sequence:
    name: Re-scan after a push
    children:
      - release: {name: Let go}
      - back_off: {name: Back off}
