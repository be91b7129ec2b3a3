# expect: 32:24: error: 'counter' is an agent template; 'a2.c' is a subsystem | hint: instantiate a subsystem template here
# an agent template instantiated as a subsystem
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
    subsystems:
      c: {instance_of: counter, with: {sub: c}}
