# expect: 31:24: error: unknown agent 'upstram' | hint: did you mean 'upstream'?
# An input buffer names an agent that does not exist (a typo).
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          w: {type: int, init: 0}
        outputs:
          out_x:
            to: downstream.c.in_x
            fields:
              n: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: out_x
                set: {n: w}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x: {from: upstram.c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
