# expect: 22:24: error: ${home} is a list: it can be a whole value, not part of a text (in instance a1 ( | hint: write the value as just ${home}
# expect: 22:24: error: ${home} is a list: it can be a whole value, not part of a text (in instance a2 ( | hint: write the value as just ${home}
# a list put inside a text
redcube: 1
name: counters
templates:
  counter:
    meaning: a counter that counts to a limit
    params:
      sub: {type: name, meaning: the subsystem's name}
      limit: {type: int, default: 5, meaning: where it stops}
      home: {type: list, default: [0, 0, 0], meaning: a list}
    agent:
      subsystems:
        ${sub}:
          kind: control
          period_ms: 10
          memory:
            n: {type: int, init: 0}
          behaviours:
            Count:
              initial: n < ${limit} and ${home}
              terminal: true
              transitions:
                - target: memory
                  set: {n: {value: 1}}
            Stop:
              initial: n >= ${limit}
              terminal: true
agents:
  a1: {instance_of: counter, with: {sub: c}}
  a2:
    instance_of: counter
    with: {sub: c, limit: 7, home: [0, 0, 1]}
