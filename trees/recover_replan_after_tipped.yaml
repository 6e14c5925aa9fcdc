tree: recover_replan_after_tipped
description: >-
  After any failure but a drop, look at the target's place again with the hand clear; when a
  book there tipped over (its lean changed: cause tipped), forget the old target's pose so
  that the next attempt re-scans, re-locates and re-plans at the books' new lean.
parameters:
  look: {type: bool, default: true, description: "look at all (false: never re-plans)"}
blackboard:
  /fetch/abort: {type: bool, description: true once the run stops trying (after a drop)}
  /plan/extraction: {description: the failed attempt's plan (back_off retraces it)}
  /target/book: {description: the target as the failed attempt saw it}
  /target/around: {description: the books the close look saw around the target before the attempt}
  /shelf/id: {type: str, description: the shelf scanned}
  /shelf/board: {type: int, description: the board scanned}
root:
  selector:
    name: Re-plan if a book tipped
    memory: true
    children:
      - check: {name: Stopping anyway, key: /fetch/abort, equals: true}
      - sequence:
          name: Look at the neighbours
          children:
            - back_off: {name: Hand clear}
            - look_for_tipped: {name: Look for a tipped book, look: $look}
            - check: {name: None tipped, key: /fetch/tipped, equals: 0}
      - sequence:
          name: Re-plan
          children:
            - log: {name: Say so, message: "a book tipped over: the next attempt re-scans and re-plans", level: warning}
            - set: {name: Forget the old target pose, key: /target/book, value: null}
