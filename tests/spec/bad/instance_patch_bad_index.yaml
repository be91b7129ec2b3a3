# expect: 39:17: error: the patch of instance 'a2' names item '1' of a list of 1 | hint: name an item by its index, 0 to 0, or add items with 'append'
# a patch naming a list item the body does not have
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
    patch:
      subsystems:
        c:
          behaviours:
            Count:
              transitions:
                1: {set: {n: {value: 2}}}
