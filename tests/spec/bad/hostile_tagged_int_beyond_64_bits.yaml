# expect: 11:32: error: integer 99999999999999999999 is out of range (below 2^63 in size)
redcube: 1
name: h
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          n: {type: int, init: !!int "99999999999999999999"}
        behaviours:
          Run: {initial: true, terminal: false}
