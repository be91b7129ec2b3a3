# expect: 6:13: error: scenario file 'no_such_scenario.yaml' not found
redcube: 1
name: tiny
plant:
  model: conveyor_cell
  scenario: no_such_scenario.yaml
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
