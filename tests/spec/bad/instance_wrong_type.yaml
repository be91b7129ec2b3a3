# expect: 32:27: error: limit: expected a whole number, got 7.5 | hint: parameter 'limit' of template 'counter' is of type int
# a value of the wrong type
redcube: 1
name: counters
templates:
  counter:
    meaning: a counter that counts to a limit
    params:
      sub: {type: name, meaning: the subsystem's name}
      limit: {type: int, default: 5, meaning: where it stops}
    agent:
      subsystems:
        ${sub}:
          kind: control
          period_ms: 10
          memory:
            n: {type: int, init: 0}
          behaviours:
            Count:
              initial: n < ${limit}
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
    with: {sub: c, limit: 7.5}
