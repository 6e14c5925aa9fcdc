tree: demo
description: A tree of builtin skills only; it runs anywhere, with no robot attached.
parameters:
  attempts: {type: int, default: 3, low: 1, description: tries of the flaky step}
  pause_s: {type: float, default: 0.5, unit: s, low: 0, description: wait between steps}
root:
  sequence:
    name: Demo
    children:
      - log: {message: starting the demo}
      - set: {key: /demo/answer, value: 42}
      - retry:
          attempts: $attempts
          child:
            check: {name: Answer is 42, key: /demo/answer, equals: 42}
      - timeout:
          seconds: 5
          child: {wait: {seconds: $pause_s}}
      - selector:
          name: Either
          children:
            - failure: {reason: first choice fails}
            - success: {}
      - set: {key: /result/summary, value: demo finished}
