# expect: 9:26: error: template 'loop_a' instantiates itself (loop_a -> loop_b -> loop_a) (in instance a1 ( | hint: a template's body may not be an instance of itself
# templates that instantiate each other
redcube: 1
name: counters
templates:
  loop_a:
    agent: {instance_of: loop_b}
  loop_b:
    agent: {instance_of: loop_a}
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
  a1: {instance_of: loop_a}
  a2:
    instance_of: counter
    with: {sub: c, limit: 7}
