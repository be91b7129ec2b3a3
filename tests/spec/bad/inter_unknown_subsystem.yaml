# expect: 15:17: error: agent 'downstream' has no subsystem 'cc' | hint: did you mean 'c'?
# An output buffer names a subsystem that the other agent does not have.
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
            to: downstream.cc.in_x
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
        behaviours:
          Run: {initial: true, terminal: false}
