tree: hand_over
description: >-
  After a delivery at the desk: open the fingers so the reader (or the librarian) takes
  the book, then fold the arm to its rest pose, ready for the next request.
root:
  sequence:
    name: Hand over
    children:
      - release: {name: Let go of the book, put_back: false}
      - go_home: {name: Rest pose, pose: home}
