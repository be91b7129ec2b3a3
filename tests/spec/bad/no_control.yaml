# expect: 6:5: error: agent 'a' has no control subsystem
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: virtual_effector
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
