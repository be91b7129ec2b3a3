# expect: 12:7: error: device 'lamp_c' is declared twice (first in instance a1 ( | hint: give each instance its own device names (a parameter)
# two instances declare the same device
redcube: 1
name: counters
templates:
  counter:
    meaning: a counter that counts to a limit
    params:
      sub: {type: name, meaning: the subsystem's name}
      limit: {type: int, default: 5, meaning: where it stops}
    devices:
      lamp_${sub}:
        kind: real_effector
        period_ms: 10
        inputs: {on: {type: bool}}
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
    with: {sub: c, limit: 7}
