# expect: 33:5: error: unknown key 'subsystems' in instance 'a2' | hint: an instance takes its body from the template; what differs is given in 'with'
# an instance given a body of its own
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
    with: {sub: c, limit: 7}
    subsystems: {}
