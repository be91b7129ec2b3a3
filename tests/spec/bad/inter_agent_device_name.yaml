# expect: 6:3: error: agent 'belt' has the name of a device | hint: rename the agent or the device: a run names agents and devic
# An agent has the name of a device.
redcube: 1
name: pair
agents:
  belt:
    subsystems:
      c:
        kind: control
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
      e:
        kind: virtual_effector
        period_ms: 10
        memory:
          w: {type: int, init: 0}
        outputs:
          cmd:
            to: belt
            fields:
              speed: {type: int}
        behaviours:
          Run:
            initial: true
            terminal: false
            transitions:
              - target: cmd
                set: {speed: w}
devices:
  belt:
    kind: real_effector
    period_ms: 10
    inputs:
      speed: {type: int}
