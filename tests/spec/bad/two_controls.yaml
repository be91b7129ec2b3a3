# expect: 13:15: error: agent 'a' must have exactly one control subsystem; 'd' is a second one (after 'c') | hint: control subsystems of different agents exchange data through inter-agent buffers
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
      d:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
