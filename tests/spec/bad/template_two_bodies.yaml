# expect: 10:5: error: template 'counter' has both 'agent' and 'subsystem' | hint: give exactly one of 'agent' and 'subsystem'
# a template with two bodies
redcube: 1
name: both_bodies
templates:
  counter:
    meaning: a counter
    agent:
      subsystems: {}
    subsystem:
      kind: control
      period_ms: 10
agents:
  a1: {instance_of: counter}
