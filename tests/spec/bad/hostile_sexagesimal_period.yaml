# expect: 9:20: error: '1:30' is read as a base-60 number by YAML 1.1
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 1:30
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
