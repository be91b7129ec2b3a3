# expect: 9:20: error: '010' has a leading zero (YAML 1.1 reads it as octal)
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 010
        memory:
          v: {type: vector, size: 3}
          n: {type: int, init: 0}
          x: {type: float, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: false}
