# Eleven readings in ten places, all different: a question too hard for the solver's time
# limit, so `redcube check` answers "unknown" (tests/check/test_check.py).
redcube: 1
name: pigeons
devices:
  S1:
    kind: real_receptor
    period_ms: 10
    outputs:
      h0: {type: int}
      h1: {type: int}
      h2: {type: int}
      h3: {type: int}
      h4: {type: int}
      h5: {type: int}
      h6: {type: int}
      h7: {type: int}
      h8: {type: int}
      h9: {type: int}
      h10: {type: int}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Idle: {initial: true, terminal: true}
      r:
        kind: virtual_receptor
        period_ms: 10
        inputs:
          x_S: {from: S1}
        behaviours:
          Read: {initial: true, terminal: false}
