# Two instances of a template taken from another file, and one of a template of this file.
redcube: 1
name: from_file
description: Counters written once in lib/counters.yaml, instantiated here.

templates:
  counter: {file: lib/counters.yaml, template: counter}
  idle:
    meaning: an agent that does nothing, step after step
    params:
      sub: {type: name, default: c, meaning: the subsystem's name}
      period: {type: int, default: 20, meaning: the time step in ms}
    agent:
      subsystems:
        ${sub}:
          kind: control
          period_ms: ${period}
          behaviours:
            Idle: {initial: true, terminal: true}

agents:
  a1: {instance_of: counter, with: {sub: c}}
  a2:
    instance_of: counter
    meaning: counts further, more slowly
    with: {sub: c, limit: 7, period: 30}
  a3: {instance_of: idle, with: {period: 40}}
