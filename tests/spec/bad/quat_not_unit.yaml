# expect: 12:33: error: initial value: quat must be a unit quaternion (x, y, z, w); its norm is 2.0000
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
          x: {type: pose, init: {xyz: [0, 0, 0], quat: [0, 0, 0, 2]}}
        behaviours:
          Run: {initial: true, terminal: false}
