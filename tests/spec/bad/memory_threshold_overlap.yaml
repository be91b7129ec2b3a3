# expect: 30:22: error: initial conditions of Warm and Mild in c are not mutually exclusive: both hold when new(x_s) = true, x_s.temp = 22 (memory never written: high = 21)
# A newcomer's thermostat: `high` is a memory field that nothing writes, so it is always
# 21.0, and Warm and Mild overlap between 21 and 35 degC. The enumeration called this only
# "not provable" (and the spec valid); a run stops with "several initial conditions hold"
# at the first reading between the two.
redcube: 1
name: newcomer
devices:
  S1:
    kind: real_receptor
    period_ms: 100
    outputs:
      temp: {type: float, unit: degC}
agents:
  room:
    subsystems:
      c:
        kind: control
        period_ms: 100
        memory:
          high: {type: float, unit: degC, init: 21.0}
        inputs:
          x_s: {from: s.y_c}
        behaviours:
          Wait: {initial: not new(x_s), terminal: true}
          Warm:
            initial: new(x_s) and x_s.temp > high
            terminal: true
          Mild:
            initial: new(x_s) and x_s.temp <= 35.0
            terminal: true
      s:
        kind: virtual_receptor
        period_ms: 100
        inputs:
          x_S: {from: S1}
        outputs:
          y_c:
            to: c.x_s
            fields:
              temp: {type: float, unit: degC}
        behaviours:
          Measure:
            initial: true
            terminal: false
            transitions:
              - target: y_c
                set: {temp: x_S.temp}
