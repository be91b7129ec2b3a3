# expect: 21:17: error: buffer 'in_x' declares no fields and neither does its peer 'upstream.c.out_x' | hint: declare 'fields' on one side of the connection
# Neither end of an inter-agent buffer declares its fields.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        outputs:
          out_x: {to: downstream.c.in_x}
        behaviours:
          Run: {initial: true, terminal: false}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        inputs:
          in_x: {from: upstream.c.out_x}
        behaviours:
          Run: {initial: true, terminal: false}
