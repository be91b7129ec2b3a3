# expect: 6:17: error: a template file must lie in the spec's folder or below it | hint: a spec cannot make redcube read any other file
# a template file outside the spec's folder
redcube: 1
name: counters
templates:
  other: {file: ../../specs/agent_a1.yaml}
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
