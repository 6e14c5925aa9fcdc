tree: recover_attempt
description: >-
  After a failed attempt of fetch_book, the recovery its cause asks for (/fetch/cause,
  named by the skill that noticed): a fallen book stops the fetch; a finger on a spine
  lifts the fingers out and opens wider next time; a wrong book, a stack or a neighbour
  in the hand goes back where it came from; anything else lets go and backs off. The
  next attempt scans and looks again, so a pushed book is found where it now stands.
root:
  sequence:
    name: Recover
    children:
      - selector:
          name: By cause
          memory: true
          children:
            - sequence:
                name: A book fell
                children:
                  - check: {name: Cause is a drop, key: /fetch/cause, equals: dropped}
                  - back_off: {name: Back off}
                  - set: {name: Stop trying, key: /fetch/abort, value: true}
            - sequence:
                name: Finger on a spine
                children:
                  - check: {name: Cause is a stall, key: /fetch/cause, equals: stall}
                  - release: {name: Open, put_back: false}
                  - back_off: {name: Lift the fingers out}
                  - set: {name: Open wider next time, key: /fetch/widen_m, value: 0.003}
            - sequence:
                name: Wrong book held
                children:
                  - selector:
                      name: Another width held, or the target left standing
                      children:
                        - check: {key: /fetch/cause, equals: wrong_width}
                        - check: {key: /fetch/cause, equals: still_there}
                  - release: {name: Put it back}
                  - back_off: {name: Back off}
            - sequence:
                name: Missed or pushed
                children:
                  - release: {name: Let go}
                  - back_off: {name: Back off}
      - failure: {name: Attempt failed}
