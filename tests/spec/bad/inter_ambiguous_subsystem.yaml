# expect: 24:23: error: 'c' is a subsystem of agents upstream, downstream: say which | hint: write upstream.c or downstream.c
# Both agents have a subsystem c: a system-level name says which.
redcube: 1
name: pair
agents:
  upstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
  downstream:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
assumptions:
  speed:
    value: 0.1
    unit: m/s
    travel_per_step: [c]
