tree: recover_put_back_wrong_book
description: >-
  The fingers hold another book than the target (cause wrong_width: a neighbour, a stack,
  another book) or the target still stands where it was (cause still_there: the book held
  only looks like it): put the book held back where it was taken from (release retraces
  carry, lift and pull before opening), then back off. The book is remembered as not the
  target when fingers and camera agree on its width (grasp, verify_taken).
blackboard:
  /plan/extraction: {description: the failed attempt's plan (release and back_off retrace it)}
root:
  sequence:
    name: Put the wrong book back
    children:
      - release: {name: Put it back, put_back: true}
      - back_off: {name: Back off}
