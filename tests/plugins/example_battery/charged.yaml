tree: charged
description: A job that starts only with the battery charged (a skill of bookbot-battery).
root:
  sequence:
    - set: {key: /battery/level, value: 0.8}
    - battery: {min_level: 0.5}
    - check: {key: /battery/ok, equals: true}
    - set: {key: /result/summary, value: battery checked}
