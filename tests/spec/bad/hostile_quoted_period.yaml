# expect: 9:20: error: period_ms: expected a whole number, got the text '10' (numbers are written without quotes)
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: "10"
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
