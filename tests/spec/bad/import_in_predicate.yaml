# expect: 14:43: error: name '__import__' is not allowed: names starting with '_' are private
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          mode: {type: enum, values: [FREE, BUSY], init: FREE}
          x: {type: float, unit: m, init: 0.0}
        behaviours:
          Run: {initial: true, terminal: "__import__('os').system('rm -rf ~')"}
