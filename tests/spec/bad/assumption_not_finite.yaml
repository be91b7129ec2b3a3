# expect: 5:18: error: value: nan is not a finite number | hint: .inf and .nan are refused
redcube: 1
name: h
assumptions:
  speed: {value: .nan, unit: m/s}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
