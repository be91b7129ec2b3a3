# expect: 5:18: error: number 1.0e999 is out of range (at most about 1.8e308)
redcube: 1
name: h
assumptions:
  speed: {value: 1.0e999, unit: m/s}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
