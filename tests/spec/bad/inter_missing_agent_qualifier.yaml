# expect: 15:24: error: a buffer cannot connect a subsystem to itself | hint: agent 'a2' has c.y_a1: another agent's buffer is a2.c.y_a1
# Both agents have a subsystem c: a peer in the other agent written without its agent names
# the own subsystem, and the hint gives the qualified form.
redcube: 1
name: relay
agents:
  a1:
    subsystems:
      c:
        kind: control
        period_ms: 20
        memory:
          n: {type: int, init: 0}
        inputs:
          x_a2: {from: c.y_a1}
        outputs:
          y_a2:
            to: a2.c.x_a1
            fields:
              n: {type: int, meaning: a count}
        behaviours:
          Count:
            initial: true
            terminal: true
            transitions:
              - target: memory
                when: new(x_a2)
                set: {n: x_a2.n}
              - target: y_a2
                set: {n: n}
  a2:
    subsystems:
      c:
        kind: control
        period_ms: 40
        inputs:
          x_a1: {from: a1.c.y_a2}
        outputs:
          y_a1:
            to: a1.c.x_a2
            fields:
              n: {type: int}
        behaviours:
          Echo:
            initial: true
            terminal: true
            transitions:
              - target: y_a1
                set: {n: x_a1.n}
