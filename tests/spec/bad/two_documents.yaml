# expect: 13:1: error: more than one YAML document in the file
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
---
redcube: 1
